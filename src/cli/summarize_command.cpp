// tres summarize: a table of finished runs (their result.json), with medians per damage.
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "harness/run_format.hpp"
#include "stats/descriptive.hpp"

namespace tres::cli {

namespace {

struct RunSummary {
  std::string directory, algorithm, damage;  // algorithm: with its preset, if any
  std::uint64_t seed = 0;
  double true_displacement = 0, reference = 0, compute_time = 0, robot_time = 0;
  int trials = 0;
};

// A described robot's run is grouped by the name of its damage case, as its description and
// `tres campaign` call it; the hexapod's, and a damage given item by item, by the damage.
std::string damage_label(const harness::RunResult& r, const harness::RunLabels& labels) {
  const std::string& given = labels.damage_given;
  const bool case_name =
      !given.empty() && given.find(':') == std::string::npos && !given.ends_with(".json");
  return labels.platform_file && case_name ? given : r.damage;
}

RunSummary read_run(const std::filesystem::path& directory) {
  const harness::RunResult r = harness::read_result(directory);
  const harness::RunLabels labels = harness::read_labels(directory);
  const std::string& preset = labels.preset;
  if (!r.true_displacement || !r.reference_true_displacement)
    throw core::InputError(fmt::format(
        "{}: the run has no ground truth (a real robot's, or the physics diverged): tres "
        "summarize tables ground truth only",
        (directory / harness::kResultFile).string()));
  // The preset is part of the label: quick and paper runs of one algorithm are not one group.
  return {directory.string(),
          preset.empty() ? r.algorithm : fmt::format("{} {}", r.algorithm, preset),
          damage_label(r, labels),
          r.seed,
          *r.true_displacement,
          *r.reference_true_displacement,
          r.compute_time_s,
          r.robot_time_s,
          static_cast<int>(r.trials)};
}

void summarize(const std::vector<std::string>& directories) {
  std::vector<RunSummary> runs;
  for (const std::string& d : directories) runs.push_back(read_run(d));
  std::sort(runs.begin(), runs.end(), [](const RunSummary& a, const RunSummary& b) {
    return std::tie(a.damage, a.algorithm, a.seed) < std::tie(b.damage, b.algorithm, b.seed);
  });
  // Columns as wide as their longest entry, so that long damages keep the table aligned.
  std::size_t d = 22, a = 20, n = 6;
  for (const RunSummary& r : runs) {
    d = std::max(d, r.damage.size() + 1);
    a = std::max(a, r.algorithm.size());
    n = std::max(n, fmt::formatted_size("{}", r.seed));  // a campaign's seeds are long
  }
  fmt::print("{:<{}} {:<{}} {:>{}} {:>10} {:>10} {:>7} {:>9} {:>9}\n", "damage", d, "algorithm", a,
             "seed", n, "distance", "reference", "trials", "robot s", "compute s");
  std::map<std::pair<std::string, std::string>, std::vector<const RunSummary*>> groups;
  for (const RunSummary& r : runs) {
    fmt::print("{:<{}} {:<{}} {:>{}} {:>+10.3f} {:>+10.3f} {:>7} {:>9.0f} {:>9.0f}\n", r.damage, d,
               r.algorithm, a, r.seed, n, r.true_displacement, r.reference, r.trials, r.robot_time,
               r.compute_time);
    groups[{r.damage, r.algorithm}].push_back(&r);
  }
  fmt::print("\nmedians (ground truth, m in 3 s)\n{:<{}} {:<{}} {:>5} {:>10} {:>10} {:>8}\n",
             "damage", d, "algorithm", a, "runs", "distance", "reference", "better");
  for (const auto& [key, members] : groups) {
    std::vector<double> distance, reference;
    int better = 0;
    for (const RunSummary* r : members) {
      distance.push_back(r->true_displacement);
      reference.push_back(r->reference);
      better += r->true_displacement > r->reference;
    }
    fmt::print("{:<{}} {:<{}} {:>5} {:>+10.3f} {:>+10.3f} {:>5}/{}\n", key.first, d, key.second, a,
               members.size(), stats::median(distance), stats::median(reference), better,
               members.size());
  }
}

}  // namespace

void add_summarize_command(CLI::App& app) {
  auto directories = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "summarize",
      "Table of finished runs (ground truth against the reference gait), medians per damage");
  cmd->add_option("runs", *directories, "Run directories (each with a result.json)")->required();
  cmd->callback([directories] { summarize(*directories); });
}

}  // namespace tres::cli
