#include "resilience/damage_inference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::resilience {

void validate(const InferenceParams& p) {
  auto refuse = [](const std::string& what) {
    throw core::InputError("T-Resilience self-model update: " + what);
  };
  auto probability = [](double v) { return std::isfinite(v) && v > 0 && v < 1; };
  if (!(std::isfinite(p.gap_sd) && p.gap_sd > 0))
    refuse(fmt::format("gap_sd is {}; it must be positive", p.gap_sd));
  if (!probability(p.lost_if_predicted_lost))
    refuse(fmt::format("lost_if_predicted_lost is {}; it must be in (0, 1)",
                       p.lost_if_predicted_lost));
  if (!probability(p.lost_if_predicted_tracked))
    refuse(fmt::format("lost_if_predicted_tracked is {}; it must be in (0, 1)",
                       p.lost_if_predicted_tracked));
  if (!probability(p.current_prior))
    refuse(fmt::format("current_prior is {}; it must be in (0, 1)", p.current_prior));
  if (!probability(p.move_posterior))
    refuse(fmt::format("move_posterior is {}; it must be in (0, 1)", p.move_posterior));
  if (p.max_moves < 1) refuse("max_moves must be at least 1");
}

std::string damage_text(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : "+") + item;
  return text.empty() ? "none" : text;
}

double trial_log_likelihood(const std::optional<adaptation::Prediction>& prediction,
                            const Observation& observed, const InferenceParams& p) {
  const bool predicted_lost = !prediction || !prediction->tracked;
  const double p_lost = predicted_lost ? p.lost_if_predicted_lost : p.lost_if_predicted_tracked;
  if (!observed.measured) return std::log(p_lost);
  const double predicted = prediction ? prediction->performance : 0.0;
  const double z = (*observed.measured - predicted) / p.gap_sd;
  return std::log(1 - p_lost) - 0.5 * z * z - std::log(p.gap_sd * std::sqrt(2 * std::numbers::pi));
}

std::vector<double> posterior(std::span<const double> log_likelihoods, const InferenceParams& p) {
  const std::size_t n = log_likelihoods.size();
  if (n == 0) return {};
  std::vector<double> log_joint(n);
  const double candidates = static_cast<double>(n - 1);
  for (std::size_t k = 0; k < n; ++k)
    log_joint[k] = log_likelihoods[k] + std::log(k == 0 ? (n == 1 ? 1.0 : p.current_prior)
                                                        : (1 - p.current_prior) / candidates);
  const double top = *std::max_element(log_joint.begin(), log_joint.end());
  double sum = 0;
  for (double& v : log_joint) sum += (v = std::exp(v - top));
  for (double& v : log_joint) v /= sum;
  return log_joint;
}

std::optional<std::size_t> candidate_to_move_to(std::span<const double> posterior,
                                                const InferenceParams& p) {
  for (std::size_t k = 1; k < posterior.size(); ++k)
    if (posterior[k] >= p.move_posterior) return k - 1;
  return std::nullopt;
}

}  // namespace tres::resilience
