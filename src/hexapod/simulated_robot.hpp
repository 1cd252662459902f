#pragma once
// The simulated robot as an adaptation algorithm meets it: it runs a controller and reports
// only what on-board sensors give (SPEC section 5). Ground truth goes to a GroundTruthLog
// that only its owner, the experiment harness, can read: the robot has no way to hand it
// out, so code that holds a robot cannot reach it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "hexapod/ode_robot.hpp"
#include "legged/odometry.hpp"

namespace tres::hexapod {

struct SensorSpec {
  legged::OdometryNoise odometry;  // of the displacement estimate
  double lost_tilt = 0.52;         // beyond ~30 degrees of tilt the camera loses track [rad]
  double reset_time = 10.0;        // putting the robot back between trials [s]
  double action_reset_time = 1.0;  // bringing the leg back to rest after a one-leg action [s]
};

// The on-board 3-axis accelerometer at the body centre (the paper's ADXL345), in g. Datasheet
// figures, +-2 g full-resolution mode at 100 Hz: 3.9 mg per LSB, noise 0.75 LSB rms on x and
// y, 1.1 LSB on z. The zero-g offset (+-40 mg typical) is taken as calibrated with the chip's
// offset registers, whose 15.6 mg step leaves a residual uniform in +-7.8 mg per axis, fixed
// for the robot (drawn once from its seed).
struct AccelerometerSpec {
  std::optional<double> resolution = 0.0039;  // quantization step; empty: none
  double noise_xy = 0.75 * 0.0039;            // rms per sample, x and y
  double noise_z = 1.1 * 0.0039;              // rms per sample, z
  double offset_half_range = 0.0078;          // residual offset after calibration, per axis
  // No noise, no quantization, no offset: the reading is the true mean specific force.
  static AccelerometerSpec ideal() { return {std::nullopt, 0.0, 0.0, 0.0}; }
};

// What the accelerometer gives after a one-leg action: body roll and pitch from the mean of
// the read window's samples.
struct ActionReading {
  std::optional<BodyOrientation> orientation;  // empty when the action could not be read
  std::string failure;                         // why, when empty
  double duration = 0;                         // robot time, leg brought back included [s]
};

// What the robot's own sensors report after a trial.
struct OnboardReading {
  std::optional<double> displacement;  // SLAM estimate of forward displacement; empty when lost
  std::string lost_reason;             // why there is no estimate, when there is none
  double duration = 0;                 // robot time the trial took, reset included [s]
  // The accelerometer's mean attitude (Rollout::mean_up); empty when the simulation diverged.
  std::optional<std::array<double, 3>> mean_up;
};

// What really happened in one trial, for the harness that scores results.
struct GroundTruth {
  std::uint64_t trial_id = 0;
  RolloutOutcome outcome;
};

// What a perfect accelerometer read in one one-leg action.
struct ActionGroundTruth {
  std::uint64_t trial_id = 0;
  int action = 0;
  std::optional<AccelerometerTrace> trace;  // empty when the simulation failed
};

class GroundTruthLog {
 public:
  const std::vector<GroundTruth>& trials() const { return trials_; }
  const GroundTruth& last() const { return trials_.back(); }
  const std::vector<ActionGroundTruth>& actions() const { return actions_; }

 private:
  friend class SimulatedRobot;
  std::vector<GroundTruth> trials_;
  std::vector<ActionGroundTruth> actions_;
};

class SimulatedRobot {
 public:
  // `seed` fixes the sensor noise: trial `id` always gets the same noise, so a resumed run
  // sees the readings an uninterrupted one would have.
  SimulatedRobot(const RobotDescription& robot, const Damage& damage, std::uint64_t seed,
                 GroundTruthLog& ground_truth, SensorSpec sensors = {}, OdeSettings physics = {},
                 AccelerometerSpec accelerometer = {});

  OnboardReading run(const Controller& controller, std::uint64_t trial_id);
  // One one-leg action (one_leg_action.hpp), read by the accelerometer; trial `id` always
  // gets the same sensor noise.
  ActionReading act(int action, std::uint64_t trial_id, const ActionSchedule& schedule = {});

  const SensorSpec& sensors() const { return sensors_; }

 private:
  OdeHexapod physics_;
  std::uint64_t seed_;
  SensorSpec sensors_;
  GroundTruthLog* ground_truth_;
  AccelerometerSpec accelerometer_;
  Vec3 accelerometer_offset_;  // this robot's residual zero-g offset [g]
};

// The accelerometer's reading of a true trace: per sample offset + noise, quantized, then the
// mean's orientation. Pure: the same arguments give the same reading.
BodyOrientation read_accelerometer(const AccelerometerTrace& trace, const AccelerometerSpec& spec,
                                   const Vec3& offset, std::uint64_t noise_seed);

// Why the robot's sensors lose track of a rollout (the body touched the floor or tilted past
// the threshold), or nothing when they keep it.
std::optional<std::string> tracking_lost(const Rollout& rollout, const SensorSpec& sensors);

// The on-board reading a rollout gives: noisy estimate, or lost when the body tilted past
// the threshold or touched the floor. Pure: the same arguments give the same reading.
OnboardReading read_sensors(const RolloutOutcome& outcome, const SensorSpec& sensors,
                            std::uint64_t noise_seed);

}  // namespace tres::hexapod
