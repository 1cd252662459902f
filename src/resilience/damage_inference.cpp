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
  for (const auto& [name, value] :
       {std::pair{"gap_scale", p.gap_scale}, std::pair{"gap_dof", p.gap_dof},
        std::pair{"tracked_attitude_scale", p.tracked_attitude_scale},
        std::pair{"tracked_attitude_dof", p.tracked_attitude_dof},
        std::pair{"lost_attitude_scale", p.lost_attitude_scale},
        std::pair{"lost_attitude_dof", p.lost_attitude_dof}})
    if (!(std::isfinite(value) && value > 0))
      refuse(fmt::format("{} is {}; it must be positive", name, value));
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
  if (!(std::isfinite(p.evidence_weight) && p.evidence_weight > 0 && p.evidence_weight <= 1))
    refuse(fmt::format("evidence_weight is {}; it must be in (0, 1]", p.evidence_weight));
  if (p.max_moves < 1) refuse("max_moves must be at least 1");
}

std::string damage_text(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : "+") + item;
  return text.empty() ? "none" : text;
}

double log_student_t(double x, double scale, double dof) {
  const double z = x / scale;
  return std::lgamma((dof + 1) / 2) - std::lgamma(dof / 2) -
         0.5 * std::log(dof * std::numbers::pi) - std::log(scale) -
         (dof + 1) / 2 * std::log1p(z * z / dof);
}

namespace {
double attitude_log_likelihood(const std::optional<adaptation::Prediction>& prediction,
                               const adaptation::Attitude& observed, double scale, double dof) {
  const adaptation::Attitude predicted =
      prediction && prediction->attitude ? *prediction->attitude : adaptation::Attitude{};
  return log_student_t(observed.forward - predicted.forward, scale, dof) +
         log_student_t(observed.left - predicted.left, scale, dof) +
         log_student_t(observed.up - predicted.up, scale, dof);
}
}  // namespace

double trial_log_likelihood(const std::optional<adaptation::Prediction>& prediction,
                            const Observation& observed, const InferenceParams& p) {
  const bool predicted_lost = !prediction || !prediction->tracked;
  const double p_lost = predicted_lost ? p.lost_if_predicted_lost : p.lost_if_predicted_tracked;
  const double attitude =
      !observed.attitude ? 0.0
      : predicted_lost   ? attitude_log_likelihood(prediction, *observed.attitude,
                                                   p.lost_attitude_scale, p.lost_attitude_dof)
                         : attitude_log_likelihood(prediction, *observed.attitude,
                                                   p.tracked_attitude_scale, p.tracked_attitude_dof);
  if (!observed.measured) return std::log(p_lost) + attitude;
  const double predicted = prediction ? prediction->performance : 0.0;
  return std::log(1 - p_lost) +
         log_student_t(*observed.measured - predicted, p.gap_scale, p.gap_dof) + attitude;
}

std::vector<double> posterior(std::span<const double> log_likelihoods, const InferenceParams& p) {
  const std::size_t n = log_likelihoods.size();
  if (n == 0) return {};
  std::vector<double> log_joint(n);
  const double candidates = static_cast<double>(n - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double prior =
        k == 0 ? (n == 1 ? 1.0 : p.current_prior) : (1 - p.current_prior) / candidates;
    log_joint[k] = p.evidence_weight * log_likelihoods[k] + std::log(prior);
  }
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
