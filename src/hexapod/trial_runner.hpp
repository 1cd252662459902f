#pragma once
// The trial schedule shared by both engines: settle, then 100 control steps of 30 ms, the
// servo law every physics step, and the recording of poses and contacts. An engine supplies
// only its physics through the HexapodPhysics interface below, so the two engines run the
// same experiment by construction.
#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "core/error.hpp"

#include "hexapod/body_plan.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/rollout.hpp"

namespace tres::hexapod {

struct BodyState {
  Vec3 position;
  double yaw = 0;
  double up_z = 1;  // z component of the body's up axis (1 when level)
  double speed = 0;
};

template <class P>
concept HexapodPhysics = requires(P& p, const P& cp, int index, double value) {
  { cp.joint_angle(index) } -> std::convertible_to<double>;
  p.drive(index, value, value);  // joint, target velocity, torque bound
  p.step();                      // one physics step, contacts included
  { cp.body_state() } -> std::convertible_to<BodyState>;
  // The body's orientation, world frame: unit quaternion w, x, y, z.
  { cp.body_quaternion() } -> std::convertible_to<std::array<double, 4>>;
  { cp.foot_touches_floor(index) } -> std::convertible_to<bool>;  // during the last step
  { cp.body_touches_floor() } -> std::convertible_to<bool>;       // during the last step
  { cp.timestep() } -> std::convertible_to<double>;
  { cp.failure() } -> std::convertible_to<const char*>;  // the engine's own alarm, or nullptr
};

struct TrialSchedule {
  double settle_time = 0.5;      // joints go to their t = 0 targets, robot comes to rest
  double blocked_torque = 50.0;  // a blocked joint is held by a torque no servo could overcome
  // When set, Rollout::poses gets the robot's pose at this many frames per second of trial
  // time, for drawing. Unset (the default, and the optimizer's case) records nothing.
  std::optional<double> pose_frame_rate;
};

// Physics steps in one 30 ms control period; throws core::InputError unless the step
// divides the period.
inline int substeps_per_control_period(double timestep) {
  const double steps = kControlPeriod / timestep;
  if (!(timestep > 0) || std::abs(steps - std::round(steps)) > 1e-9)
    throw core::InputError(fmt::format(
        "time step {} s is not allowed: it must be positive and divide the {} s control period",
        timestep, kControlPeriod));
  return static_cast<int>(std::lround(steps));
}

// The authors' servo law: v = gain (target - q), bounded.
inline double servo_velocity(const ServoSpec& servo, double target, double q) {
  return std::clamp(servo.position_gain * (target - q), -servo.max_speed, servo.max_speed);
}

// Records Rollout::poses: frame k shows the physics step nearest to trial time k / rate.
class PoseRecorder {
 public:
  PoseRecorder(double frame_rate, double timestep) : rate_(frame_rate), timestep_(timestep) {
    if (!(frame_rate > 0) || !std::isfinite(frame_rate))
      throw core::InputError(
          fmt::format("frame rate {} is not allowed: it must be a positive number", frame_rate));
    frames_ = static_cast<int>(std::floor(kTrialDuration * frame_rate + 1e-9)) + 1;
  }

  // Called with the trial's physics steps done so far: 0 at the start, then after each step.
  template <HexapodPhysics P>
  void after_step(const P& physics, const BodyPlan& plan, int steps, std::vector<RobotPose>& out) {
    const double t = steps * timestep_;
    for (; next_ < frames_ && t >= next_ / rate_ - timestep_ / 2; ++next_) {
      RobotPose pose;
      pose.time = t;
      const BodyState b = physics.body_state();
      pose.position = {b.position.x, b.position.y, b.position.z};
      pose.orientation = physics.body_quaternion();
      for (int i = 0; i < kJoints; ++i)
        if (plan.legs[i / kJointsPerLeg].present) pose.joint_angles[i] = physics.joint_angle(i);
      out.push_back(pose);
    }
  }

