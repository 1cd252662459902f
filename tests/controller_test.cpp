#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "harness/platform_tools.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/hexapod_platform.hpp"

namespace tres::hexapod {
namespace {

constexpr double pi = std::numbers::pi;

TEST(Controller, GammaIsTheTanhOfASine) {
  EXPECT_DOUBLE_EQ(gamma(0.0, 1.0, 0.0), 0.0);
  // sin(2 pi 0.25) = 1, so gamma = tanh(4) = 0.999329...
  EXPECT_NEAR(gamma(0.25, 1.0, 0.0), 0.9993292997, 1e-9);
  EXPECT_NEAR(gamma(0.0, 0.5, 0.75), -0.5 * 0.9993292997, 1e-9);
  EXPECT_NEAR(gamma(1.25, 1.0, 0.0), gamma(0.25, 1.0, 0.0), 1e-12);  // period 1 s
}

TEST(Controller, ReferenceGaitTargetsByHand) {
  const Controller c = reference_gait();
  // t = 0: leg 0 (phi1 0, phi2 0.25): j0 = pi/8 tanh(0) = 0; j1 = pi/4 * 0.25 * tanh(4 sin(pi/2)).
  const JointTargets t0 = joint_targets(c, 0.0);
  const double lift = pi / 4 * 0.25 * std::tanh(4.0);
  EXPECT_NEAR(t0[joint_index(0, JointId::j0)], 0.0, 1e-12);
  EXPECT_NEAR(t0[joint_index(0, JointId::j1)], lift, 1e-12);
  EXPECT_NEAR(t0[joint_index(0, JointId::j2)], -lift, 1e-12);
  // Leg 1 (phi2 0.75) is in the other tripod: pressed down while leg 0 is lifted.
  EXPECT_NEAR(t0[joint_index(1, JointId::j1)], -lift, 1e-12);
  // t = 0.25: leg 0 j0 = pi/8 tanh(4 sin(pi/2)); leg 4 (phi1 0.5) swings the other way.
  const JointTargets t1 = joint_targets(c, 0.25);
  EXPECT_NEAR(t1[joint_index(0, JointId::j0)], pi / 8 * std::tanh(4.0), 1e-12);
  EXPECT_NEAR(t1[joint_index(4, JointId::j0)], -pi / 8 * std::tanh(4.0), 1e-12);
  EXPECT_NEAR(t1[joint_index(0, JointId::j1)], pi / 4 * 0.25 * std::tanh(4 * std::sin(pi)), 1e-12);
}

TEST(Controller, RandomControllersUseTheFiveLevelsAndDependOnTheSeed) {
  const Controller a = random_controller(7), b = random_controller(7), c = random_controller(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (double p : a.parameters) EXPECT_DOUBLE_EQ(std::fmod(p, 0.25), 0.0) << p;
}

// --controller as the command line reads it for the hexapod.
Controller parse_controller_list(const std::string& text) {
  return to_controller(harness::platform_controller(hexapod_platform(), text));
}

TEST(Controller, ParsesTwentyFourNumbersAndRefusesOthers) {
  const Controller ref = reference_gait();
  EXPECT_EQ(parse_controller_list(to_string(ref)), ref);
  EXPECT_THROW(parse_controller_list("0.5,0.5"), core::InputError);
  std::string too_many = to_string(ref) + ",0";
  EXPECT_THROW(parse_controller_list(too_many), core::InputError);
  std::string out_of_range = to_string(ref);
  out_of_range[0] = '2';  // "1,0,..." becomes "2,0,..."
  EXPECT_THROW(parse_controller_list(out_of_range), core::InputError);
  std::string not_a_number = to_string(ref);
  not_a_number[0] = 'x';
  EXPECT_THROW(parse_controller_list(not_a_number), core::InputError);
}

}  // namespace
}  // namespace tres::hexapod
