#pragma once
// The algorithms of `tres adapt`, one file each in harness/algorithms/, and their registry
// (algorithms()). An algorithm's entry declares everything the rest derives from it: its
// options, how they and its presets or budget become its settings (of its own type, kept in
// AdaptConfig::settings), the fields config.json records of them, how many robot trials it
// makes, how it runs on the harness's journaled robot, its stream in campaign seeds and its
// label in the report. The harness (adapt.cpp) does everything common: the run directory,
// resume, ground truth, result.json. Adding an algorithm = one file defining its entry, and
// in the registry (adapt_algorithms.cpp) its declaration and its place in the table.
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <functional>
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
  // The damage the candidates were learned for, where the harness scores them too ("": unsaid).
  std::string candidates_learned_on;
  std::optional<double> prior_compute_time;  // computing done beforehand for it [s]
  // The wall time it waited for the robot, for an algorithm that computes while the robot
  // runs (the harness's timing of robot calls would count that time as waiting) [s].
  std::optional<double> robot_wait;
  nlohmann::ordered_json details = nlohmann::ordered_json::object();
  std::vector<std::pair<std::string, std::string>> files;  // extra files: name, content
};

// An adapter with its settings type erased: the functions on a run's configuration.
struct ErasedAdapter {
  std::function<AlgorithmSettings(const AdaptOptions&, const AdaptConfig&)> configure;
  std::function<AlgorithmSettings(const core::FieldReader&, const AdaptConfig&)> read_config;
  std::function<nlohmann::ordered_json(const AdaptConfig&)> config_head, config_tail;
  std::function<std::size_t(const AdaptConfig&)> planned_trials;
  std::function<std::string(const AdaptConfig&)> header;
  std::function<AlgorithmOutcome(RunContext&)> run;
};

// What an algorithm's file defines: a class of functions on its own settings type.
template <class A>
concept AlgorithmAdapter = requires(const AdaptOptions& o, const core::FieldReader& r,
                                    const AdaptConfig& c, const typename A::Settings& s,
                                    RunContext& run) {
  // A new run's settings from the options and the run's common configuration, validated
  // (core::InputError naming the bad option).
  { A::configure(o, c) } -> std::same_as<typename A::Settings>;
  // The settings config.json recorded, validated (core::InputError naming the field).
  { A::read_config(r, c) } -> std::same_as<typename A::Settings>;
  // config.json's fields after "budget" (at least "params"), which read_config reads back.
  { A::config_head(c, s) } -> std::same_as<nlohmann::ordered_json>;
  { A::planned_trials(s) } -> std::same_as<std::size_t>;  // its exact robot trial count
  { A::header(c, s) } -> std::same_as<std::string>;       // the header's second line
  { A::run(run, s) } -> std::same_as<AlgorithmOutcome>;
};
// Fields of config.json after "robot", for an adapter that has some (read_config reads them).
template <class A>
concept HasConfigTail = requires(const AdaptConfig& c, const typename A::Settings& s) {
  { A::config_tail(c, s) } -> std::same_as<nlohmann::ordered_json>;
};

template <AlgorithmAdapter A>
ErasedAdapter adapter_of() {
  using S = typename A::Settings;
  auto of = [](const AdaptConfig& c) -> const S& { return c.settings.as<S>(); };
  return {
      .configure = [](const AdaptOptions& o,
                      const AdaptConfig& c) { return AlgorithmSettings(A::configure(o, c)); },
      .read_config = [](const core::FieldReader& r,
                        const AdaptConfig& c) { return AlgorithmSettings(A::read_config(r, c)); },
      .config_head = [of](const AdaptConfig& c) { return A::config_head(c, of(c)); },
      .config_tail =
          [of](const AdaptConfig& c) {
            if constexpr (HasConfigTail<A>)
              return A::config_tail(c, of(c));
            else
              return nlohmann::ordered_json::object();
          },
      .planned_trials = [of](const AdaptConfig& c) { return A::planned_trials(of(c)); },
      .header = [of](const AdaptConfig& c) { return A::header(c, of(c)); },
      .run = [of](RunContext& run) { return A::run(run, of(run.config)); }};
}

