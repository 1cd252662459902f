#include "hexapod/platform/bindings.hpp"

#include <algorithm>
#include <variant>

#include <fmt/format.h>

#include "legged/controller_parameters.hpp"

namespace tres::hexapod {

hexapod::Controller to_controller(std::span<const double> parameters) {
  legged::check_controller_parameters(parameters, hexapod::kControllerParameters, "hexapod");
  hexapod::Controller controller;
  std::copy(parameters.begin(), parameters.end(), controller.parameters.begin());
  return controller;
}

std::vector<double> contact_descriptor(const hexapod::ContactMatrix& contacts) {
  std::vector<double> descriptor;
  descriptor.reserve(hexapod::kLegs * hexapod::kControlSteps);
  for (const auto& leg : contacts)
    for (std::uint8_t touches : leg) descriptor.push_back(touches ? 1.0 : 0.0);
  return descriptor;
}

adaptation::Attitude attitude(const std::array<double, 3>& mean_up) {
  return {mean_up[0], mean_up[1], mean_up[2]};
}

adaptation::Prediction prediction_of(const hexapod::Rollout& rollout) {
  return {.performance = rollout.x_displacement,
          .descriptor = contact_descriptor(rollout.contacts),
          .tracked = !hexapod::tracking_lost(rollout, hexapod::SensorSpec{}),
          .attitude = attitude(rollout.mean_up)};
}

std::optional<adaptation::Prediction> HexapodSelfModel::predict(
    std::span<const double> parameters) const {
  const hexapod::RolloutOutcome outcome = model_->simulate(to_controller(parameters));
  const auto* rollout = std::get_if<hexapod::Rollout>(&outcome);
  if (!rollout) return std::nullopt;  // Divergence: no performance, not a performance of 0
  return prediction_of(*rollout);
}

adaptation::Measurement HexapodRobot::trial(std::span<const double> parameters,
                                            std::uint64_t trial_id) {
  hexapod::OnboardReading reading = robot_->run(to_controller(parameters), trial_id);
  adaptation::Measurement m{.performance = reading.displacement,
                            .lost_reason = std::move(reading.lost_reason),
                            .duration = reading.duration};
  if (reading.mean_up) m.attitude = attitude(*reading.mean_up);
  return m;
}

}  // namespace tres::hexapod
