#pragma once
// The run directory of `tres adapt` (docs/run-directory.md), file by file, as C++ types with one
// writer and one reader each: the harness writes them, `tres report`, `tres summarize` and
// `tres campaign` read them. config.json is AdaptConfig's (adapt.hpp: config_json and
// config_from_json); trials.jsonl and actions.jsonl are the journals (src/adaptation). Readers
// take directories of format 1 (before platforms) and 2, and name the file and the field of
// anything they cannot use.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "platform/platform.hpp"

namespace tres::harness {

inline constexpr const char* kConfigFile = "config.json";
inline constexpr const char* kTrialsFile = "trials.jsonl";
inline constexpr const char* kActionsFile = "actions.jsonl";
inline constexpr const char* kResultFile = "result.json";
inline constexpr const char* kGroundTruthFile = "ground_truth.json";
inline constexpr const char* kParetoFile = "pareto.json";
inline constexpr const char* kTransfersFile = "transfers.jsonl";
inline constexpr const char* kGenerationsFile = "generations.csv";
inline constexpr const char* kRequestLogFile = "robot-requests.jsonl";

// T-Resilience's final choice (trial 26): the best transferable controller of the front.
struct FinalChoice {
  std::uint64_t trial_id = 0;
  adaptation::Parameters controller;
  double self_performance = 0;
  std::optional<double> predicted_discrepancy;
  std::optional<double> measured_displacement;
};

// One controller a predefined run tried, with its ground truth (harness only).
struct Candidate {
  std::uint64_t trial_id = 0;
  adaptation::Parameters controller;
  std::optional<double> measured_displacement;
  std::string lost_reason;
  // Ground truth, when the harness could score it (a simulated robot): on the damaged robot,
  // and on the robot the controllers were learned for when their file says which.
  bool scored = false, scored_where_learned = false;
  std::optional<double> true_displacement, learned_true_displacement;  // empty: diverged
};

// Every trial after which the best measured controller changed, with that controller's ground
// truth (harness only, simulated robots): after k trials the best is the last entry with
// trial_id <= k (before the first, none: every trial so far was lost). The report's
// trials-to-quality figure reads it.
struct BestSoFar {
  std::uint64_t trial_id = 0;
  double measured_displacement = 0;
  std::optional<double> true_displacement;  // empty: the physics diverged
};

// result.json: what a finished run found. Fields in the file's order.
struct RunResult {
  std::string algorithm;
  std::string damage;  // canonical
  std::uint64_t seed = 0;
  std::optional<std::string> budget;  // absent in runs before --budget
  nlohmann::ordered_json settings = nlohmann::ordered_json::object();  // e.g. preset, sizes
  std::size_t trials = 0, planned_trials = 0;
  double robot_time_s = 0;
  adaptation::Parameters controller;
  std::uint64_t best_trial = 0;
  nlohmann::ordered_json about_best = nlohmann::ordered_json::object();  // e.g. self_performance
  std::optional<double> measured_displacement;  // on-board estimate; empty when all were lost
  std::optional<double> true_displacement;      // ground truth; empty for a real robot
  std::optional<double> reference_true_displacement;
  std::optional<FinalChoice> final_choice;            // t-resilience
  std::optional<std::vector<Candidate>> candidates;   // predefined
  std::optional<std::vector<BestSoFar>> best_so_far;  // absent: a real robot, or an older run
  nlohmann::ordered_json details = nlohmann::ordered_json::object();  // the algorithm's own
  std::string tres_version;
  double compute_time_s = 0, wall_time_s = 0;
  // Computing done once beforehand that the run needs (IT&E: making its map), not part of
  // compute_time_s; the report adds it to the run's duration. Absent: none.
  std::optional<double> prior_compute_time_s;
  std::string finished;  // UTC time stamp
};
// The field of RunResult::details where self-modeling records its chosen model's genome.
inline constexpr const char* kChosenModelField = "model";
// The field where a self-model update records the damage of the model in use at the end (the
// damage text of the platform, "none" when it never moved): the harness scores it against the
// run's damage, which the algorithm never saw.
inline constexpr const char* kInferredDamageField = "inferred_damage";
nlohmann::ordered_json result_json(const RunResult& result);
// core::InputError naming `what` (the file) and the field.
RunResult result_from_json(const nlohmann::ordered_json& json, const std::string& what);
RunResult read_result(const std::filesystem::path& directory);

// The fields of result.json that depend on timing: all others are the same for the same
// configuration, whatever the threads and however often the run was interrupted.
inline constexpr const char* kTimingFields[] = {"compute_time_s", "wall_time_s", "finished"};

// ground_truth.json: what motion capture saw of the chosen controller and of the reference
// controller on the damaged robot (the report's Fig. 9). Written by the harness only.
struct TrueTrialRecord {
  std::optional<double> true_displacement;                // empty when the physics diverged
  std::optional<std::vector<platform::Pose>> trajectory;  // empty when diverged
};
struct GroundTruthRecord {
  TrueTrialRecord chosen, reference;
};
nlohmann::ordered_json ground_truth_json(const GroundTruthRecord& truth);
GroundTruthRecord read_ground_truth(const std::filesystem::path& directory);

// pareto.json: T-Resilience's final front (performance in the self-model, predicted
// discrepancy).
struct ParetoPoint {
  adaptation::Parameters controller;
  double self_performance = 0;
  std::optional<double> predicted_discrepancy;
};
nlohmann::ordered_json pareto_json(const std::vector<ParetoPoint>& front);
std::vector<ParetoPoint> read_pareto(const std::filesystem::path& directory);

// What a reader of results needs of config.json, read leniently (a run of any format, and
// runs of other programs' versions): the platform, the damage as given, the preset and the
// algorithm's parameters.
struct RunLabels {
  std::string platform;                      // "hexapod" for format 1
  std::optional<std::string> platform_file;  // the robot description of a file platform
  std::string damage_given;
  std::string preset;  // empty when not said
  std::optional<nlohmann::json> params;
};
RunLabels read_labels(const std::filesystem::path& directory);

// How many of a finished run's trials (trials.jsonl) its robot's sensors lost; none when the run
// has no journal. Read without checking the journal's checksums (adaptation::
// read_finished_journal), so runs written before lines carried them are read too.
std::optional<std::size_t> read_lost_trials(const std::filesystem::path& directory);

}  // namespace tres::harness
