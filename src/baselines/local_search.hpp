#pragma once
// Stochastic local search (Koos et al. 2013, appendix D.1, Algorithm 2). The first trial is the
// random initial controller c (its performance must be measured before anything can be
// compared with it); every later trial is a perturbation c' of c, and c' replaces c when its
// measured performance is strictly better than c's (the measurement made when c was tried:
// nothing is measured twice). A lost trial is worse than any measured one, so a lost c' is
// never accepted and any measured c' replaces a lost c. The result is c at the end, which is
// the best controller measured on the robot (the earliest one of equal performances).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "adaptation/robot.hpp"
#include "baselines/trials.hpp"

namespace tres::baselines {

// Defaults: the paper's `tests` variant (Table 5: 25 trials; `time`: 50).
struct LocalSearchParams {
  std::size_t trials = 25;  // robot trials in all, the initial random controller included
  int levels = 5;           // the initial controller's grid: {0, 0.25, 0.5, 0.75, 1}
  double step = 0.25;       // deviations {-step, 0, +step}
};

// Throws core::InputError naming the bad parameter.
void validate(const LocalSearchParams& params);
std::size_t planned_trials(const LocalSearchParams& params);

struct LocalSearchResult : Result {
  std::vector<std::uint64_t> accepted;  // trials that became the current controller (1 first)
};

// Exactly params.trials robot trials, ids 1..trials. The seed fixes the run given the robot's
// replies.
LocalSearchResult local_search(const LocalSearchParams& params, std::size_t parameter_count,
                               adaptation::Robot& robot, std::uint64_t seed,
                               Observer* observer = nullptr);

}  // namespace tres::baselines
