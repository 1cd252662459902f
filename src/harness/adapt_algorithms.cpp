#include "harness/adapt_algorithms.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "baselines/trials.hpp"
#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "harness/ite_adapter.hpp"
#include "harness/predefined_controllers.hpp"
#include "harness/progress.hpp"
#include "harness/t_resilience_variants.hpp"

namespace tres::harness {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr const char* kGenerationsHeader =
    "generation,trials,best_self_performance,best_predicted_discrepancy,evaluations,cache_hits,"
    "elapsed_s";

// A size given with `flag` (its minimum already checked, see check_algorithm_options), or the
// preset's.
std::size_t size_option(const AdaptOptions& o, const char* flag, std::size_t preset) {
  const std::optional<long long> value = o.integer(flag);
  return value ? static_cast<std::size_t>(*value) : preset;
}

// An on/off switch given with `flag`, or `preset`.
bool on_off_option(const AdaptOptions& o, const char* flag, bool preset) {
  const std::optional<std::string> value = o.text(flag);
  if (!value) return preset;
  if (*value == "on") return true;
  if (*value == "off") return false;
  throw core::InputError(fmt::format("{} '{}' is not allowed: use on or off", flag, *value));
}

// =======================================================================================
// T-Resilience

void configure_t_resilience(const AdaptOptions& o, AdaptConfig& config) {
  config.self_model = platform_of(config).self_model_settings();
  config.preset = o.text("--preset").value_or("paper");
  config.params = preset_params(config.preset);
  config.params.population = size_option(o, "--population", config.params.population);
  config.params.generations = size_option(o, "--generations", config.params.generations);
  config.params.transfer_every = size_option(o, "--transfer-every", config.params.transfer_every);
  // A remote robot takes real time, which overlapping turns into evolution for no loss of
  // quality measured (docs/results/README.md, "Adaptation in robot time"); the built-in one
  // answers at once, and keeps the paper's schedule.
  config.params.overlap = on_off_option(o, "--overlap", o.robot.has_value());
  if (config.params.transfer_every > config.params.generations)
    throw core::InputError(fmt::format(
        "--transfer-every ({}) must not exceed --generations ({}): there would be no transfer "
        "during the run",
        config.params.transfer_every, config.params.generations));
  resilience::validate(config.params);
  if (const NamedVariant* v = find_t_resilience_variant(config.algorithm)) {
    config.variant = v->variant;
    config.transferability = transferability_gp();
  }
}

std::size_t t_resilience_trials(const AdaptConfig& c) {
  return resilience::planned_trials(c.params);
}

ordered_json t_resilience_head(const AdaptConfig& c) {
  ordered_json j;
  j["preset"] = c.preset;
  j["params"] = {{"population", c.params.population},
                 {"generations", c.params.generations},
                 {"transfer_every", c.params.transfer_every},
                 {"levels", c.params.levels},
                 {"mutation_probability", c.params.mutation_probability},
                 {"transferable_threshold", c.params.transferable_threshold},
                 {"overlap", c.params.overlap}};
  return j;
}

ordered_json t_resilience_tail(const AdaptConfig& c) {
  ordered_json j;
  j["self_model"] = c.self_model;
  if (find_t_resilience_variant(c.algorithm)) {
    j.update(variant_config_json(c.variant, c.transferability));
    return j;
  }
  j["regression"] = {{"type", "linear-nu-svr"},
                     {"descriptor", platform_of(c).descriptor_text()},
                     {"nu", c.regression.nu},
                     {"c", c.regression.c},
                     {"tolerance", c.regression.tolerance},
                     {"cache_mb", c.regression.cache_mb},
                     {"shrinking", c.regression.shrinking}};
  return j;
}

void read_t_resilience(const core::FieldReader& r, AdaptConfig& c) {
  c.preset = r.get<std::string>("preset");
  c.params.population = r.get<std::size_t>("params.population");
  c.params.generations = r.get<std::size_t>("params.generations");
  c.params.transfer_every = r.get<std::size_t>("params.transfer_every");
  c.params.levels = r.get<int>("params.levels");
  c.params.mutation_probability = r.get<double>("params.mutation_probability");
  c.params.transferable_threshold = r.get<double>("params.transferable_threshold");
  // Runs made before overlapping trials existed did not overlap.
  c.params.overlap = r.find<bool>("params.overlap").value_or(false);
  resilience::validate(c.params);
  c.self_model = platform_of(c).read_self_model_settings(r.get<json>("self_model"), r.what());
  if (find_t_resilience_variant(c.algorithm)) {
    read_variant_config(r, c.variant, c.transferability);
    return;
  }
  c.regression.nu = r.get<double>("regression.nu");
  c.regression.c = r.get<double>("regression.c");
  c.regression.tolerance = r.get<double>("regression.tolerance");
  c.regression.cache_mb = r.get<double>("regression.cache_mb");
  c.regression.shrinking = r.get<bool>("regression.shrinking");
}

std::string t_resilience_header(const AdaptConfig& config) {
  const std::size_t planned = resilience::planned_trials(config.params);
  const resilience::Params preset = preset_params(config.preset);
  const bool resized = preset.population != config.params.population ||
                       preset.generations != config.params.generations ||
                       preset.transfer_every != config.params.transfer_every;
  return fmt::format(
      ", preset {}{}\n  population {}, {} generations, a robot trial every {} generations: {} "
      "trials ({} + the final choice){}",
      config.preset, resized ? " resized by the options below" : "", config.params.population,
      config.params.generations, config.params.transfer_every, planned, planned - 1,
      config.params.overlap ? ", each learned at the next transfer (overlapping)" : "");
}

class Harness final : public resilience::Observer {
 public:
  Harness(const AdaptConfig& config, const fs::path& dir, const adaptation::JournaledRobot& journal,
          std::FILE* out)
      : config_(config),
        journal_(journal),
        out_(out),
        tty_(out && ::isatty(::fileno(out))),
        planned_(resilience::planned_trials(config.params)),
        generations_(dir / kGenerationsFile, std::string(kGenerationsHeader)),
        transfers_(dir / kTransfersFile, std::nullopt),
        start_(std::chrono::steady_clock::now()) {
    // An empty journal has nothing to confirm: regenerate at once.
    commit();
  }

