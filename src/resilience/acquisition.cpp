#include "resilience/acquisition.hpp"

#include <cmath>

namespace tres::resilience {

double upper_confidence_bound(const TransferCandidate& c, double kappa) {
  if (!c.discrepancy) return c.self_performance;
  return c.self_performance - c.discrepancy->mean + kappa * std::sqrt(c.discrepancy->variance);
}

std::optional<std::size_t> best_transfer(std::span<const TransferCandidate> candidates,
                                         double kappa) {
  std::optional<std::size_t> best;
  double best_bound = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].tried) continue;
    // A lost trial measures no progress: its expected performance is p * bound + (1 - p) * 0.
    const double bound =
        candidates[i].tracked_probability * upper_confidence_bound(candidates[i], kappa);
    if (!best || bound > best_bound) {
      best = i;
      best_bound = bound;
    }
  }
  return best;
}

}  // namespace tres::resilience
