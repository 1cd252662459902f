#include "hexapod/simulated_robot.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/rng.hpp"

namespace tres::hexapod {

SimulatedRobot::SimulatedRobot(const RobotDescription& robot, const Damage& damage,
                               std::uint64_t seed, GroundTruthLog& ground_truth, SensorSpec sensors,
                               OdeSettings physics, AccelerometerSpec accelerometer)
    : physics_(robot, damage, physics),
      seed_(seed),
      sensors_(sensors),
      ground_truth_(&ground_truth),
      accelerometer_(accelerometer) {
  // A stream no trial id reaches (ids count up from 0 or 1).
  core::Rng rng(core::derive_seed(seed_, UINT64_MAX));
  const double h = accelerometer_.offset_half_range;
  accelerometer_offset_ = {rng.uniform(-h, h), rng.uniform(-h, h), rng.uniform(-h, h)};
}

ActionReading SimulatedRobot::act(int action, std::uint64_t trial_id,
                                  const ActionSchedule& schedule) {
  const OneLegAction what = one_leg_action(action);
  std::optional<AccelerometerTrace> trace = physics_.perform(what, schedule);
  ActionReading reading;
  reading.duration = schedule.settle_time +
                     (trace ? trace->action_time : schedule.max_action_time) +
                     sensors_.action_reset_time;
  if (trace)
    reading.orientation = read_accelerometer(*trace, accelerometer_, accelerometer_offset_,
                                             core::derive_seed(seed_, trial_id));
  else
    reading.failure = "simulation failed during the action";
  ground_truth_->actions_.push_back({trial_id, action, std::move(trace)});
  return reading;
}

BodyOrientation read_accelerometer(const AccelerometerTrace& trace, const AccelerometerSpec& spec,
                                   const Vec3& offset, std::uint64_t noise_seed) {
  core::Rng rng(noise_seed);
  auto measure = [&](double value, double bias, double noise) {
    const double v = value + bias + rng.normal(0.0, noise);
    return spec.resolution ? std::round(v / *spec.resolution) * *spec.resolution : v;
  };
  AccelerometerTrace read;
  for (const Vec3& f : trace.samples)
    read.samples.push_back({measure(f.x, offset.x, spec.noise_xy),
                            measure(f.y, offset.y, spec.noise_xy),
                            measure(f.z, offset.z, spec.noise_z)});
  return ideal_reading(read);
}

OnboardReading SimulatedRobot::run(const Controller& controller, std::uint64_t trial_id) {
  RolloutOutcome outcome = physics_.simulate(controller);
  OnboardReading reading = read_sensors(outcome, sensors_, core::derive_seed(seed_, trial_id));
  ground_truth_->trials_.push_back({trial_id, std::move(outcome)});
  return reading;
}

std::optional<std::string> tracking_lost(const Rollout& r, const SensorSpec& sensors) {
  if (r.body_touched_ground) return "tracking lost: the body touched the floor";
  if (r.max_tilt > sensors.lost_tilt) return legged::tilt_text(r.max_tilt);
  return std::nullopt;
}

OnboardReading read_sensors(const RolloutOutcome& outcome, const SensorSpec& sensors,
                            std::uint64_t noise_seed) {
  OnboardReading reading;
  reading.duration = kTrialDuration + sensors.reset_time;
  if (const auto* failure = std::get_if<Divergence>(&outcome)) {
    reading.lost_reason = legged::divergence_text(failure->time, failure->reason);
    return reading;
  }
  const Rollout& r = std::get<Rollout>(outcome);
  reading.mean_up = r.mean_up;
  if (std::optional<std::string> lost = tracking_lost(r, sensors)) {
    reading.lost_reason = std::move(*lost);
    return reading;
  }
  reading.displacement = legged::odometry_estimate(r.x_displacement, sensors.odometry, noise_seed);
  return reading;
}

}  // namespace tres::hexapod