  void on_generation(const resilience::GenerationReport& r) override {
    const double elapsed = seconds();
    const bool finite = std::isfinite(r.best_self_performance);
    generations_.add(fmt::format(
        "{},{},{},{},{},{},{:.3f}", r.generation, r.trials,
        finite ? fmt::format("{}", r.best_self_performance) : "",
        r.best_predicted_discrepancy ? fmt::format("{}", *r.best_predicted_discrepancy) : "",
        r.evaluations, r.cache_hits, elapsed));
    if (!out_) return;
    last_ = r;
    const std::size_t step = std::max<std::size_t>(1, r.generations / 10);
    if (tty_) {
      if (elapsed - last_draw_ < 0.1 && r.generation != r.generations) return;
      last_draw_ = elapsed;
      fmt::print(out_, "\r{}\x1b[K", progress_line(r, elapsed));
      drawn_ = true;
    } else if (r.generation % step == 0 || r.generation == r.generations) {
      fmt::print(out_, "{}\n", progress_line(r, elapsed));
    }
    std::fflush(out_);
  }

  void on_transfer(const resilience::Transfer& t) override {
    ordered_json line;
    line["trial_id"] = t.trial_id;
    line["generation"] = t.generation;
    line["learned_at"] = t.learned_at;
    line["controller"] = t.parameters;
    line["self_performance"] = t.self_performance;
    line["predicted_discrepancy"] = optional_json(t.predicted_discrepancy);
    line["performance"] = optional_json(t.measurement.performance);
    line["lost_reason"] = t.measurement.lost_reason;
    line["discrepancy"] = optional_json(t.discrepancy);
    line["final_choice"] = t.final_choice;
    transfers_.add(line.dump());
    // Once the journal has confirmed every trial it held, this is the run it belongs to.
    commit();
    if (!out_) return;
    const bool replayed = t.trial_id <= journal_.opened_with();
    std::string text =
        fmt::format("{} {:>2}/{} gen {:>4}  {}  F_self {:+.3f}", t.final_choice ? "final" : "trial",
                    t.trial_id, planned_, t.generation,
                    short_form(t.parameters, config_.params.levels), t.self_performance);
    text += t.predicted_discrepancy ? fmt::format("  predicted {:.3f}", *t.predicted_discrepancy)
                                    : std::string("  predicted -");
    if (t.measurement.performance)
      text += fmt::format("  estimate {:+.3f}  discrepancy {:.3f}", *t.measurement.performance,
                          *t.discrepancy);
    else
      text += fmt::format("  lost: {}", t.measurement.lost_reason);
    if (replayed) text += "  (from journal)";
    if (tty_ && drawn_) {
      fmt::print(out_, "\r{}\x1b[K\n", text);
      if (last_) {
        last_->trials = t.trial_id;
        fmt::print(out_, "{}\x1b[K", progress_line(*last_, seconds()));
      }
    } else {
      fmt::print(out_, "{}\n", text);
    }
    std::fflush(out_);
  }

