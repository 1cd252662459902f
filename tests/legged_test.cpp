// What every legged platform shares (src/legged): the odometry's reading, the trial schedule
// and the rule of controller parameters.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "legged/controller_parameters.hpp"
#include "legged/odometry.hpp"
#include "legged/trial_schedule.hpp"

namespace tres::legged {
namespace {

TEST(Legged, OdometryEstimateIsTheDisplacementWithRelativeThenAbsoluteNoise) {
  const OdometryNoise noise{0.02, 0.05};
  core::Rng rng(7);
  const double relative = rng.normal(0.0, 0.05);
  const double absolute = rng.normal(0.0, 0.02);
  EXPECT_EQ(odometry_estimate(0.4, noise, 7), 0.4 * (1.0 + relative) + absolute);
  EXPECT_EQ(odometry_estimate(0.4, noise, 7), odometry_estimate(0.4, noise, 7));
  EXPECT_NE(odometry_estimate(0.4, noise, 7), odometry_estimate(0.4, noise, 8));
  EXPECT_EQ(odometry_estimate(0.4, {0.0, 0.0}, 7), 0.4);
}

TEST(Legged, OdometryNoiseReadsBackFromItsJsonAndRefusesNonFiniteValues) {
  const OdometryNoise noise{0.03, 0.07};
  const nlohmann::json j = {{"sensors", odometry_noise_json(noise)}};
  EXPECT_EQ(j["sensors"].dump(), R"({"noise_sd":0.03,"relative_noise_sd":0.07})");
  const OdometryNoise read = read_odometry_noise(core::FieldReader(j, "test"), "sensors.");
  EXPECT_EQ(read.noise_sd, 0.03);
  EXPECT_EQ(read.relative_noise_sd, 0.07);
  nlohmann::json bad = j;
  bad["sensors"]["noise_sd"] = "x";
  EXPECT_THROW(read_odometry_noise(core::FieldReader(bad, "test"), "sensors."), core::InputError);
}

TEST(Legged, ControllerParametersAreCountedAndInTheUnitInterval) {
  const std::vector<double> good = {0.0, 0.5, 1.0};
  EXPECT_NO_THROW(check_controller_parameters(good, 3, "tripod"));
  try {
    check_controller_parameters(good, 4, "tripod");
    FAIL() << "accepted 3 parameters for 4";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "a tripod controller has 4 parameters, not 3");
  }
  const std::vector<double> out = {0.0, 1.5};
  try {
    check_unit_parameters(out);
    FAIL() << "accepted 1.5";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller parameter 1 is 1.5"), std::string::npos);
  }
}

// A trial that writes down what the schedule asked of it.
struct Script {
  std::vector<std::string> calls;
  int diverge_after_steps = -1;  // physics steps after which the body is thrown off
  int physics_steps = 0;
  double targets(double t) {
    calls.push_back("targets " + std::to_string(t));
    return t;
  }
  void drive(double, bool started) { calls.push_back(started ? "drive" : "settle"); }
  void step() { ++physics_steps; }
  const char* diverged() const {
    return diverge_after_steps >= 0 && physics_steps >= diverge_after_steps ? "body thrown off"
                                                                            : nullptr;
  }
  void start() { calls.push_back("start"); }
  void after_physics_step(int steps) { calls.push_back("after " + std::to_string(steps)); }
  void after_control_step(int step) { calls.push_back("control " + std::to_string(step)); }
};

TEST(Legged, TrialSettlesThenDrivesEachControlStepsTargetsForItsPhysicsSteps) {
  Script s;
  EXPECT_FALSE(drive_trial(s, {2, 2, 2, 0.5}));
  const std::vector<std::string> expected = {
      "targets 0.000000", "settle", "settle",  "start",     "targets 0.000000", "drive",
      "after 1",          "drive",  "after 2", "control 0", "targets 0.500000", "drive",
      "after 3",          "drive",  "after 4", "control 1"};
  EXPECT_EQ(s.calls, expected);
  EXPECT_EQ(s.physics_steps, 6);
}

TEST(Legged, TrialThatDivergesSaysWhenWhileSettlingOrAfterItsControlStep) {
  Script settling;
  settling.diverge_after_steps = 0;
  const auto early = drive_trial(settling, {3, 2, 2, 0.5});
  ASSERT_TRUE(early);
  EXPECT_EQ(early->time, 0.0);
  EXPECT_EQ(early->reason, "while settling: body thrown off");
  Script driving;
  driving.diverge_after_steps = 5;  // 1 settling + 2 of control step 0 + 2 of step 1
  const auto late = drive_trial(driving, {1, 3, 2, 0.5});
  ASSERT_TRUE(late);
  EXPECT_EQ(late->time, 1.0);
  EXPECT_EQ(late->reason, "body thrown off");
  EXPECT_EQ(driving.calls.back(), "after 4");  // no control step recorded once diverged
}

TEST(Legged, BodyDivergesWhenNotFiniteOrThrownOff) {
  EXPECT_EQ(body_diverged(0, 0, 0.1, 1, 0.2), nullptr);
  EXPECT_STREQ(body_diverged(0, 0, 0.1, 1, std::nan("")), "non-finite body state");
  EXPECT_STREQ(body_diverged(51, 0, 0.1, 1, 0.2), "body thrown off");
  EXPECT_STREQ(body_diverged(0, 0, -2, 1, 0.2), "body thrown off");
  EXPECT_EQ(frame_count(3.0, 30), 91);
  EXPECT_EQ(settle_steps(0.5, 0.001), 500);
}

}  // namespace
}  // namespace tres::legged
