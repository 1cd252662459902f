#include "hexapod/controller.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"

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
  for (int i = 0; i < kControllerParameters; ++i) {
    const double p = c.parameters[i];
    if (!std::isfinite(p) || p < 0.0 || p > 1.0)
      throw core::InputError(fmt::format(
          "controller parameter {} is {}; every parameter must be a number in [0, 1]", i, p));
  }
}

Controller parse_controller_list(const std::string& text) {
  Controller c;
  std::size_t start = 0;
  int count = 0;
  // Every comma separates two numbers: "0,...,1," is refused (std::getline dropped the empty
  // last item, and with it the sign that the list was cut or mistyped).
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (item.find_first_not_of(" \t") == std::string::npos)
      throw core::InputError(fmt::format(
          "controller parameter {} is empty (two commas in a row, or one at an end?); give {} "
          "numbers separated by commas",
          count, kControllerParameters));
    if (count == kControllerParameters)
      throw core::InputError(
          fmt::format("a controller has {} parameters; more were given", kControllerParameters));
    const std::optional<double> value = core::parse_number(item);
    if (!value)
      throw core::InputError(fmt::format("controller parameter {} is '{}', not a decimal number",
                                         count, item.substr(0, 40)));
    c.parameters[count++] = *value;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (count != kControllerParameters)
    throw core::InputError(
        fmt::format("a controller has {} parameters; {} were given", kControllerParameters, count));
  validate(c);
  return c;
}

std::string to_string(const Controller& c) {
  return fmt::format("{}", fmt::join(c.parameters, ","));
}

}  // namespace tres::hexapod
