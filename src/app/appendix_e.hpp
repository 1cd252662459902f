#pragma once
// Appendix E of the paper: the local search and the policy gradient with many evaluations on
// the (undamaged) self-model used as the robot, noise-free; the median best-so-far performance
// at the paper's checkpoints. Each run's curve is a file of its own in DIR/runs/, written when
// the run ends, so a stopped experiment continues where it was (finished runs are kept).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace tres::app {

struct AppendixEOptions {
  long long runs = 40;             // per algorithm
  long long evaluations = 100000;  // per run
  std::uint64_t seed = 1;          // run r of algorithm a: derive_seed(derive_seed(seed, a), r)
  std::string out;                 // the directory
};

// The paper's checkpoints (Fig. 15 and its text), up to `evaluations`, and `evaluations`.
std::vector<long long> appendix_e_checkpoints(long long evaluations);

// Runs what is missing in parallel (oneTBB), then writes DIR/appendix-e.csv and
// DIR/appendix-e.md and prints the table. core::InputError for bad options.
void run_appendix_e(const AppendixEOptions& options, std::FILE* progress);

}  // namespace tres::app
