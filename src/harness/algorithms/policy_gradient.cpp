// `tres adapt --algorithm policy-gradient`: Kohl & Stone's policy gradient (src/baselines,
// appendix D.2).
#include <fmt/format.h>

#include "baselines/policy_gradient.hpp"
#include "harness/algorithms/compared.hpp"

namespace tres::harness {
namespace {

struct PolicyGradient {
  using Params = baselines::PolicyGradientParams;

  static constexpr core::NumberField<Params> kFields[] = {{"iterations", &Params::iterations},
                                                          {"perturbations", &Params::perturbations},
                                                          {"levels", &Params::levels},
                                                          {"step", &Params::step}};

  // A campaign may override them (for smoke tests).
  static inline const SizeOption<Params> kSizeOptions[] = {
      {{"--iterations", "iterations (overrides the budget)", false, 1, 10000, true},
       &Params::iterations},
      {{"--perturbations", "perturbations per iteration [15]", false, 1, 1000, true},
       &Params::perturbations}};

  // Table 5: 2 iterations of 15 perturbations, 30 trials (time: 4, 60). Appendix D.2's text
  // swaps the two names; docs/algorithms.md, "Policy gradient", says why Table 5 is followed.
  static Params for_budget(const std::string& budget) {
    Params p;
    p.iterations = budget == "tests" ? 2 : 4;
    return p;
  }

  static std::string header(const AdaptConfig& c, const Params& p) {
    return fmt::format(", budget {}\n  {} iterations of {} perturbations: {} trials", c.budget,
                       p.iterations, p.perturbations, baselines::planned_trials(p));
  }

  static AlgorithmOutcome run(RunContext& run, const Params& p) {
    TrialPrinter printer(run, baselines::planned_trials(p), p.perturbations);
    const baselines::PolicyGradientResult result = baselines::policy_gradient(
        p, run.platform.parameter_count(), run.robot, run.config.seed, &printer);
    AlgorithmOutcome outcome = common_outcome(result);
    nlohmann::ordered_json iterations = nlohmann::ordered_json::array();
    for (const baselines::PolicyIteration& i : result.iterations)
      iterations.push_back(
          {{"controller", i.controller}, {"trials", i.trials}, {"updated", i.updated}});
    outcome.details["iterations"] = iterations;
    outcome.details["final_controller"] = result.final_controller;
    return outcome;
  }
};

}  // namespace

Algorithm policy_gradient_entry() {
  return {.name = "policy-gradient",
          .title = "policy gradient (Kohl & Stone)",
          .label = "Policy search",
          .campaign = {.seed_stream = 2, .paper = true},
          .options = options_of({}, PolicyGradient::kSizeOptions),
          .budget_variants = true,
          .adapter = adapter_of<BudgetSized<PolicyGradient>>()};
}

}  // namespace tres::harness