  // Ends the progress line on a terminal.
  void finish_line() {
    if (out_ && tty_ && drawn_) fmt::print(out_, "\n");
    drawn_ = false;
  }

  // Replaces the derived files once the journal has confirmed every trial it held: a journal
  // holding more trials than the run makes belongs to another run, which the harness refuses
  // with the directory left byte for byte as it was.
  void commit() {
    if (journal_.replayed() < journal_.opened_with()) return;
    generations_.commit();
    transfers_.commit();
  }
  bool committed() const { return generations_.committed(); }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string progress_line(const resilience::GenerationReport& r, double elapsed) const {
    const double rate = elapsed > 0 ? r.evaluations / elapsed : 0;
    const double eta =
        r.generation > 0 ? elapsed / r.generation * (r.generations - r.generation) : 0;
    return fmt::format(
        "gen {:>4}/{}  trials {:>2}/{}  best F_self {:+.3f}  best predicted discrepancy {}  "
        "{:.0f} eval/s  ETA {}",
        r.generation, r.generations, r.trials, planned_, r.best_self_performance,
        r.best_predicted_discrepancy ? fmt::format("{:.3f}", *r.best_predicted_discrepancy) : "-",
        rate, clock_text(eta));
  }

  const AdaptConfig& config_;
  const adaptation::JournaledRobot& journal_;
  std::FILE* out_;
  bool tty_;
  std::size_t planned_;
  DerivedFile generations_, transfers_;
  std::chrono::steady_clock::time_point start_;
  std::optional<resilience::GenerationReport> last_;
  double last_draw_ = -1;
  bool drawn_ = false;
};

std::vector<ParetoPoint> pareto_of(const resilience::Result& result) {
  std::vector<ParetoPoint> front;
  for (const resilience::ParetoEntry& e : result.pareto)
    front.push_back({e.parameters, e.self_performance, e.predicted_discrepancy});
  return front;
}

AlgorithmOutcome run_t_resilience(RunContext& run) {
  const AdaptConfig& config = run.config;
  const std::unique_ptr<adaptation::SelfModel> self_model =
      run.platform.self_model(config.self_model);
  regression::LinearNuSvr regression(config.regression);
  regression::GaussianProcess transferability(config.transferability);
  const bool variant = find_t_resilience_variant(config.algorithm) != nullptr;
  Harness harness(config, run.directory, run.robot, run.out);
  resilience::Result result;
  try {
    result = variant ? resilience::run_variant(config.params, config.variant, *self_model,
                                               run.robot, transferability, config.seed, &harness)
                     : resilience::run(config.params, *self_model, run.robot, regression,
                                       config.seed, &harness);
  } catch (...) {
    harness.finish_line();
    throw;
  }
  harness.finish_line();
  harness.commit();

  AlgorithmOutcome outcome;
  outcome.best = result.best;
  outcome.best_measured = result.best_measured;
  outcome.best_trial = result.best_trial;
  outcome.trials = result.transfers.size();
  outcome.robot_time = result.robot_time;
  outcome.robot_wait = result.robot_wait;
  outcome.settings["preset"] = config.preset;
  outcome.settings["population"] = config.params.population;
  outcome.settings["generations"] = config.params.generations;
  outcome.settings["transfer_every"] = config.params.transfer_every;
  outcome.settings["overlap"] = config.params.overlap;
  const resilience::Transfer& best = result.transfers.at(result.best_trial - 1);
  const resilience::Transfer& final_transfer = result.transfers.back();
  outcome.about_best["self_performance"] = best.self_performance;
  if (!result.stopped_early)  // otherwise there was no final choice
    outcome.final_choice = FinalChoice{
        final_transfer.trial_id, final_transfer.parameters, final_transfer.self_performance,
        final_transfer.predicted_discrepancy, final_transfer.measurement.performance};
  if (variant) outcome.details["stopped_early"] = result.stopped_early;
  outcome.details["pareto_size"] = result.pareto.size();
  outcome.details["evaluations"] = result.evaluations;
  outcome.details["cache_hits"] = result.cache_hits;
  outcome.files.emplace_back(kParetoFile, pareto_json(pareto_of(result)).dump(2) + "\n");
  return outcome;
}

// =======================================================================================
// The compared algorithms: every trial on a line, the common outcome from baselines::Result.

class TrialPrinter final : public baselines::Observer {
 public:
  TrialPrinter(const RunContext& run, std::size_t planned, std::size_t per_iteration = 0)
      : journal_(run.robot),
        out_(run.out),
        levels_(run.platform.levels()),
        planned_(planned),
        per_iteration_(per_iteration) {}

