#pragma once
// The schedule of a trial on every legged platform, whatever its engine: while the robot
// settles the servos bring the joints to the controller's t = 0 targets, then each control
// step's targets are driven for the physics steps of that control step; the body is checked
// for a diverged simulation after settling and after every control step. A platform supplies
// its physics and what it records through a LeggedTrial.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <optional>
#include <string>

#include <fmt/format.h>

namespace tres::legged {

// The physics blew up (non-finite state, or a body thrown off): there is no number to report.
struct Divergence {
  double time = 0;  // trial time when it was detected [s]
  std::string reason;
};

// The authors' servo law: v = gain (target - q), bounded by the servo's speed.
template <class Servo>
double servo_velocity(const Servo& servo, double target, double q) {
  return std::clamp(servo.position_gain * (target - q), -servo.max_speed, servo.max_speed);
}

// Why a body at (x, y, z) with up-axis component `up_z` and `speed` says the simulation
// diverged, or nullptr.
inline const char* body_diverged(double x, double y, double z, double up_z, double speed) {
  if (!std::isfinite(x + y + z + up_z + speed)) return "non-finite body state";
  if (std::abs(x) > 50 || std::abs(y) > 50 || z > 10 || z < -1 || speed > 30)
    return "body thrown off";
  return nullptr;
}

// Physics steps the robot settles for.
inline int settle_steps(double settle_time, double timestep) {
  return static_cast<int>(std::lround(settle_time / timestep));
}

// Frames recorded at `frame_rate` over a trial of `duration`: at t = 0 and every 1 / rate.
inline int frame_count(double duration, double frame_rate) {
  return static_cast<int>(std::floor(duration * frame_rate + 1e-9)) + 1;
}

struct DriveSchedule {
  int settle_steps = 0;       // physics steps before the trial starts
  int control_steps = 0;      // of the trial
  int substeps = 0;           // physics steps per control step
  double control_period = 0;  // [s]
};

// What a platform's trial supplies to drive_trial.
template <class T>
concept LeggedTrial = requires(T& t, double time, int count) {
  t.targets(time);                 // the controller's joint targets at trial time `time`
  t.drive(t.targets(time), true);  // the servos towards them, trial started or settling
  t.step();                        // one physics step
  { t.diverged() } -> std::convertible_to<const char*>;  // the engine's or body's alarm
  t.start();                    // once settled: where the trial starts from
  t.after_physics_step(count);  // with the trial's physics steps done so far
  t.after_control_step(count);  // with the index of the control step just done
};

// Settles, then drives the trial; the divergence, if it diverged.
template <LeggedTrial T>
std::optional<Divergence> drive_trial(T& trial, const DriveSchedule& s) {
  const auto initial = trial.targets(0.0);
  for (int k = 0; k < s.settle_steps; ++k) {
    trial.drive(initial, false);
    trial.step();
  }
  if (const char* why = trial.diverged())
    return Divergence{0.0, fmt::format("while settling: {}", why)};
  trial.start();
  for (int step = 0; step < s.control_steps; ++step) {
    const auto targets = trial.targets(step * s.control_period);
    for (int k = 0; k < s.substeps; ++k) {
      trial.drive(targets, true);
      trial.step();
      trial.after_physics_step(step * s.substeps + k + 1);
    }
    if (const char* why = trial.diverged()) return Divergence{(step + 1) * s.control_period, why};
    trial.after_control_step(step);
  }
  return std::nullopt;
}

}  // namespace tres::legged
