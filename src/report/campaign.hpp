#pragma once
// Gathering a campaign's data for `tres report`: every run directory under one or more
// campaign directories (DIR/<run>/ or DIR/<folder>/<run>/), read once into plain records. Nothing
// here computes a statistic or writes a file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform/platform.hpp"

namespace tres::report {

// One trajectory pose at the end of a control step, relative to the start (m, m, rad).
using Pose = platform::Pose;

// ground_truth.json: what the harness measured after the run (optional file).
struct GroundTruthRecord {
  std::optional<double> chosen_distance, reference_distance;
  std::vector<Pose> chosen_trajectory, reference_trajectory;
};

// One of a predefined run's candidate controllers.
struct Candidate {
  std::vector<double> controller;  // empty when result.json does not give it
  std::optional<double> measured, true_distance, learned_true_distance;
};

// One point of T-Resilience's final front (pareto.json).
struct ParetoPoint {
  double self_performance = 0, predicted_discrepancy = 0;
};

// A trial after which a run's best measured controller changed, and that controller's ground
// truth (result.json's best_so_far; harness/run_format.hpp).
struct BestSoFar {
  std::uint64_t trial = 0;
  std::optional<double> true_distance;  // none: the physics diverged
};

// The algorithm and its budget variant ("tests" or "time"; none for one-variant algorithms).
struct Variant {
  std::string algorithm;
  std::optional<std::string> budget;
  bool operator==(const Variant&) const = default;
  auto operator<=>(const Variant&) const = default;
};

struct RunRecord {
  std::filesystem::path directory;
  Variant variant;
  std::string group;   // the platform's case name, or the canonical damage
  std::string title;   // the case's title on the run's platform, or the damage
  std::string damage;  // canonical
  std::uint64_t seed = 0;
  std::string preset;    // empty when config.json does not say
  std::string settings;  // config.json's params, as text: a run's settings beyond the preset
  int trials = 0;
  double robot_time_s = 0, compute_time_s = 0, wall_time_s = 0;
  double prior_compute_time_s = 0;               // computing done beforehand for it (IT&E's map)
  std::optional<double> measured;                // on-board estimate of the result; none: lost
  std::optional<double> true_distance;           // ground truth of the result
  std::optional<double> reference_distance;      // ground truth of the reference gait, same robot
  std::optional<double> transferable_threshold;  // T-Resilience's final-choice bound (m)
  std::optional<ParetoPoint> final_choice;
  std::vector<Candidate> candidates;                  // predefined runs
  std::vector<ParetoPoint> pareto;                    // T-Resilience runs
  std::optional<std::vector<BestSoFar>> best_so_far;  // none: not recorded (older runs)
  std::optional<GroundTruthRecord> ground_truth;
  std::optional<std::size_t> lost_trials;      // trials whose tracking was lost; none: no journal
  std::optional<std::string> inferred_damage;  // a self-model update's last model, canonical
  std::shared_ptr<const platform::PublishedResults> published;  // the run's platform's, if any
};

// A directory that looks like a run (it has a config.json) but cannot be used.
struct SkippedRun {
  std::filesystem::path directory;
  std::string reason;  // "unfinished (no result.json)" or what is wrong with its files
};

struct Campaign {
  std::vector<std::filesystem::path> roots;  // the directories the runs were found under
  std::vector<RunRecord> runs;               // sorted by group, variant, seed
  std::vector<SkippedRun> unfinished, unreadable;
  // The published results of the runs' platform, printed beside the campaign's; none when the
  // platform has none or the runs are of several platforms.
  std::shared_ptr<const platform::PublishedResults> published;
};

// Reads every run directory under each root (several campaigns, or a campaign and other
// runs, make one report). Throws core::InputError when a root is not a directory or holds no
// run directory at all, and when one run is found twice (same case, algorithm, variant, seed,
// preset and settings: a copy, or directories given that overlap), as it would count twice in
// every median.
Campaign read_campaign(const std::vector<std::filesystem::path>& roots);

// How the report names a run directory: relative to its root when there is one root, as
// found (root included) when there are several.
std::string shown_path(const Campaign& campaign, const std::filesystem::path& directory);

// The platform's named case when `damage_given` names it or `damage` is its canonical text;
// otherwise `damage` itself.
std::string case_group(const platform::Platform& platform, const std::string& damage_given,
                       const std::string& damage);

// Groups in report order: named cases first (a platform's named cases), then other damages
// alphabetically.
bool group_before(const std::string& a, const std::string& b);

}  // namespace tres::report