  void on_trial(const baselines::Trial& t) override {
    if (t.new_best) best_ = t.measurement.performance;
    if (!out_) return;
    std::string text = fmt::format("trial {:>2}/{}", t.trial_id, planned_);
    if (per_iteration_ > 0)
      text += fmt::format("  iteration {}/{}", (t.trial_id - 1) / per_iteration_ + 1,
                          planned_ / per_iteration_);
    text += fmt::format("  {}", short_form(t.parameters, levels_));
    text += t.measurement.performance
                ? fmt::format("  estimate {:+.3f}", *t.measurement.performance)
                : fmt::format("  lost: {}", t.measurement.lost_reason);
    text += fmt::format("  best {}", best_ ? fmt::format("{:+.3f}", *best_) : std::string("-"));
    if (t.new_best) text += " (new)";
    if (t.trial_id <= journal_.opened_with()) text += "  (from journal)";
    fmt::print(out_, "{}\n", text);
    std::fflush(out_);
  }

 private:
  const adaptation::JournaledRobot& journal_;
  std::FILE* out_;
  int levels_;
  std::size_t planned_, per_iteration_;
  std::optional<double> best_;
};

AlgorithmOutcome common_outcome(const baselines::Result& result) {
  AlgorithmOutcome outcome;
  outcome.best = result.best;
  outcome.best_measured = result.best_measured;
  outcome.best_trial = result.best_trial;
  outcome.trials = result.trials.size();
  outcome.robot_time = result.robot_time;
  return outcome;
}

// ---- local search

void configure_local_search(const AdaptOptions& o, AdaptConfig& config) {
  config.local_search = local_search_params(config.budget);
  config.local_search.trials = size_option(o, "--trials", config.local_search.trials);
  baselines::validate(config.local_search);
}
std::size_t local_search_trials(const AdaptConfig& c) {
  return baselines::planned_trials(c.local_search);
}
ordered_json local_search_head(const AdaptConfig& c) {
  ordered_json j;
  j["params"] = {{"trials", c.local_search.trials},
                 {"levels", c.local_search.levels},
                 {"step", c.local_search.step}};
  return j;
}
void read_local_search(const core::FieldReader& r, AdaptConfig& c) {
  c.local_search.trials = r.get<std::size_t>("params.trials");
  c.local_search.levels = r.get<int>("params.levels");
  c.local_search.step = r.get<double>("params.step");
  baselines::validate(c.local_search);
}
std::string local_search_header(const AdaptConfig& c) {
  return fmt::format(
      ", budget {}\n  {} trials: a random controller, then perturbations of the best "
      "(deviations of -{}, 0, +{} per parameter)",
      c.budget, c.local_search.trials, c.local_search.step, c.local_search.step);
}
AlgorithmOutcome run_local_search(RunContext& run) {
  TrialPrinter printer(run, local_search_trials(run.config));
  const baselines::LocalSearchResult result =
      baselines::local_search(run.config.local_search, run.platform.parameter_count(), run.robot,
                              run.config.seed, &printer);
  AlgorithmOutcome outcome = common_outcome(result);
  outcome.details["accepted_trials"] = result.accepted;
  return outcome;
}

// ---- policy gradient

void configure_policy_gradient(const AdaptOptions& o, AdaptConfig& config) {
  config.policy_gradient = policy_gradient_params(config.budget);
  auto& p = config.policy_gradient;
  p.iterations = size_option(o, "--iterations", p.iterations);
  p.perturbations = size_option(o, "--perturbations", p.perturbations);
  baselines::validate(p);
}
std::size_t policy_gradient_trials(const AdaptConfig& c) {
  return baselines::planned_trials(c.policy_gradient);
}
ordered_json policy_gradient_head(const AdaptConfig& c) {
  const auto& p = c.policy_gradient;
  ordered_json j;
  j["params"] = {{"iterations", p.iterations},
                 {"perturbations", p.perturbations},
                 {"levels", p.levels},
                 {"step", p.step}};
  return j;
}
void read_policy_gradient(const core::FieldReader& r, AdaptConfig& c) {
  auto& p = c.policy_gradient;
  p.iterations = r.get<std::size_t>("params.iterations");
  p.perturbations = r.get<std::size_t>("params.perturbations");
  p.levels = r.get<int>("params.levels");
  p.step = r.get<double>("params.step");
  baselines::validate(p);
}
std::string policy_gradient_header(const AdaptConfig& c) {
  const auto& p = c.policy_gradient;
  return fmt::format(", budget {}\n  {} iterations of {} perturbations: {} trials", c.budget,
                     p.iterations, p.perturbations, baselines::planned_trials(p));
}
AlgorithmOutcome run_policy_gradient(RunContext& run) {
  const auto& p = run.config.policy_gradient;
  TrialPrinter printer(run, baselines::planned_trials(p), p.perturbations);
  const baselines::PolicyGradientResult result = baselines::policy_gradient(
      p, run.platform.parameter_count(), run.robot, run.config.seed, &printer);
  AlgorithmOutcome outcome = common_outcome(result);
  ordered_json iterations = ordered_json::array();
  for (const baselines::PolicyIteration& i : result.iterations)
    iterations.push_back(
        {{"controller", i.controller}, {"trials", i.trials}, {"updated", i.updated}});
  outcome.details["iterations"] = iterations;
  outcome.details["final_controller"] = result.final_controller;
  return outcome;
}

// ---- reference gait and predefined controllers: tried once each, no adaptation

ordered_json controllers_head(const AdaptConfig& c) {
  ordered_json j;
  if (!c.controllers_source.empty()) j["source"] = c.controllers_source;
  if (c.algorithm == "predefined") j["learned_on"] = c.controllers_learned_on;
  j["params"] = {{"controllers", c.controllers}};
  return j;
}
std::size_t controllers_trials(const AdaptConfig& c) {
  return c.controllers.size();
}
std::vector<adaptation::Parameters> read_controller_list(const platform::Platform& platform,
                                                         const json& list,
                                                         const std::string& what) {
  if (!list.is_array() || list.empty())
    throw core::InputError(fmt::format("{}: not a non-empty list of controllers", what));
  std::vector<adaptation::Parameters> controllers;
  for (const json& item : list) {
    if (!item.is_array())
      throw core::InputError(fmt::format("{}: a controller is not a list of numbers", what));
    adaptation::Parameters p;
    for (const json& value : item) {
      if (!value.is_number())
        throw core::InputError(fmt::format("{}: a controller value is not a number", what));
      p.push_back(value.get<double>());
    }
    try {
      platform.check_controller(p);
    } catch (const core::InputError& e) {
      throw core::InputError(
          fmt::format("{}: controller {}: {}", what, controllers.size() + 1, e.what()));
    }
    controllers.push_back(std::move(p));
  }
  return controllers;
}
void read_controllers(const core::FieldReader& r, AdaptConfig& c) {
  c.controllers =
      read_controller_list(platform_of(c), r.get<json>("params.controllers"), "params.controllers");
  if (c.algorithm != "predefined") return;
  c.controllers_source = r.get<std::string>("source");
  c.controllers_learned_on = r.get<std::string>("learned_on");
}
AlgorithmOutcome run_controllers(RunContext& run) {
  TrialPrinter printer(run, run.config.controllers.size());
  const baselines::Result result =
      baselines::try_controllers(run.robot, run.config.controllers, &printer);
  AlgorithmOutcome outcome = common_outcome(result);
  if (run.config.algorithm == "predefined") {
    outcome.candidates.emplace();
    for (const baselines::Trial& t : result.trials) {
      Candidate c;
      c.trial_id = t.trial_id;
      c.controller = t.parameters;
      c.measured_displacement = t.measurement.performance;
      c.lost_reason = t.measurement.lost_reason;
      outcome.candidates->push_back(std::move(c));
    }
  }
  return outcome;
}

void configure_reference(const AdaptOptions&, AdaptConfig& config) {
  config.controllers = {platform_of(config).reference_controller()};
}
std::string reference_header(const AdaptConfig&) {
  return "\n  one trial of the reference tripod gait (appendix C), no adaptation";
}

void configure_predefined(const AdaptOptions& o, AdaptConfig& config) {
  json file;
  if (const std::optional<std::string> path = o.text("--controllers")) {
    config.controllers_source = *path;
    file = read_predefined_file(*path);
  } else {
    config.controllers_source = fmt::format("{} (built in)", kDefaultPredefinedFile);
    file = json::parse(kBuiltInPredefinedControllers);
  }
  config.controllers = controllers_of(platform_of(config), file, config.controllers_source);
  // Only the harness uses it: to score the candidates on the robot they were learned for.
  config.controllers_learned_on = file.value("learned_on", std::string{});
  if (!config.controllers_learned_on.empty())  // refused now, not after the trials
    platform_of(config).parse_damage(config.controllers_learned_on);
}
std::string predefined_header(const AdaptConfig& c) {
  return fmt::format(
      "\n  {} predefined controllers from {}, each tried once; the best measured is the result",
      c.controllers.size(), c.controllers_source);
}

// ---- Bongard's self-modeling (appendix D.3): one-leg actions read by the accelerometer,
// then one gait trial of the controller optimized in the best model.

// The gait trial is the self-modeling run's trial `actions + 1` (actions are 1..actions);
// the journal holds gait trials only, numbered from 1.
class GaitTrialNumbering final : public adaptation::Robot {
 public:
  GaitTrialNumbering(adaptation::Robot& journal, std::size_t actions)
      : journal_(&journal), actions_(actions) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    return journal_->trial(parameters, trial_id - actions_);
  }

