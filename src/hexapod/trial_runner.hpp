#pragma once
// The hexapod's trial, the same for both engines: the legged platforms' schedule
// (legged/trial_schedule.hpp) with 100 control steps of 30 ms, the servo law every physics
// step, and the recording of poses and contacts. An engine supplies only its physics through
// the HexapodPhysics interface below, so the two engines run the same experiment by
// construction.
#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "core/error.hpp"

#include "hexapod/body_plan.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/rollout.hpp"
#include "legged/attitude.hpp"
#include "legged/trial_schedule.hpp"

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

using legged::servo_velocity;

// Records Rollout::poses: frame k shows the physics step nearest to trial time k / rate.
class PoseRecorder {
 public:
  PoseRecorder(double frame_rate, double timestep) : rate_(frame_rate), timestep_(timestep) {
    if (!(frame_rate > 0) || !std::isfinite(frame_rate))
      throw core::InputError(
          fmt::format("frame rate {} is not allowed: it must be a positive number", frame_rate));
    frames_ = legged::frame_count(kTrialDuration, frame_rate);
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

// A trial of the hexapod on physics P as legged::drive_trial runs it: the servo law on every
// present joint, the recording of tilt, floor contacts, poses and the trajectory.
template <HexapodPhysics P>
class HexapodTrial {
 public:
  HexapodTrial(P& physics, const BodyPlan& plan, const Controller& controller,
               const TrialSchedule& schedule)
      : physics_(physics), plan_(plan), controller_(controller), schedule_(schedule) {}

  JointTargets targets(double t) const { return joint_targets(controller_, t); }
  void drive(const JointTargets& targets, bool trial_started) {
    const ServoSpec& servo = plan_.servo;
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!plan_.legs[leg].present) continue;
      for (int j = 0; j < kJointsPerLeg; ++j) {
        const int i = leg * kJointsPerLeg + j;
        const JointCondition condition = plan_.legs[leg].joints[j].condition;
        const double q = physics_.joint_angle(i);
        if (!trial_started || condition == JointCondition::working)
          physics_.drive(i, servo_velocity(servo, targets[i], q), servo.max_torque);
        else if (condition == JointCondition::unpowered)
          physics_.drive(i, 0.0, 0.0);
        else
          physics_.drive(i, servo_velocity(servo, hold_[i], q), schedule_.blocked_torque);
      }
    }
  }
  void step() { physics_.step(); }
  const char* diverged() const {
    if (const char* engine_alarm = physics_.failure()) return engine_alarm;
    const BodyState b = physics_.body_state();
    return legged::body_diverged(b.position.x, b.position.y, b.position.z, b.up_z, b.speed);
  }
  // Where the trial starts, and where blocked joints stay.
  void start() {
    start_ = physics_.body_state();
    r_.start = {start_.position.x, start_.position.y, start_.yaw};
    for (int i = 0; i < kJoints; ++i)
      if (plan_.legs[i / kJointsPerLeg].present) hold_[i] = physics_.joint_angle(i);
    if (schedule_.pose_frame_rate) {
      recorder_.emplace(*schedule_.pose_frame_rate, physics_.timestep());
      recorder_->after_step(physics_, plan_, 0, r_.poses);
    }
  }
  void after_physics_step(int steps) {
    const BodyState b = physics_.body_state();
    r_.max_tilt = std::max(r_.max_tilt, std::acos(std::clamp(b.up_z, -1.0, 1.0)));
    r_.body_touched_ground = r_.body_touched_ground || physics_.body_touches_floor();
    if (recorder_) recorder_->after_step(physics_, plan_, steps, r_.poses);
  }
  void after_control_step(int step) {
    const BodyState b = physics_.body_state();
    r_.trajectory[step] = {b.position.x - start_.position.x, b.position.y - start_.position.y,
                           b.yaw};
    for (int leg = 0; leg < kLegs; ++leg)
      r_.contacts[leg][step] = plan_.legs[leg].present && physics_.foot_touches_floor(leg) ? 1 : 0;
    const auto [forward, left, up] = legged::up_in_body(physics_.body_quaternion());
    attitude_.add(forward, left, up);  // the hexapod's body axes: x forward, y left, z up
  }

  Rollout finish() {
    r_.x_displacement = r_.trajectory.back().x;
    r_.tipped_over = r_.max_tilt > kTippedOverTilt;
    r_.mean_up = attitude_.mean();
    return std::move(r_);
  }

 private:
  P& physics_;
  const BodyPlan& plan_;
  const Controller& controller_;
  const TrialSchedule& schedule_;
  JointTargets hold_{};  // where blocked joints stay, read when the trial starts
  BodyState start_;
  std::optional<PoseRecorder> recorder_;
  legged::MeanAttitude attitude_;
  Rollout r_;
};

template <HexapodPhysics P>
RolloutOutcome run_trial(P& physics, const BodyPlan& plan, const Controller& controller,
                         const TrialSchedule& schedule = {}) {
  const int substeps = substeps_per_control_period(physics.timestep());
  HexapodTrial<P> trial(physics, plan, controller, schedule);
  if (auto divergence = legged::drive_trial(
          trial, {legged::settle_steps(schedule.settle_time, physics.timestep()), kControlSteps,
                  substeps, kControlPeriod}))
    return std::move(*divergence);
  return trial.finish();
}

}  // namespace tres::hexapod
