#pragma once
// Chosen transfers (a variant of T-Resilience, not the paper's): instead of a random
// individual, the robot tries the population member of largest upper confidence bound of its
// expected robot performance,
//   F_self - mu_d + kappa * sigma_d,
// where mu_d and sigma_d^2 are the predicted discrepancy's posterior mean and variance: the
// robot performance the self-model promises minus what it is expected to lose, plus a bonus
// for behaviours the robot has not yet taught us about. Before any measurement mu_d = 0 and
// sigma_d is the same for everyone, so the first trial is the best F_self. UCB rather than
// expected improvement: it needs no best measured value (none exists while every trial is
// lost) and its one weight says plainly how much doubt is worth.
#include <cstddef>
#include <optional>
#include <span>

#include "regression/uncertain_regressor.hpp"

namespace tres::resilience {

struct TransferCandidate {
  double self_performance = 0;
  std::optional<regression::Posterior> discrepancy;  // empty before any measurement
  bool tried = false;  // already tried on the robot: trying it again teaches little
  // The probability that the robot's sensors keep track of it (a loss model's; 1 without one):
  // the bound is weighted by it, a lost trial counting as no progress.
  double tracked_probability = 1;
};

double upper_confidence_bound(const TransferCandidate& candidate, double kappa);

// The untried candidate of largest tracked_probability x bound (ties: the lowest index); empty when
// every one has been tried.
std::optional<std::size_t> best_transfer(std::span<const TransferCandidate> candidates,
                                         double kappa);

}  // namespace tres::resilience