 private:
  adaptation::Robot* journal_;
  std::size_t actions_;
};

self_modeling::Budget budget_of(const AdaptConfig& c) {
  return c.budget == "time" ? self_modeling::Budget::time : self_modeling::Budget::tests;
}

// "quick": the same robot budget (25 or 11 actions, one gait trial), far less computing. 8
// models and 2 generations per action (12 and 4 until issue 18) keep the quick campaign within
// 15 minutes; in 11 paired runs the two sizes were within noise (docs/results/README.md).
void shrink_for_quick(self_modeling::Params& p) {
  p.model_population = 8;
  p.generations_per_action = 2;
  p.controller_population = 20;
  p.controller_generations = 40;
}

void configure_self_modeling(const AdaptOptions& o, AdaptConfig& config) {
  config.preset = o.text("--preset").value_or("paper");
  preset_params(config.preset);  // refuses a name that is not a preset
  if (!platform_of(config).one_leg_actions())
    throw core::InputError(fmt::format(
        "--algorithm self-modeling needs one-leg actions and candidate models, which the {} "
        "platform does not have (a robot description gives neither)",
        config.platform->name()));
  config.self_modeling = self_modeling::paper_params(budget_of(config));
  if (config.preset == "quick") shrink_for_quick(config.self_modeling);
  self_modeling::validate(config.self_modeling);
}
std::size_t self_modeling_trials(const AdaptConfig& c) {
  return c.self_modeling.actions + 1;  // the actions, then one gait trial
}
ordered_json self_modeling_head(const AdaptConfig& c) {
  const self_modeling::Params& p = c.self_modeling;
  ordered_json j;
  j["preset"] = c.preset;
  j["params"] = {{"actions", p.actions},
                 {"model_population", p.model_population},
                 {"generations_per_action", p.generations_per_action},
                 {"model_mutation", p.model_mutation},
                 {"controller_population", p.controller_population},
                 {"controller_generations", p.controller_generations},
                 {"controller_levels", p.controller_levels},
                 {"controller_mutation", p.controller_mutation}};
  return j;
}
void read_self_modeling(const core::FieldReader& r, AdaptConfig& c) {
  c.preset = r.get<std::string>("preset");
  c.self_modeling = self_modeling::paper_params(budget_of(c));
  self_modeling::Params& p = c.self_modeling;
  p.actions = r.get<std::size_t>("params.actions");
  p.model_population = r.get<std::size_t>("params.model_population");
  p.generations_per_action = r.get<std::size_t>("params.generations_per_action");
  p.model_mutation = r.get<double>("params.model_mutation");
  p.controller_population = r.get<std::size_t>("params.controller_population");
  p.controller_generations = r.get<std::size_t>("params.controller_generations");
  p.controller_levels = r.get<int>("params.controller_levels");
  p.controller_mutation = r.get<double>("params.controller_mutation");
  self_modeling::validate(p);
}
std::string self_modeling_header(const AdaptConfig& c) {
  const self_modeling::Params& p = c.self_modeling;
  return fmt::format(
      ", budget {}, preset {}\n  {} one-leg actions ({} candidate models, {} generations "
      "each), then one gait trial of the best controller of the best model",
      c.budget, c.preset, p.actions, p.model_population, p.generations_per_action);
}
AlgorithmOutcome run_self_modeling(RunContext& run) {
  const self_modeling::Params& p = run.config.self_modeling;
  GaitTrialNumbering gait(run.robot, p.actions);
  const platform::OneLegActions& actions = *run.platform.one_leg_actions();
  std::optional<SelfModelingPrinter> progress;
  if (run.out) progress.emplace(actions, run.out, run.actions->opened_with());
  const std::unique_ptr<self_modeling::ModelFamily> models = actions.candidate_models();
  const self_modeling::Result r =
      self_modeling::run(run.config.self_modeling, *models, *run.actions, gait, run.config.seed,
                         progress ? &*progress : nullptr);
  AlgorithmOutcome outcome;
  outcome.best = r.controller;
  outcome.best_measured = r.measurement.performance;
  outcome.best_trial = r.gait_trial_id - p.actions;  // its number in the journal
  outcome.trials = r.action_trials + r.gait_trials;
  outcome.robot_time = r.robot_time;
  outcome.about_best["self_performance"] = r.self_performance;
  outcome.details[kChosenModelField] = r.model;
  outcome.details["model_error"] = r.model_error;
  ordered_json done = ordered_json::array();
  for (const self_modeling::ActionRecord& a : r.actions)
    done.push_back(
        {{"trial_id", a.trial_id}, {"action", a.action}, {"disagreement", a.disagreement}});
  outcome.details["actions"] = done;
  outcome.details["action_trials"] = r.action_trials;
  outcome.details["gait_trials"] = r.gait_trials;
  outcome.details["model_predictions"] = r.model_predictions;
  outcome.details["model_simulations"] = r.model_simulations;
  return outcome;
}

}  // namespace

