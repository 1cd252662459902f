#include "hexapod/controller.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/rng.hpp"
#include "legged/controller_parameters.hpp"

namespace tres::hexapod {

double gamma(double t, double amplitude, double phase) {
  return amplitude * std::tanh(4.0 * std::sin(2.0 * std::numbers::pi * (t + phase)));
}

JointTargets joint_targets(const Controller& c, double t) {
  constexpr double pi = std::numbers::pi;
  JointTargets targets{};
  for (int leg = 0; leg < kLegs; ++leg) {
    const double lift = (pi / 4) * gamma(t, c.alpha2(leg), c.phi2(leg));
    targets[joint_index(leg, JointId::j0)] = (pi / 8) * gamma(t, c.alpha1(leg), c.phi1(leg));
    targets[joint_index(leg, JointId::j1)] = lift;
    targets[joint_index(leg, JointId::j2)] = -lift;  // keeps the tibia vertical
  }
  return targets;
}

Controller reference_gait() {
  Controller c;
  constexpr std::array<double, kLegs> phi1 = {0.0, 0.5, 0.0, 0.0, 0.5, 0.0};
  constexpr std::array<double, kLegs> phi2 = {0.25, 0.75, 0.25, 0.75, 0.25, 0.75};
  for (int leg = 0; leg < kLegs; ++leg) {
    c.parameters[4 * leg + 0] = 1.0;
    c.parameters[4 * leg + 1] = phi1[leg];
    c.parameters[4 * leg + 2] = 0.25;
    c.parameters[4 * leg + 3] = phi2[leg];
  }
  return c;
}

Controller random_controller(std::uint64_t seed) {
  core::Rng rng(seed);
  Controller c;
  for (double& p : c.parameters) p = 0.25 * static_cast<double>(rng.below(5));
  return c;
}

void validate(const Controller& c) {
  legged::check_unit_parameters(c.parameters);
}

std::string to_string(const Controller& c) {
  return fmt::format("{}", fmt::join(c.parameters, ","));
}

}  // namespace tres::hexapod