// Where an algorithm stands in `tres campaign` (experiments/campaign.hpp).
struct CampaignIdentity {
  // Its stream in the derivation of the campaign's run seeds: fixed once campaigns have run
  // it (their run directories resume with these seeds), and no other algorithm's. The streams
  // are 0, 1, 2, ... in the order algorithms were added.
  std::size_t seed_stream;
  bool paper = false;  // one of the paper's: `tres campaign --algorithms all` runs it
};

struct Algorithm {
  const char* name;
  const char* title;  // for the header line
  const char* label;  // in the report's tables and figures
  CampaignIdentity campaign;
  std::vector<AlgorithmOption> options;  // the options it owns (its adapter reads them)
  bool one_leg_actions = false;  // it asks the robot for one-leg actions (RunContext::actions)
  bool budget_variants = false;  // --budget tests and time are two variants of it (Table 5)
  ErasedAdapter adapter;

  AlgorithmSettings configure(const AdaptOptions& o, const AdaptConfig& c) const {
    return adapter.configure(o, c);
  }
  AlgorithmSettings read_config(const core::FieldReader& r, const AdaptConfig& c) const {
    return adapter.read_config(r, c);
  }
  std::size_t planned_trials(const AdaptConfig& c) const { return adapter.planned_trials(c); }
  std::string header(const AdaptConfig& c) const { return adapter.header(c); }
  AlgorithmOutcome run(RunContext& context) const { return adapter.run(context); }
};

const std::vector<Algorithm>& algorithms();
// core::InputError listing the known names when there is no such algorithm.
const Algorithm& find_algorithm(const std::string& name);
std::string algorithm_names();  // "t-resilience | local-search | ..."
// Whether `algorithm` has two budget variants; false for unknown names.
bool has_budget_variants(const std::string& algorithm);
// The report's label of `algorithm`; an unknown name is its own label.
std::string algorithm_label(const std::string& algorithm);
// Whether `algorithm` is one of the paper's (CampaignIdentity::paper); false for unknown names.
bool is_paper_algorithm(const std::string& algorithm);

// Every algorithm option once, with the algorithms that declare it (in table order).
struct AlgorithmFlag {
  AlgorithmOption option;
  std::vector<std::string> owners;
};
std::vector<AlgorithmFlag> algorithm_flags();

// core::InputError for an algorithm option given with an algorithm that does not declare it
// (naming the ones that do), or below its minimum.
void check_algorithm_options(const AdaptOptions& options, const std::string& algorithm);

// ---- What adapters share in declaring their options

// --preset, of every algorithm with presets (a campaign gives its --preset to them).
inline const AlgorithmOption kPresetOption = {
    "--preset",
    "paper: the paper's set-up; quick: about a minute on two cores (self-modeling: its "
    "computing only, not its 25 or 11 actions) [paper]",
    true};

// An option that overrides one whole-number setting of Params, declared once: the option and
// the setting it sets.
template <class Params>
struct SizeOption {
  AlgorithmOption option;
  std::size_t Params::*setting;
};

// `params` with the sizes the options give (their minimums already checked, see
// check_algorithm_options).
template <class Params, std::size_t N>
Params with_sizes(const AdaptOptions& o, const SizeOption<Params> (&options)[N], Params params) {
  for (const SizeOption<Params>& s : options)
    if (const std::optional<long long> value = o.integer(s.option.flag))
      params.*s.setting = static_cast<std::size_t>(*value);
  return params;
}

// The options of an algorithm: `first`, then the size options' declarations, then `last`.
template <class Params, std::size_t N>
std::vector<AlgorithmOption> options_of(std::vector<AlgorithmOption> first,
                                        const SizeOption<Params> (&sizes)[N],
                                        const std::vector<AlgorithmOption>& last = {}) {
  for (const SizeOption<Params>& s : sizes) first.push_back(s.option);
  first.insert(first.end(), last.begin(), last.end());
  return first;
}

// An on/off switch given with `flag`, or `preset` (core::InputError for another word).
bool on_off_option(const AdaptOptions& o, const char* flag, bool preset);

}  // namespace tres::harness