json read_predefined_file(const std::string& path) {
  if (!core::path_exists(path))
    throw core::InputError(fmt::format(
        "--controllers '{}': there is no such file (make it with: tres predefined learn --out {})",
        path, path));
  return core::read_json_file(path, "predefined controllers");
}

std::vector<adaptation::Parameters> read_controllers_file(const platform::Platform& platform,
                                                          const std::string& path) {
  return controllers_of(platform, read_predefined_file(path), path);
}

std::vector<adaptation::Parameters> controllers_of(const platform::Platform& platform,
                                                   const json& file, const std::string& path) {
  if (!file.is_object() || !file.contains("controllers") || !file["controllers"].is_array())
    throw core::InputError(
        fmt::format("{}: not a predefined-controllers file (no list 'controllers')", path));
  json list = json::array();
  for (const json& entry : file["controllers"]) {
    if (!entry.is_object() || !entry.contains("controller"))
      throw core::InputError(
          fmt::format("{}: an entry of 'controllers' has no 'controller'", path));
    list.push_back(entry["controller"]);
  }
  return read_controller_list(platform, list, path);
}

// The options each algorithm owns. A campaign may override the sizes (for smoke tests).
const AlgorithmOption kPresetOption = {
    "--preset",
    "paper: the paper's set-up; quick: about a minute on two cores (self-modeling: its "
    "computing only, not its 25 or 11 actions) [paper]",
    true};

