#pragma once
// The simulated robot as an adaptation algorithm meets it: it runs a controller and reports
// only what on-board sensors give (SPEC section 5). Ground truth goes to a GroundTruthLog
// that only its owner, the experiment harness, can read: the robot has no way to hand it
// out, so code that holds a robot cannot reach it.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "hexapod/ode_robot.hpp"

namespace tres::hexapod {

struct SensorSpec {
  double noise_sd = 0.02;           // additive noise of the displacement estimate [m]
  double relative_noise_sd = 0.05;  // noise proportional to the displacement
  double lost_tilt = 0.52;          // beyond ~30 degrees of tilt the camera loses track [rad]
  double reset_time = 10.0;         // putting the robot back between trials [s]
};

// What the robot's own sensors report after a trial.
struct OnboardReading {
  std::optional<double> displacement;  // SLAM estimate of forward displacement; empty when lost
  std::string lost_reason;             // why there is no estimate, when there is none
  double duration = 0;                 // robot time the trial took, reset included [s]
};

// What really happened in one trial, for the harness that scores results.
struct GroundTruth {
  std::uint64_t trial_id = 0;
  RolloutOutcome outcome;
};

class GroundTruthLog {
 public:
  const std::vector<GroundTruth>& trials() const { return trials_; }
  const GroundTruth& last() const { return trials_.back(); }

 private:
  friend class SimulatedRobot;
  std::vector<GroundTruth> trials_;
};

class SimulatedRobot {
 public:
  // `seed` fixes the sensor noise: trial `id` always gets the same noise, so a resumed run
  // sees the readings an uninterrupted one would have.
  SimulatedRobot(const RobotDescription& robot, const Damage& damage, std::uint64_t seed,
                 GroundTruthLog& ground_truth, SensorSpec sensors = {}, OdeSettings physics = {});

  OnboardReading run(const Controller& controller, std::uint64_t trial_id);

  const SensorSpec& sensors() const { return sensors_; }

 private:
  OdeHexapod physics_;
  std::uint64_t seed_;
  SensorSpec sensors_;
  GroundTruthLog* ground_truth_;
};

// The on-board reading a rollout gives: noisy estimate, or lost when the body tilted past
// the threshold or touched the floor. Pure: the same arguments give the same reading.
OnboardReading read_sensors(const RolloutOutcome& outcome, const SensorSpec& sensors,
                            std::uint64_t noise_seed);

}  // namespace tres::hexapod
