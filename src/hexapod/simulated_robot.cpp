#include "hexapod/simulated_robot.hpp"

#include <numbers>

#include <fmt/format.h>

#include "core/rng.hpp"

namespace tres::hexapod {

SimulatedRobot::SimulatedRobot(const RobotDescription& robot, const Damage& damage,
                               std::uint64_t seed, GroundTruthLog& ground_truth, SensorSpec sensors,
                               OdeSettings physics)
    : physics_(robot, damage, physics),
      seed_(seed),
      sensors_(sensors),
      ground_truth_(&ground_truth) {}

OnboardReading SimulatedRobot::run(const Controller& controller, std::uint64_t trial_id) {
  RolloutOutcome outcome = physics_.simulate(controller);
  OnboardReading reading = read_sensors(outcome, sensors_, core::derive_seed(seed_, trial_id));
  ground_truth_->trials_.push_back({trial_id, std::move(outcome)});
  return reading;
}

OnboardReading read_sensors(const RolloutOutcome& outcome, const SensorSpec& sensors,
                            std::uint64_t noise_seed) {
  OnboardReading reading;
  reading.duration = kTrialDuration + sensors.reset_time;
  if (const auto* failure = std::get_if<Divergence>(&outcome)) {
    reading.lost_reason =
        fmt::format("simulation diverged at t = {:.2f} s: {}", failure->time, failure->reason);
    return reading;
  }
  const Rollout& r = std::get<Rollout>(outcome);
  if (r.body_touched_ground) {
    reading.lost_reason = "tracking lost: the body touched the floor";
    return reading;
  }
  if (r.max_tilt > sensors.lost_tilt) {
    reading.lost_reason = fmt::format("tracking lost: the body tilted {:.0f} degrees",
                                      r.max_tilt * 180 / std::numbers::pi);
    return reading;
  }
  core::Rng rng(noise_seed);
  const double relative = rng.normal(0.0, sensors.relative_noise_sd);
  const double absolute = rng.normal(0.0, sensors.noise_sd);
  reading.displacement = r.x_displacement * (1.0 + relative) + absolute;
  return reading;
}

}  // namespace tres::hexapod