// The table with, after it, T-Resilience's named variants (t_resilience_variants.hpp): each the
// paper's entry (its options too) under the variant's name.
std::vector<Algorithm> with_t_resilience_variants(std::vector<Algorithm> table) {
  const Algorithm paper = table.front();
  for (const NamedVariant& v : t_resilience_variants()) {
    Algorithm a = paper;
    a.name = v.name;
    a.title = v.title;
    table.push_back(std::move(a));
  }
  return table;
}

nlohmann::ordered_json no_fields(const AdaptConfig&) {
  return nlohmann::ordered_json::object();
}

const std::vector<Algorithm>& algorithms() {
  static const std::vector<Algorithm> table = with_t_resilience_variants({
      {.name = kAlgorithm,
       .title = "T-Resilience",
       .configure = configure_t_resilience,
       .planned_trials = t_resilience_trials,
       .config_head = t_resilience_head,
       .config_tail = t_resilience_tail,
       .read_config = read_t_resilience,
       .header = t_resilience_header,
       .run = run_t_resilience,
       .options =
           {kPresetOption,
            {"--population", "population size (at least 4; overrides the preset)", false, 4, 10000,
             true},
            {"--generations", "generations (overrides the preset)", false, 1, 100000, true},
            {"--transfer-every",
             "a robot trial every this many generations, 1..generations (overrides the "
             "preset)",
             false, 1, 100000, true},
            {"--overlap",
             "on: the robot runs each trial while evolution goes on, its measurement learned "
             "at the next transfer (the result still depends on the seed alone); off: "
             "evolution waits for each trial, as in the paper [on with --robot, off with the "
             "built-in robot]",
             true, 1, 0, true}}},
      {.name = "local-search",
       .title = "stochastic local search",
       .configure = configure_local_search,
       .planned_trials = local_search_trials,
       .config_head = local_search_head,
       .config_tail = no_fields,
       .read_config = read_local_search,
       .header = local_search_header,
       .run = run_local_search,
       .budget_variants = true,
       .options = {{"--trials", "robot trials in all (overrides the budget)", false, 1, 100000,
                    true}}},
      {.name = "policy-gradient",
       .title = "policy gradient (Kohl & Stone)",
       .configure = configure_policy_gradient,
       .planned_trials = policy_gradient_trials,
       .config_head = policy_gradient_head,
       .config_tail = no_fields,
       .read_config = read_policy_gradient,
       .header = policy_gradient_header,
       .run = run_policy_gradient,
       .budget_variants = true,
       .options = {{"--iterations", "iterations (overrides the budget)", false, 1, 10000, true},
                   {"--perturbations", "perturbations per iteration [15]", false, 1, 1000, true}}},
      {.name = "self-modeling",
       .title = "self-modeling (Bongard)",
       .configure = configure_self_modeling,
       .planned_trials = self_modeling_trials,
       .config_head = self_modeling_head,
       .config_tail = no_fields,
       .read_config = read_self_modeling,
       .header = self_modeling_header,
       .run = run_self_modeling,
       .one_leg_actions = true,
       .budget_variants = true,
       .options = {kPresetOption}},
      {.name = "reference",
       .title = "reference gait",
       .configure = configure_reference,
       .planned_trials = controllers_trials,
       .config_head = controllers_head,
       .config_tail = no_fields,
       .read_config = read_controllers,
       .header = reference_header,
       .run = run_controllers,
       .options = {}},
      {.name = "predefined",
       .title = "predefined controllers",
       .configure = configure_predefined,
       .planned_trials = controllers_trials,
       .config_head = controllers_head,
       .config_tail = no_fields,
       .read_config = read_controllers,
       .header = predefined_header,
       .run = run_controllers,
       .options = {{"--controllers",
                    "the controllers file (tres predefined learn) [data/predefined-G.json, built "
                    "in]",
                    true}}},
      ite_algorithm(),
  });
  return table;
}

