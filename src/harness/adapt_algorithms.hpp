#pragma once
// The algorithms of `tres adapt`, one small adapter each: how its options and budget become
// its configuration, what config.json records of it, how many robot trials it makes, and how
// it runs on the harness's journaled robot. The harness (adapt.cpp) does everything common:
// the run directory, resume, ground truth, result.json. Adding an algorithm = one entry in
// algorithms() (adapt_algorithms.cpp) and one run function.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/field_reader.hpp"
#include "harness/adapt.hpp"
#include "harness/run_directory.hpp"

namespace tres::harness {

// What an adapter has to work with during a run.
struct RunContext {
  const AdaptConfig& config;
  const platform::Platform& platform;
  const std::filesystem::path& directory;
  adaptation::JournaledRobot& robot;  // the algorithm's only way to the robot
  // Its one-leg actions, journaled in actions.jsonl: for algorithms that ask for them
  // (Algorithm::one_leg_actions), nullptr for the others.
  adaptation::JournaledActionRobot* actions;
  std::FILE* out;  // progress; nullptr: nowhere
};

// What every algorithm returns; the harness adds ground truth and writes result.json as
// algorithm, damage, seed, budget, <settings>, trials, planned_trials, robot_time_s,
// controller, best_trial, <about_best>, measured_displacement, true_displacement,
// reference_true_displacement, <details>, tres_version and the timing fields.
struct AlgorithmOutcome {
  adaptation::Parameters best;          // the tried controller with the best measurement
  std::optional<double> best_measured;  // its on-board estimate; empty when all were lost
  std::uint64_t best_trial = 0;
  std::size_t trials = 0;  // robot trials made
  double robot_time = 0;   // their durations' sum [s]
  nlohmann::ordered_json settings = nlohmann::ordered_json::object();
  nlohmann::ordered_json about_best = nlohmann::ordered_json::object();
  std::optional<FinalChoice> final_choice;           // t-resilience
  std::optional<std::vector<Candidate>> candidates;  // controllers tried, scored by the harness
  std::optional<double> prior_compute_time;          // computing done beforehand for it [s]
  // The wall time it waited for the robot, for an algorithm that computes while the robot
  // runs (the harness's timing of robot calls would count that time as waiting) [s].
  std::optional<double> robot_wait;
  nlohmann::ordered_json details = nlohmann::ordered_json::object();
  std::vector<std::pair<std::string, std::string>> files;  // extra files: name, content
};

struct Algorithm {
  const char* name;
  const char* title;  // for the header line
  // Fills the algorithm's part of a new run's config from the options (core::InputError
  // naming the bad option).
  void (*configure)(const AdaptOptions&, AdaptConfig&);
  std::size_t (*planned_trials)(const AdaptConfig&);
  // config.json: fields after "budget" (at least "params") and after "robot".
  nlohmann::ordered_json (*config_head)(const AdaptConfig&);
  nlohmann::ordered_json (*config_tail)(const AdaptConfig&);
  void (*read_config)(const core::FieldReader&, AdaptConfig&);  // the inverse of both
  std::string (*header)(const AdaptConfig&);  // second line of the progress header
  AlgorithmOutcome (*run)(RunContext&);
  bool one_leg_actions = false;  // it asks the robot for one-leg actions (RunContext::actions)
  bool budget_variants = false;  // --budget tests and time are two variants of it (Table 5)
  std::vector<AlgorithmOption> options;  // the options it owns (its adapter reads them)
};

// For an adapter whose config.json part has no fields (config_head or config_tail).
nlohmann::ordered_json no_fields(const AdaptConfig&);

const std::vector<Algorithm>& algorithms();
// core::InputError listing the known names when there is no such algorithm.
const Algorithm& find_algorithm(const std::string& name);
std::string algorithm_names();  // "t-resilience | local-search | ..."
// Whether `algorithm` has two budget variants; false for unknown names.
bool has_budget_variants(const std::string& algorithm);

// Every algorithm option once, with the algorithms that declare it (in table order).
struct AlgorithmFlag {
  AlgorithmOption option;
  std::vector<std::string> owners;
};
std::vector<AlgorithmFlag> algorithm_flags();

// core::InputError for an algorithm option given with an algorithm that does not declare it
// (naming the ones that do), or below its minimum.
void check_algorithm_options(const AdaptOptions& options, const std::string& algorithm);

// Reads a predefined-controllers file (`tres predefined learn`) of the platform's
// controllers, core::InputError naming it.
std::vector<adaptation::Parameters> read_controllers_file(const platform::Platform& platform,
                                                          const std::string& path);
// The JSON of a predefined-controllers file; InputError when there is no such file.
nlohmann::json read_predefined_file(const std::string& path);
// The same from a file already read; `path` names it in messages.
std::vector<adaptation::Parameters> controllers_of(const platform::Platform& platform,
                                                   const nlohmann::json& file,
                                                   const std::string& path);

}  // namespace tres::harness