 private:
  double rate_, timestep_;
  int frames_ = 0, next_ = 0;
};

template <HexapodPhysics P>
RolloutOutcome run_trial(P& physics, const BodyPlan& plan, const Controller& controller,
                         const TrialSchedule& schedule = {}) {
  const ServoSpec& servo = plan.servo;
  const int substeps = substeps_per_control_period(physics.timestep());
  JointTargets hold{};  // where blocked joints stay, read when the trial starts

  auto drive_all = [&](const JointTargets& targets, bool trial_started) {
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!plan.legs[leg].present) continue;
      for (int j = 0; j < kJointsPerLeg; ++j) {
        const int i = leg * kJointsPerLeg + j;
        const JointCondition condition = plan.legs[leg].joints[j].condition;
        const double q = physics.joint_angle(i);
        if (!trial_started || condition == JointCondition::working)
          physics.drive(i, servo_velocity(servo, targets[i], q), servo.max_torque);
        else if (condition == JointCondition::unpowered)
          physics.drive(i, 0.0, 0.0);
        else
          physics.drive(i, servo_velocity(servo, hold[i], q), schedule.blocked_torque);
      }
    }
  };
  auto diverged = [&]() -> const char* {
    if (const char* engine_alarm = physics.failure()) return engine_alarm;
    const BodyState b = physics.body_state();
    if (!std::isfinite(b.position.x + b.position.y + b.position.z + b.up_z + b.speed))
      return "non-finite body state";
    if (std::abs(b.position.x) > 50 || std::abs(b.position.y) > 50 || b.position.z > 10 ||
        b.position.z < -1 || b.speed > 30)
      return "body thrown off";
    return nullptr;
  };

  // Settling: the servos bring the legs to the t = 0 targets, the robot comes to rest.
  const JointTargets initial = joint_targets(controller, 0.0);
  const int settle_steps = static_cast<int>(std::lround(schedule.settle_time / physics.timestep()));
  for (int s = 0; s < settle_steps; ++s) {
    drive_all(initial, false);
    physics.step();
  }
  if (const char* why = diverged()) return Divergence{0.0, fmt::format("while settling: {}", why)};

  Rollout r;
  const BodyState start = physics.body_state();
  r.start = {start.position.x, start.position.y, start.yaw};
  for (int i = 0; i < kJoints; ++i)
    if (plan.legs[i / kJointsPerLeg].present) hold[i] = physics.joint_angle(i);
  std::optional<PoseRecorder> recorder;
  if (schedule.pose_frame_rate) {
    recorder.emplace(*schedule.pose_frame_rate, physics.timestep());
    recorder->after_step(physics, plan, 0, r.poses);
  }

  for (int step = 0; step < kControlSteps; ++step) {
    const JointTargets targets = joint_targets(controller, step * kControlPeriod);
    for (int s = 0; s < substeps; ++s) {
      drive_all(targets, true);
      physics.step();
      const BodyState b = physics.body_state();
      r.max_tilt = std::max(r.max_tilt, std::acos(std::clamp(b.up_z, -1.0, 1.0)));
      r.body_touched_ground = r.body_touched_ground || physics.body_touches_floor();
      if (recorder) recorder->after_step(physics, plan, step * substeps + s + 1, r.poses);
    }
    const double t = (step + 1) * kControlPeriod;
    if (const char* why = diverged()) return Divergence{t, why};
    const BodyState b = physics.body_state();
    r.trajectory[step] = {b.position.x - start.position.x, b.position.y - start.position.y, b.yaw};
    for (int leg = 0; leg < kLegs; ++leg)
      r.contacts[leg][step] = plan.legs[leg].present && physics.foot_touches_floor(leg) ? 1 : 0;
  }
  r.x_displacement = r.trajectory.back().x;
  r.tipped_over = r.max_tilt > kTippedOverTilt;
  return r;
}

}  // namespace tres::hexapod