std::string algorithm_names() {
  std::string names;
  for (const Algorithm& a : algorithms())
    names += (names.empty() ? "" : " | ") + std::string(a.name);
  return names;
}

bool has_budget_variants(const std::string& name) {
  for (const Algorithm& a : algorithms())
    if (name == a.name) return a.budget_variants;
  return false;
}

const Algorithm& find_algorithm(const std::string& name) {
  for (const Algorithm& a : algorithms())
    if (name == a.name) return a;
  throw core::InputError(
      fmt::format("--algorithm '{}' is not an algorithm: use one of {}", name, algorithm_names()));
}

std::vector<AlgorithmFlag> algorithm_flags() {
  std::vector<AlgorithmFlag> flags;
  for (const Algorithm& a : algorithms())
    for (const AlgorithmOption& option : a.options) {
      auto same = [&](const AlgorithmFlag& f) { return std::string(f.option.flag) == option.flag; };
      auto found = std::find_if(flags.begin(), flags.end(), same);
      if (found == flags.end()) found = flags.insert(flags.end(), {option, {}});
      found->owners.push_back(a.name);
    }
  return flags;
}

void check_algorithm_options(const AdaptOptions& o, const std::string& algorithm) {
  const std::vector<AlgorithmFlag> flags = algorithm_flags();
  for (const auto& [flag, value] : o.algorithm_options) {
    const auto f = std::find_if(flags.begin(), flags.end(), [&](const AlgorithmFlag& known) {
      return flag == known.option.flag;
    });
    if (f == flags.end())
      throw core::InputError(fmt::format("{} is not an option of any algorithm", flag));
    if (std::find(f->owners.begin(), f->owners.end(), algorithm) == f->owners.end())
      throw core::InputError(fmt::format("{} applies to --algorithm {} only, not to {}", flag,
                                         fmt::join(f->owners, ", "), algorithm));
    if (const long long* number = std::get_if<long long>(&value);
        number && (*number < f->option.minimum || *number > f->option.maximum))
      throw core::InputError(fmt::format("{} must be at least {} and at most {} (got {})", flag,
                                         f->option.minimum, f->option.maximum, *number));
  }
}

}  // namespace tres::harness
