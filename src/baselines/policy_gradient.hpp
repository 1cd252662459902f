#pragma once
// Policy gradient after Kohl & Stone (2004), as in Koos et al. 2013, appendix D.2, Algorithm 3.
// From a random controller c (never tried itself), each iteration tries `perturbations`
// random perturbations c'_i of c (appendix D.1: each parameter plus one of {-step, 0, +step},
// clamped to [0, 1]). For each parameter j, A+_j, A0_j and A-_j are the average measured
// performances of the perturbations whose c'_ij is greater than, equal to, or less than c_j.
// c_j is left unchanged when A0_j > max(A+_j, A-_j); otherwise it moves by `step` towards the
// better of A+_j and A-_j, clamped to [0, 1] (the paper's fixed per-parameter step on the
// 5-level grid; Kohl & Stone's normalisation of the adjustment vector to length eta is not
// used, see docs/algorithms.md, "Policy gradient").
//
// Decisions the paper leaves open:
// - A lost trial (no performance) gives no number to average: it enters no average. A group
//   with no measured perturbation has no average and wins no comparison; when A+_j and A-_j
//   are both missing, or equal, c_j is unchanged (the text's bullet list: "increased if
//   A+ > A-", "decreased if A- > A+").
// - The result is the best controller measured on the robot over all trials (D.2: "the best
//   controller found after 2 iterations (i.e. 30 real tests ...) is also kept"); the c
//   reached after the last update, never tried, is reported as `final_controller`, and c is
//   the current controller an Observer is told about (Observer::on_current: before trial 1,
//   then after each update), which is what appendix E's Fig. 15 plots (README "policy
//   gradient").
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "adaptation/robot.hpp"
#include "baselines/trials.hpp"

namespace tres::baselines {

// Defaults: the paper's `tests` variant (Table 5: 2 iterations, 30 trials; `time`: 4, 60).
struct PolicyGradientParams {
  std::size_t iterations = 2;
  std::size_t perturbations = 15;  // as Kohl & Stone
  int levels = 5;                  // the initial controller's grid
  double step = 0.25;              // perturbation size and update step
};

void validate(const PolicyGradientParams& params);  // core::InputError naming the parameter
std::size_t planned_trials(const PolicyGradientParams& params);  // iterations x perturbations

// The averages of one parameter in one iteration; empty when no measured perturbation fell in
// the group.
struct ParameterAverages {
  std::optional<double> plus, zero, minus;
};

// Algorithm 3's update of one parameter value (exposed for tests).
double updated_value(double value, const ParameterAverages& averages, double step);
// The averages of parameter j over an iteration's perturbations of `controller`.
ParameterAverages averages_of(std::size_t j, const adaptation::Parameters& controller,
                              const std::vector<Trial>& perturbations);

struct PolicyIteration {
  adaptation::Parameters controller;  // c at the start of the iteration
  std::vector<std::uint64_t> trials;  // its perturbations' trial ids
  adaptation::Parameters updated;     // c after the update
};

struct PolicyGradientResult : Result {
  std::vector<PolicyIteration> iterations;
  adaptation::Parameters final_controller;  // c after the last update (not tried)
};

// Exactly iterations x perturbations robot trials.
PolicyGradientResult policy_gradient(const PolicyGradientParams& params,
                                     std::size_t parameter_count, adaptation::Robot& robot,
                                     std::uint64_t seed, Observer* observer = nullptr);

}  // namespace tres::baselines
