#include <type_traits>
#include <variant>

#include <gtest/gtest.h>

#include "hexapod/simulated_robot.hpp"

namespace tres::hexapod {
namespace {

double true_displacement(const GroundTruthLog& log) {
  return std::get<Rollout>(log.last().outcome).x_displacement;
}

// The type boundary: an on-board reading has no field of ground truth, and the robot hands
// out nothing but readings.
template <class T>
concept HasTruth = requires(T t) {
  t.x_displacement;
}
|| requires(T t) {
  t.trajectory;
};
static_assert(!HasTruth<OnboardReading>);
static_assert(
    std::is_same_v<decltype(std::declval<SimulatedRobot&>().run(Controller{}, 0)), OnboardReading>);
template <class T>
concept HandsOutTruth = requires(T t) {
  t.ground_truth();
}
|| requires(T t) {
  t.log();
};
static_assert(!HandsOutTruth<SimulatedRobot>);

TEST(SimulatedRobot, ReferenceGaitWalksForwardUprightWhenUndamaged) {
  GroundTruthLog truth;
  SimulatedRobot robot(paper_hexapod(), {}, 1, truth);
  const OnboardReading reading = robot.run(reference_gait(), 0);
  const Rollout& r = std::get<Rollout>(truth.last().outcome);
  EXPECT_GT(r.x_displacement, 0.4);
  EXPECT_LT(r.x_displacement, 0.9);
  EXPECT_FALSE(r.fell());
  ASSERT_TRUE(reading.displacement.has_value());
  EXPECT_NEAR(*reading.displacement, r.x_displacement, 0.15);  // noisy, not wild
  EXPECT_DOUBLE_EQ(reading.duration, kTrialDuration + robot.sensors().reset_time);
}

TEST(SimulatedRobot, EveryDamageCaseCostsTheReferenceGaitAtLeast40Percent) {
  GroundTruthLog truth;
  SimulatedRobot intact(paper_hexapod(), {}, 1, truth);
  intact.run(reference_gait(), 0);
  const double case_a = true_displacement(truth);
  for (char name : std::string("BCDEFG")) {
    SimulatedRobot damaged(paper_hexapod(), named_damage(name), 1, truth);
    damaged.run(reference_gait(), 0);
    EXPECT_LE(true_displacement(truth), 0.6 * case_a) << "case " << name;
  }
}

TEST(SimulatedRobot, NoiseIsFixedByTheSeedAndTheTrialId) {
  GroundTruthLog truth;
  SimulatedRobot a(paper_hexapod(), {}, 5, truth), b(paper_hexapod(), {}, 5, truth);
  const Controller c = reference_gait();
  EXPECT_EQ(a.run(c, 3).displacement, b.run(c, 3).displacement);
  EXPECT_NE(a.run(c, 3).displacement, a.run(c, 4).displacement);
}

TEST(SimulatedRobot, SensorsLoseTrackWhenTheBodyTiltsOrTouchesTheFloor) {
  Rollout r;
  r.x_displacement = 0.3;
  SensorSpec sensors;
  r.max_tilt = sensors.lost_tilt + 0.01;
  EXPECT_FALSE(read_sensors(r, sensors, 1).displacement.has_value());
  r.max_tilt = 0;
  r.body_touched_ground = true;
  EXPECT_FALSE(read_sensors(r, sensors, 1).displacement.has_value());
  r.body_touched_ground = false;
  EXPECT_TRUE(read_sensors(r, sensors, 1).displacement.has_value());
  const OnboardReading failed = read_sensors(Divergence{1.0, "non-finite body state"}, sensors, 1);
  EXPECT_FALSE(failed.displacement.has_value());
  EXPECT_NE(failed.lost_reason.find("diverged"), std::string::npos);
}

TEST(SimulatedRobot, LostLegsNeverTouchTheFloor) {
  GroundTruthLog truth;
  SimulatedRobot robot(paper_hexapod(), named_damage('F'), 1, truth);
  robot.run(random_controller(2), 0);
  const Rollout& r = std::get<Rollout>(truth.last().outcome);
  for (int step = 0; step < kControlSteps; ++step) {
    EXPECT_EQ(r.contacts[1][step], 0);
    EXPECT_EQ(r.contacts[5][step], 0);
  }
}

}  // namespace
}  // namespace tres::hexapod
