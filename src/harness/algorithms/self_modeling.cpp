// `tres adapt --algorithm self-modeling`: Bongard's self-modeling (src/self_modeling, appendix
// D.3): one-leg actions read by the accelerometer, then one gait trial of the controller
// optimized in the best model.
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/number_fields.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/progress.hpp"
#include "self_modeling/self_modeling.hpp"

namespace tres::harness {
namespace {

using Params = self_modeling::Params;

struct SelfModelingSettings {
  std::string preset = "paper";
  Params params;
};

constexpr core::NumberField<Params> kFields[] = {
    {"actions", &Params::actions},
    {"model_population", &Params::model_population},
    {"generations_per_action", &Params::generations_per_action},
    {"model_mutation", &Params::model_mutation},
    {"controller_population", &Params::controller_population},
    {"controller_generations", &Params::controller_generations},
    {"controller_levels", &Params::controller_levels},
    {"controller_mutation", &Params::controller_mutation}};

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
// models and 2 generations per action keep the quick campaign within 15 minutes; in 11 paired
// runs against 12 models and 4 generations the two sizes were within noise
// (docs/results/README.md).
void shrink_for_quick(Params& p) {
  p.model_population = 8;
  p.generations_per_action = 2;
  p.controller_population = 20;
  p.controller_generations = 40;
}

struct SelfModeling {
  using Settings = SelfModelingSettings;

  static Settings configure(const AdaptOptions& o, const AdaptConfig& c) {
    Settings s;
    s.preset = o.text(kPresetOption.flag).value_or("paper");
    check_preset(s.preset);
    if (!c.platform->one_leg_actions())
      throw core::InputError(fmt::format(
          "--algorithm self-modeling needs one-leg actions and candidate models, which the {} "
          "platform does not have (a robot description gives neither)",
          c.platform->name()));
    s.params = self_modeling::paper_params(budget_of(c));
    if (s.preset == "quick") shrink_for_quick(s.params);
    self_modeling::validate(s.params);
    return s;
  }

  static Settings read_config(const core::FieldReader& r, const AdaptConfig& c) {
    Settings s;
    s.preset = r.get<std::string>("preset");
    s.params = core::read_numbers(r, "params.", kFields, self_modeling::paper_params(budget_of(c)));
    self_modeling::validate(s.params);
    return s;
  }

  static nlohmann::ordered_json config_head(const AdaptConfig&, const Settings& s) {
    nlohmann::ordered_json j;
    j["preset"] = s.preset;
    j["params"] = core::numbers_json(s.params, kFields);
    return j;
  }

  static std::size_t planned_trials(const Settings& s) {
    return s.params.actions + 1;  // the actions, then one gait trial
  }

  static std::string header(const AdaptConfig& c, const Settings& s) {
    const Params& p = s.params;
    return fmt::format(
        ", budget {}, preset {}\n  {} one-leg actions ({} candidate models, {} generations "
        "each), then one gait trial of the best controller of the best model",
        c.budget, s.preset, p.actions, p.model_population, p.generations_per_action);
  }

  static AlgorithmOutcome run(RunContext& run, const Settings& s) {
    const Params& p = s.params;
    GaitTrialNumbering gait(run.robot, p.actions);
    const platform::OneLegActions& actions = *run.platform.one_leg_actions();
    std::optional<SelfModelingPrinter> progress;
    if (run.out) progress.emplace(actions, run.out, run.actions->opened_with());
    const std::unique_ptr<self_modeling::ModelFamily> models = actions.candidate_models();
    const self_modeling::Result r = self_modeling::run(
        p, *models, *run.actions, gait, run.config.seed, progress ? &*progress : nullptr);
    AlgorithmOutcome outcome;
    outcome.best = r.controller;
    outcome.best_measured = r.measurement.performance;
    outcome.best_trial = r.gait_trial_id - p.actions;  // its number in the journal
    outcome.trials = r.action_trials + r.gait_trials;
    outcome.robot_time = r.robot_time;
    outcome.about_best["self_performance"] = r.self_performance;
    outcome.details[kChosenModelField] = r.model;
    outcome.details["model_error"] = r.model_error;
    nlohmann::ordered_json done = nlohmann::ordered_json::array();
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
};

}  // namespace

Algorithm self_modeling_entry() {
  return {.name = "self-modeling",
          .title = "self-modeling (Bongard)",
          .label = "Self-modeling",
          .campaign = {.seed_stream = 3, .paper = true},
          .options = {kPresetOption},
          .one_leg_actions = true,
          .budget_variants = true,
          .adapter = adapter_of<SelfModeling>()};
}

}  // namespace tres::harness
