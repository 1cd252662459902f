#include "report/campaign.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <system_error>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/run_format.hpp"
#include "platforms/platforms.hpp"
#include "report/analysis.hpp"

namespace tres::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using harness::kConfigFile;
using harness::kGroundTruthFile;
using harness::kParetoFile;
using harness::kResultFile;

bool is_run_directory(const fs::path& directory) {
  std::error_code ec;
  return fs::is_regular_file(directory / kConfigFile, ec) ||
         fs::is_regular_file(directory / kResultFile, ec);
}

// Run directories directly under root, or one folder deeper (DIR/runs/<run>/).
std::vector<fs::path> find_run_directories(const fs::path& root) {
  std::vector<fs::path> found;
  std::error_code ec;  // an entry that cannot be told (a loop of links) is no run directory
  const fs::directory_iterator children(root, ec);
  if (ec)
    throw core::InputError(
        fmt::format("campaign directory '{}' cannot be listed ({})", root.string(), ec.message()));
  for (const fs::directory_entry& child : children) {
    if (!child.is_directory(ec)) continue;
    if (is_run_directory(child.path())) {
      found.push_back(child.path());
      continue;
    }
    for (const fs::directory_entry& grandchild : fs::directory_iterator(child.path(), ec))
      if (grandchild.is_directory(ec) && is_run_directory(grandchild.path()))
        found.push_back(grandchild.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<Pose> poses_of(const std::optional<std::vector<platform::Pose>>& trajectory) {
  return trajectory ? *trajectory : std::vector<Pose>{};
}

GroundTruthRecord ground_truth_of(const harness::GroundTruthRecord& truth) {
  return {truth.chosen.true_displacement, truth.reference.true_displacement,
          poses_of(truth.chosen.trajectory), poses_of(truth.reference.trajectory)};
}

// The final front, for the Pareto figure. A run whose every trial was lost never fitted its
// regression, so no point has a prediction: it has no front to draw. Predictions on some
// points only would be a damaged file.
std::vector<ParetoPoint> pareto_of(const fs::path& directory) {
  const std::vector<harness::ParetoPoint> points = harness::read_pareto(directory);
  const auto predicted = std::count_if(points.begin(), points.end(), [](const auto& p) {
    return p.predicted_discrepancy.has_value();
  });
  if (predicted == 0) return {};
  if (predicted != static_cast<std::ptrdiff_t>(points.size()))
    throw core::InputError(
        fmt::format("{}: some points of the front have a predicted discrepancy and some none",
                    (directory / kParetoFile).string()));
  std::vector<ParetoPoint> front;
  for (const harness::ParetoPoint& p : points)
    front.push_back({p.self_performance, *p.predicted_discrepancy});
  return front;
}

// The damage a self-model update ended with, in the platform's canonical text, so that the
// report can score it against the run's damage.
std::optional<std::string> inferred_damage_of(const harness::RunResult& result,
                                              const platform::Platform& platform) {
  const auto field = result.details.find(harness::kInferredDamageField);
  if (field == result.details.end()) return std::nullopt;
  if (!field->is_string())
    throw core::InputError(
        fmt::format("{}: '{}' is not a damage text", kResultFile, harness::kInferredDamageField));
  return platform.parse_damage(field->get<std::string>()).text;
}

RunRecord read_run(const fs::path& directory) {
  const harness::RunResult result = harness::read_result(directory);
  RunRecord run;
  run.directory = directory;
  run.variant.algorithm = result.algorithm;
  // tres adapt records a budget for every run; it names a variant only where there are two.
  if (harness::has_budget_variants(run.variant.algorithm)) run.variant.budget = result.budget;
  run.damage = result.damage;
  run.seed = result.seed;
  run.trials = static_cast<int>(result.trials);
  run.robot_time_s = result.robot_time_s;
  run.compute_time_s = result.compute_time_s;
  run.wall_time_s = result.wall_time_s;
  run.prior_compute_time_s = result.prior_compute_time_s.value_or(0);
  run.measured = result.measured_displacement;
  run.true_distance = result.true_displacement;
  run.reference_distance = result.reference_true_displacement;
  if (result.final_choice && result.final_choice->predicted_discrepancy)
    run.final_choice = ParetoPoint{result.final_choice->self_performance,
                                   *result.final_choice->predicted_discrepancy};
  if (result.candidates)
    for (const harness::Candidate& c : *result.candidates)
      run.candidates.push_back({c.controller, c.measured_displacement, c.true_displacement,
                                c.learned_true_displacement});
  if (result.best_so_far) {
    run.best_so_far.emplace();
    for (const harness::BestSoFar& b : *result.best_so_far)
      run.best_so_far->push_back({b.trial_id, b.true_displacement});
  }
  platforms::Choice platform = platforms::choose(platforms::kDefaultPlatform);
  std::string damage_given;
  if (core::path_exists(directory / kConfigFile)) {
    const harness::RunLabels labels = harness::read_labels(directory);
    // The description file the run used while it is there; otherwise (results read in another
    // checkout) the platform by name, as a shipped description is found again under robots/.
    std::error_code ec;
    platform =
        platforms::choose(labels.platform_file && fs::is_regular_file(*labels.platform_file, ec)
                              ? *labels.platform_file
                              : labels.platform);
    damage_given = labels.damage_given;
    run.preset = labels.preset;
    if (labels.params) {
      if (labels.params->contains("transferable_threshold") &&
          labels.params->at("transferable_threshold").is_number())
        run.transferable_threshold = labels.params->at("transferable_threshold").get<double>();
      run.settings = labels.params->dump();
    }
  }
  run.group = case_group(*platform, damage_given, run.damage);
  run.title = run.damage;
  for (const platform::NamedCase& c : platform->named_cases())
    if (c.name == run.group) run.title = c.title;
  run.published = platform->published_results();
  run.inferred_damage = inferred_damage_of(result, *platform);
  run.lost_trials = harness::read_lost_trials(directory);
  if (run.preset.empty() && result.settings.contains("preset"))
    run.preset = result.settings.at("preset").get<std::string>();
  if (core::path_exists(directory / kParetoFile)) run.pareto = pareto_of(directory);
  if (core::path_exists(directory / kGroundTruthFile))
    run.ground_truth = ground_truth_of(harness::read_ground_truth(directory));
  return run;
}

int group_rank(const std::string& group) {
  return platforms::find_case(group) ? 0 : 1;
}

}  // namespace

std::string case_group(const platform::Platform& platform, const std::string& damage_given,
                       const std::string& damage) {
  for (const platform::NamedCase& c : platform.named_cases())
    if (damage_given == c.name || damage == c.damage.text) return c.name;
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
    if (!core::path_exists(directory / kResultFile)) {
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
  Campaign campaign{roots, {}, {}, {}, nullptr};
  for (const fs::path& root : roots) read_root(root, campaign);
  const std::string where = roots.size() == 1 ? fmt::format("'{}'", roots.front().string())
                                              : fmt::format("{} directories", roots.size());
  if (campaign.runs.empty())
    throw core::InputError(
        fmt::format("no finished run in {} ({} unfinished, {} unreadable): nothing to report{}",
                    where, campaign.unfinished.size(), campaign.unreadable.size(),
                    campaign.unreadable.empty()
                        ? ""
                        : "; the first unreadable: " + campaign.unreadable.front().reason));
  std::sort(campaign.runs.begin(), campaign.runs.end(), [](const RunRecord& a, const RunRecord& b) {
    if (a.group != b.group) return group_before(a.group, b.group);
    return std::tie(a.variant, a.seed, a.directory) < std::tie(b.variant, b.seed, b.directory);
  });
  refuse_repeated_runs(campaign.runs);
  campaign.published = campaign.runs.front().published;
  for (const RunRecord& run : campaign.runs)
    if (run.published != campaign.published) campaign.published = nullptr;
  return campaign;
}

std::string shown_path(const Campaign& campaign, const fs::path& directory) {
  if (campaign.roots.size() != 1) return directory.string();
  return fs::relative(directory, campaign.roots.front()).string();
}

}  // namespace tres::report
