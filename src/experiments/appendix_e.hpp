#pragma once
// Appendix E of the paper: the local search and the policy gradient with many evaluations on
// the (undamaged) self-model used as the robot, noise-free; at the paper's checkpoints, the
// median performance of each algorithm's current controller c (Fig. 15's quantity) and the
// median best-so-far (what `tres adapt` returns). Each run's curve is a file of its own in
// DIR/runs/, written when the run ends, so a stopped experiment continues where it was
// (finished runs are kept).
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "adaptation/robot.hpp"
#include "platforms/platforms.hpp"

namespace tres::experiments {

// The most runs per algorithm and evaluations per run: 10^7 evaluations is 100 times the
// paper's, about three hours of one core per run.
inline constexpr long long kMaxAppendixERuns = 1000;
inline constexpr long long kMaxAppendixEEvaluations = 10'000'000;

struct AppendixEOptions {
  std::string platform = platforms::kDefaultPlatform;  // whose self-model stands in for the robot
  long long runs = 40;                                 // per algorithm
  long long evaluations = 100000;                      // per run
  std::uint64_t seed = 1;  // run r of algorithm a: derive_seed(derive_seed(seed, a), r)
  std::string out;         // the directory
};

// The paper's checkpoints (Fig. 15 and its text), up to `evaluations`, and `evaluations`.
std::vector<long long> appendix_e_checkpoints(long long evaluations);

// One run's values at the checkpoints k: `best_so_far`, the best performance measured in the
// first k evaluations; `current`, the performance of the algorithm's current controller c
// after k evaluations: the local search's c (the best measured, so the two agree) and the
// policy gradient's c after floor(k / perturbations) iterations, which the algorithm never
// tries: the model predicts it, outside the count of evaluations. Empty: nothing measured, or
// the model failed.
struct AppendixECurve {
  std::map<long long, std::optional<double>> best_so_far, current;
};

// One run of `algorithm` ("local-search" or "policy-gradient") for `evaluations` evaluations
// (the policy gradient: whole iterations of 15, the last one past `evaluations` if needed).
AppendixECurve appendix_e_curve(const std::string& algorithm, long long evaluations,
                                std::uint64_t seed, const adaptation::SelfModel& model,
                                const std::vector<long long>& checkpoints);

// Runs what is missing in parallel (oneTBB), then writes DIR/appendix-e.csv and
// DIR/appendix-e.md and prints the table. core::InputError for bad options.
void run_appendix_e(const AppendixEOptions& options, std::FILE* progress);

}  // namespace tres::experiments
