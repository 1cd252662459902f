// `tres adapt --algorithm local-search`: stochastic local search (src/baselines, appendix D.1).
#include <fmt/format.h>

#include "baselines/local_search.hpp"
#include "core/number_fields.hpp"
#include "harness/algorithms/trial_printer.hpp"

namespace tres::harness {
namespace {

using Params = baselines::LocalSearchParams;

constexpr core::NumberField<Params> kFields[] = {
    {"trials", &Params::trials}, {"levels", &Params::levels}, {"step", &Params::step}};

// A campaign may override it (for smoke tests).
const SizeOption<Params> kSizeOptions[] = {
    {{"--trials", "robot trials in all (overrides the budget)", false, 1, true}, &Params::trials}};

// Table 5 of the paper: tests 25 (time 50) trials.
Params budget_params(const std::string& budget) {
  Params p;
  p.trials = budget == "tests" ? 25 : 50;
  return p;
}

Params configure(const AdaptOptions& o, const AdaptConfig& c) {
  const Params p = with_sizes(o, kSizeOptions, budget_params(c.budget));
  baselines::validate(p);
  return p;
}

Params read_config(const core::FieldReader& r, const AdaptConfig&) {
  const Params p = core::read_numbers(r, "params.", kFields);
  baselines::validate(p);
  return p;
}

nlohmann::ordered_json config_head(const AdaptConfig&, const Params& p) {
  return {{"params", core::numbers_json(p, kFields)}};
}

std::size_t planned_trial_count(const Params& p) {
  return baselines::planned_trials(p);
}

std::string header(const AdaptConfig& c, const Params& p) {
  return fmt::format(
      ", budget {}\n  {} trials: a random controller, then perturbations of the best "
      "(deviations of -{}, 0, +{} per parameter)",
      c.budget, p.trials, p.step, p.step);
}

AlgorithmOutcome run(RunContext& run, const Params& p) {
  TrialPrinter printer(run, baselines::planned_trials(p));
  const baselines::LocalSearchResult result = baselines::local_search(
      p, run.platform.parameter_count(), run.robot, run.config.seed, &printer);
  AlgorithmOutcome outcome = common_outcome(result);
  outcome.details["accepted_trials"] = result.accepted;
  return outcome;
}

}  // namespace

Algorithm local_search_entry() {
  return {.name = "local-search",
          .title = "stochastic local search",
          .label = "Local search",
          .campaign = {.seed_stream = 1, .paper = true},
          .options = options_of({}, kSizeOptions),
          .budget_variants = true,
          .adapter = erase(Adapter<Params>{.configure = configure,
                                           .read_config = read_config,
                                           .config_head = config_head,
                                           .planned_trials = planned_trial_count,
                                           .header = header,
                                           .run = run})};
}

}  // namespace tres::harness
