// `tres adapt --algorithm local-search`: stochastic local search (src/baselines, appendix D.1).
#include <fmt/format.h>

#include "baselines/local_search.hpp"
#include "harness/algorithms/compared.hpp"

namespace tres::harness {
namespace {

struct LocalSearch {
  using Params = baselines::LocalSearchParams;

  static constexpr core::NumberField<Params> kFields[] = {
      {"trials", &Params::trials}, {"levels", &Params::levels}, {"step", &Params::step}};

  // A campaign may override it (for smoke tests).
  static inline const SizeOption<Params> kSizeOptions[] = {
      {{"--trials", "robot trials in all (overrides the budget)", false, 1, 100000, true},
       &Params::trials}};

  // Table 5 of the paper: tests 25 (time 50) trials.
  static Params for_budget(const std::string& budget) {
    Params p;
    p.trials = budget == "tests" ? 25 : 50;
    return p;
  }

  static std::string header(const AdaptConfig& c, const Params& p) {
    return fmt::format(
        ", budget {}\n  {} trials: a random controller, then perturbations of the best "
        "(deviations of -{}, 0, +{} per parameter)",
        c.budget, p.trials, p.step, p.step);
  }

  static AlgorithmOutcome run(RunContext& run, const Params& p) {
    TrialPrinter printer(run, baselines::planned_trials(p));
    const baselines::LocalSearchResult result = baselines::local_search(
        p, run.platform.parameter_count(), run.robot, run.config.seed, &printer);
    AlgorithmOutcome outcome = common_outcome(result);
    outcome.details["accepted_trials"] = result.accepted;
    return outcome;
  }
};

}  // namespace

Algorithm local_search_entry() {
  return {.name = "local-search",
          .title = "stochastic local search",
          .label = "Local search",
          .campaign = {.seed_stream = 1, .paper = true},
          .options = options_of({}, LocalSearch::kSizeOptions),
          .budget_variants = true,
          .adapter = adapter_of<BudgetSized<LocalSearch>>()};
}

}  // namespace tres::harness
