#pragma once
// What the compared algorithms share in `tres adapt`: every trial on a line, the common
// outcome from baselines::Result, and the adapter of those sized by the budget.
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>

#include "baselines/trials.hpp"
#include "core/number_fields.hpp"
#include "harness/adapt_algorithms.hpp"

namespace tres::harness {

class TrialPrinter final : public baselines::Observer {
 public:
  TrialPrinter(const RunContext& run, std::size_t planned, std::size_t per_iteration = 0)
      : journal_(run.robot),
        out_(run.out),
        levels_(run.platform.levels()),
        planned_(planned),
        per_iteration_(per_iteration) {}

  void on_trial(const baselines::Trial& t) override;

 private:
  const adaptation::JournaledRobot& journal_;
  std::FILE* out_;
  int levels_;
  std::size_t planned_, per_iteration_;
  std::optional<double> best_;
};

AlgorithmOutcome common_outcome(const baselines::Result& result);

// The adapter of a compared algorithm sized by the paper's budgets (Table 5), from what `A`
// declares: its Params, their values for a budget (for_budget), the size options that resize
// them (kSizeOptions), config.json's "params" (kFields), the header line and the run. Params's
// validate and planned_trials are its library's (found by argument-dependent lookup).
template <class Params>
std::size_t planned_trials_of(const Params& p) {
  return planned_trials(p);  // Params's own, by argument-dependent lookup
}

template <class A>
struct BudgetSized {
  using Settings = typename A::Params;
  static Settings configure(const AdaptOptions& o, const AdaptConfig& c) {
    const Settings p = with_sizes(o, A::kSizeOptions, A::for_budget(c.budget));
    validate(p);
    return p;
  }
  static Settings read_config(const core::FieldReader& r, const AdaptConfig&) {
    const Settings p = core::read_numbers(r, "params.", A::kFields);
    validate(p);
    return p;
  }
  static nlohmann::ordered_json config_head(const AdaptConfig&, const Settings& p) {
    return {{"params", core::numbers_json(p, A::kFields)}};
  }
  static std::size_t planned_trials(const Settings& p) { return planned_trials_of(p); }
  static std::string header(const AdaptConfig& c, const Settings& p) { return A::header(c, p); }
  static AlgorithmOutcome run(RunContext& run, const Settings& p) { return A::run(run, p); }
};

}  // namespace tres::harness
