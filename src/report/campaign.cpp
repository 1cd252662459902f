#include "app/report/campaign.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <system_error>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/campaign.hpp"
#include "app/report/analysis.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "hexapod/damage.hpp"

namespace tres::app::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kConfigFile = "config.json";
constexpr const char* kResultFile = "result.json";
constexpr const char* kParetoFile = "pareto.json";
constexpr const char* kGroundTruthFile = "ground_truth.json";

bool is_run_directory(const fs::path& directory) {
  std::error_code ec;
  return fs::is_regular_file(directory / kConfigFile, ec) ||
         fs::is_regular_file(directory / kResultFile, ec);
}

// Run directories directly under root, or one folder deeper (DIR/runs/<run>/).
std::vector<fs::path> find_run_directories(const fs::path& root) {
  std::vector<fs::path> found;
  for (const fs::directory_entry& child : fs::directory_iterator(root)) {
    if (!child.is_directory()) continue;
    if (is_run_directory(child.path())) {
      found.push_back(child.path());
      continue;
    }
    std::error_code ec;
    for (const fs::directory_entry& grandchild : fs::directory_iterator(child.path(), ec))
      if (grandchild.is_directory() && is_run_directory(grandchild.path()))
        found.push_back(grandchild.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

// A number, or nothing for null or an absent field.
std::optional<double> optional_number(const json& object, const char* field) {
  if (!object.contains(field) || object.at(field).is_null()) return std::nullopt;
  return object.at(field).get<double>();
}

std::vector<Pose> read_trajectory(const json& side) {
  std::vector<Pose> poses;
  if (!side.contains("trajectory")) return poses;
  for (const json& pose : side.at("trajectory"))
    poses.push_back({pose.at(0).get<double>(), pose.at(1).get<double>(), pose.at(2).get<double>()});
  return poses;
}

GroundTruthRecord read_ground_truth(const fs::path& file) {
  const json truth = core::read_json_file(file.string(), "ground truth");
  GroundTruthRecord record;
  if (truth.contains("chosen")) {
    record.chosen_distance = optional_number(truth.at("chosen"), "true_displacement");
    record.chosen_trajectory = read_trajectory(truth.at("chosen"));
  }
  if (truth.contains("reference")) {
    record.reference_distance = optional_number(truth.at("reference"), "true_displacement");
    record.reference_trajectory = read_trajectory(truth.at("reference"));
  }
  return record;
}

std::vector<ParetoPoint> read_pareto(const fs::path& file) {
  std::vector<ParetoPoint> front;
  for (const json& point : core::read_json_file(file.string(), "Pareto front"))
    front.push_back({point.at("self_performance").get<double>(),
                     point.at("predicted_discrepancy").get<double>()});
  return front;
}

std::vector<Candidate> read_candidates(const json& result) {
  std::vector<Candidate> candidates;
  if (!result.contains("candidates")) return candidates;
  for (const json& c : result.at("candidates"))
    candidates.push_back(
        {c.value("controller", std::vector<double>{}), optional_number(c, "measured_displacement"),
         optional_number(c, "true_displacement"), optional_number(c, "learned_true_displacement")});
  return candidates;
}

void read_config(const json& config, RunRecord& run) {
  run.preset = config.value("preset", std::string{});
  run.group = case_group(config.value("damage_given", std::string{}), run.damage);
  if (config.contains("params")) {
    run.transferable_threshold = optional_number(config.at("params"), "transferable_threshold");
    run.settings = config.at("params").dump();
  }
}

RunRecord read_run(const fs::path& directory) {
  const json result = core::read_json_file((directory / kResultFile).string(), "run result");
  RunRecord run;
  run.directory = directory;
  run.variant.algorithm = result.at("algorithm").get<std::string>();
  // tres adapt records a budget for every run; it names a variant only where there are two.
  if (has_budget_variants(run.variant.algorithm) && result.contains("budget") &&
      !result.at("budget").is_null())
    run.variant.budget = result.at("budget").get<std::string>();
  run.damage = result.at("damage").get<std::string>();
  run.seed = result.at("seed").get<std::uint64_t>();
  run.trials = result.at("trials").get<int>();
  run.robot_time_s = result.at("robot_time_s").get<double>();
  run.compute_time_s = result.at("compute_time_s").get<double>();
  run.wall_time_s = result.value("wall_time_s", 0.0);
  run.measured = optional_number(result, "measured_displacement");
  run.true_distance = optional_number(result, "true_displacement");
  run.reference_distance = optional_number(result, "reference_true_displacement");
  if (result.contains("final_choice")) {
    const json& choice = result.at("final_choice");
    const auto discrepancy = optional_number(choice, "predicted_discrepancy");
    if (discrepancy && choice.contains("self_performance"))
      run.final_choice = ParetoPoint{choice.at("self_performance").get<double>(), *discrepancy};
  }
  run.candidates = read_candidates(result);
  run.group = case_group("", run.damage);
  if (fs::exists(directory / kConfigFile))
    read_config(core::read_json_file((directory / kConfigFile).string(), "run configuration"), run);
  if (run.preset.empty()) run.preset = result.value("preset", std::string{});
  if (fs::exists(directory / kParetoFile)) run.pareto = read_pareto(directory / kParetoFile);
  if (fs::exists(directory / kGroundTruthFile))
    run.ground_truth = read_ground_truth(directory / kGroundTruthFile);
  return run;
}

int group_rank(const std::string& group) {
  return group.size() == 1 && std::strchr(hexapod::kNamedCases, group[0]) != nullptr ? 0 : 1;
}

}  // namespace

std::string case_group(const std::string& damage_given, const std::string& damage) {
  for (const char* name = hexapod::kNamedCases; *name != '\0'; ++name) {
    const std::string letter(1, *name);
    if (damage_given == letter) return letter;
    if (damage == hexapod::to_string(hexapod::named_damage(*name))) return letter;
  }
  return damage;
}

bool group_before(const std::string& a, const std::string& b) {
  return std::pair(group_rank(a), a) < std::pair(group_rank(b), b);
}

namespace {

// Reads the runs under one root into `campaign`.
void read_root(const fs::path& root, Campaign& campaign) {
  std::error_code ec;
  if (!fs::is_directory(root, ec))
    throw core::InputError(
        fmt::format("campaign directory '{}' does not exist or is not a directory", root.string()));
  const std::size_t before =
      campaign.runs.size() + campaign.unfinished.size() + campaign.unreadable.size();
  for (const fs::path& directory : find_run_directories(root)) {
    if (!fs::exists(directory / kResultFile)) {
      campaign.unfinished.push_back({directory, "unfinished (no result.json)"});
      continue;
    }
    try {
      campaign.runs.push_back(read_run(directory));
    } catch (const std::exception& e) {  // a bad file costs one run, not the report
      campaign.unreadable.push_back({directory, e.what()});
    }
  }
  if (campaign.runs.size() + campaign.unfinished.size() + campaign.unreadable.size() == before)
    throw core::InputError(fmt::format(
        "no run directory in '{}': expected DIR/<run>/ or DIR/<folder>/<run>/ holding the "
        "config.json and result.json that `tres adapt` writes",
        root.string()));
}

// Two runs with the same case, variant, seed, preset and settings are one run twice.
void refuse_repeated_runs(const std::vector<RunRecord>& runs) {
  using Key = std::tuple<std::string, Variant, std::uint64_t, std::string, std::string>;
  std::map<Key, const RunRecord*> seen;
  for (const RunRecord& run : runs) {
    const auto [first, inserted] =
        seen.try_emplace(Key{run.group, run.variant, run.seed, run.preset, run.settings}, &run);
    if (inserted) continue;
    const fs::path& earlier = first->second->directory;
    std::error_code ec;
    if (fs::equivalent(earlier, run.directory, ec))
      throw core::InputError(fmt::format(
          "run directory '{}' is found twice: the directories given overlap; give each once",
          run.directory.string()));
    throw core::InputError(fmt::format(
        "the same run (case {}, {}, seed {}, preset {}) is in '{}' and in '{}': a copy would "
        "count twice; give each run once",
        run.group, variant_label(run.variant), run.seed, run.preset.empty() ? "-" : run.preset,
        earlier.string(), run.directory.string()));
  }
}

}  // namespace

Campaign read_campaign(const std::vector<fs::path>& roots) {
  if (roots.empty()) throw core::InputError("no campaign directory given");
  Campaign campaign{roots, {}, {}, {}};
  for (const fs::path& root : roots) read_root(root, campaign);
  const std::string where = roots.size() == 1 ? fmt::format("'{}'", roots.front().string())
                                              : fmt::format("{} directories", roots.size());
  if (campaign.runs.empty())
    throw core::InputError(
        fmt::format("no finished run in {} ({} unfinished, {} unreadable): nothing to report",
                    where, campaign.unfinished.size(), campaign.unreadable.size()));
  std::sort(campaign.runs.begin(), campaign.runs.end(), [](const RunRecord& a, const RunRecord& b) {
    if (a.group != b.group) return group_before(a.group, b.group);
    return std::tie(a.variant, a.seed, a.directory) < std::tie(b.variant, b.seed, b.directory);
  });
  refuse_repeated_runs(campaign.runs);
  return campaign;
}

std::string shown_path(const Campaign& campaign, const fs::path& directory) {
  if (campaign.roots.size() != 1) return directory.string();
  return fs::relative(directory, campaign.roots.front()).string();
}

}  // namespace tres::app::report
