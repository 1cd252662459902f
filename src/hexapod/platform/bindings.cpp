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

std::optional<adaptation::Prediction> HexapodSelfModel::predict(
    std::span<const double> parameters) const {
  const hexapod::RolloutOutcome outcome = model_->simulate(to_controller(parameters));
  const auto* rollout = std::get_if<hexapod::Rollout>(&outcome);
  if (!rollout) return std::nullopt;  // Divergence: no performance, not a performance of 0
  return adaptation::Prediction{rollout->x_displacement, contact_descriptor(rollout->contacts),
                                !hexapod::tracking_lost(*rollout, hexapod::SensorSpec{})};
}

adaptation::Measurement HexapodRobot::trial(std::span<const double> parameters,
                                            std::uint64_t trial_id) {
  hexapod::OnboardReading reading = robot_->run(to_controller(parameters), trial_id);
  return {reading.displacement, std::move(reading.lost_reason), reading.duration};
}

}  // namespace tres::hexapod
