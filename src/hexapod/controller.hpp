#pragma once
// The paper's 24-parameter periodic controller (section 4.1, appendix C).
#include <array>
#include <cstdint>
#include <string>

#include "hexapod/description.hpp"

namespace tres::hexapod {

inline constexpr int kControllerParameters = 4 * kLegs;
inline constexpr double kControlPeriod = 0.030;  // targets are sent every 30 ms
inline constexpr double kTrialDuration = 3.0;    // seconds
inline constexpr int kControlSteps = 100;        // 3 s / 30 ms

// Parameters leg by leg: (alpha1, phi1, alpha2, phi2), each in [0, 1].
struct Controller {
  std::array<double, kControllerParameters> parameters{};

  double alpha1(int leg) const { return parameters[4 * leg + 0]; }
  double phi1(int leg) const { return parameters[4 * leg + 1]; }
  double alpha2(int leg) const { return parameters[4 * leg + 2]; }
  double phi2(int leg) const { return parameters[4 * leg + 3]; }
  bool operator==(const Controller&) const = default;
};

using JointTargets = std::array<double, kJoints>;

// gamma(t, a, p) = a tanh(4 sin(2 pi (t + p))), period 1 s.
double gamma(double t, double amplitude, double phase);

// Joint targets at time t: j0 = (pi/8) gamma(a1, p1), j1 = (pi/4) gamma(a2, p2), j2 = -j1.
JointTargets joint_targets(const Controller& controller, double t);

// The classic tripod gait of appendix C, Table 4.
Controller reference_gait();

// 24 parameters drawn uniformly from {0, 0.25, 0.5, 0.75, 1}.
Controller random_controller(std::uint64_t seed);

// Throws core::InputError unless every parameter is finite and in [0, 1].
void validate(const Controller& controller);

// "c0,c1,...,c23": the parameters separated by commas (harness::platform_controller reads it).
std::string to_string(const Controller& controller);

}  // namespace tres::hexapod
