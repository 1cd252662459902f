#pragma once
// The one-leg actions of the paper's appendix D.3 (Fig. 14) and what an accelerometer at the
// centre of the body reads after each, in either engine.
//
// Reading of Fig. 14 (the figure gives only angles): the hip yaw j0 goes to one of two
// positions, (1) -pi/6 or (2) +pi/6 (top view); for each, the femur/tibia pair takes one of
// three postures (front view): (a) femur lifted by pi/6 with the tibia kept vertical (the
// leg leaves the floor), (b) femur lowered by pi/6 with the tibia kept vertical (the leg
// pushes the body up on its side), (c) femur lifted by pi/6 and tibia folded by 2 pi/3 (the
// figure's -2pi/3), clamped to the servo's +-pi/2 limit. The other legs hold their rest pose.
// Action id = 6 leg + 3 position + posture, so ids 0..35.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexapod/body_plan.hpp"
#include "hexapod/trial_runner.hpp"

namespace tres::hexapod {

inline constexpr int kActionsPerLeg = 6;
inline constexpr int kActions = kActionsPerLeg * kLegs;

struct OneLegAction {
  int leg = 0;
  std::array<double, kJointsPerLeg> targets{};  // j0, j1, j2 of that leg [rad]
};

// Throws core::InputError unless 0 <= id < kActions.
OneLegAction one_leg_action(int id);
// The id of the action of Fig. 14 that moves `leg` to exactly `targets`; empty when none does.
std::optional<int> one_leg_action_id(int leg, std::span<const double> targets);
// "leg 3, (2,b)" style name, for logs.
std::string action_name(int id);

// The accelerometer is read once the body is still, as one would on the robot: reading at a
// fixed time catches the robot of some damages still tipping over, and the two engines do not
// tip at the same speed (measured: a 0.2 rad difference in one reading at 0.75 s, gone at 2 s).
struct ActionSchedule {
  double settle_time = 0.5;      // the robot stands at rest (all joints 0) before the action
  double move_time = 0.5;        // the leg moves (<= 0.25 s at 6.28 rad/s); no reading before
  double max_action_time = 2.0;  // read then, still or not
  double read_window = 0.1;      // the reading is the mean over the last 0.1 s ...
  double rest_speed = 0.002;     // ... once the body centre moved slower than this throughout [m/s]
  double sample_period = 0.01;   // one accelerometer sample every 10 ms (ADXL345 at 100 Hz)
  double blocked_torque = 50.0;  // as TrialSchedule: a blocked joint does not move
};

// Body-frame axes and velocity of the body, as an accelerometer needs them.
struct BodyKinematics {
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // world from body, row-major
  Vec3 velocity;                                              // of the body centre, world [m/s]
};

template <class P>
concept ActionPhysics = HexapodPhysics<P> && requires(const P& cp) {
  { cp.body_kinematics() } -> std::convertible_to<BodyKinematics>;
};

// What a perfect accelerometer at the body centre read during the read window: one
// specific force per sample (body frame, in g), each the mean over its sample period.
struct AccelerometerTrace {
  std::vector<Vec3> samples;
  double action_time = 0;  // from the start of the action to the end of the reading [s]
};

// Roll and pitch of the body from a specific force in the body frame (at rest it is the
// reaction to gravity, +z up when level): roll = atan2(fy, fz), pitch = atan2(-fx, |fy, fz|).
struct BodyOrientation {
  double roll = 0, pitch = 0;  // [rad]
};
BodyOrientation orientation_from_specific_force(const Vec3& f);
// Mean of the samples, then orientation_from_specific_force: the noise-free reading.
BodyOrientation ideal_reading(const AccelerometerTrace& trace);

inline constexpr double kGravity = 9.81;

namespace detail {
inline Vec3 specific_force_in_body(const BodyKinematics& k, const Vec3& acceleration) {
  const Vec3 w{acceleration.x / kGravity, acceleration.y / kGravity, acceleration.z / kGravity + 1};
  const auto& r = k.rotation;  // body axis i is column i: f_body = R^T w
  return {r[0] * w.x + r[3] * w.y + r[6] * w.z, r[1] * w.x + r[4] * w.y + r[7] * w.z,
          r[2] * w.x + r[5] * w.y + r[8] * w.z};
}
}  // namespace detail

// The robot is put down in the rest pose and comes to rest: every servo holds 0, damaged
// ones included (the robot is placed by hand). Returns the engine's alarm, if any.
template <ActionPhysics P>
const char* settle_at_rest(P& physics, const BodyPlan& plan, const ActionSchedule& schedule) {
  const ServoSpec& servo = plan.servo;
  const int steps = static_cast<int>(std::lround(schedule.settle_time / physics.timestep()));
  for (int s = 0; s < steps; ++s) {
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!plan.legs[leg].present) continue;
      for (int j = 0; j < kJointsPerLeg; ++j) {
        const int i = leg * kJointsPerLeg + j;
        physics.drive(i, servo_velocity(servo, 0.0, physics.joint_angle(i)), servo.max_torque);
      }
    }
    physics.step();
  }
  return physics.failure();
}

namespace detail {
// The servo commands of one step of a one-leg action: the action's leg goes to `targets`,
// every other present leg holds 0; unpowered joints give no torque, blocked ones hold `hold`.
template <ActionPhysics P>
void drive_action_step(P& physics, const BodyPlan& plan, const JointTargets& targets,
                       const JointTargets& hold, double blocked_torque) {
  const ServoSpec& servo = plan.servo;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!plan.legs[leg].present) continue;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int i = leg * kJointsPerLeg + j;
      const double q = physics.joint_angle(i);
      switch (plan.legs[leg].joints[j].condition) {
        case JointCondition::working:
          physics.drive(i, servo_velocity(servo, targets[i], q), servo.max_torque);
          break;
        case JointCondition::unpowered:
          physics.drive(i, 0.0, 0.0);
          break;
        case JointCondition::blocked:
          physics.drive(i, servo_velocity(servo, hold[i], q), blocked_torque);
          break;
      }
    }
  }
}
}  // namespace detail

// From a settled robot: the action's leg goes to its targets, every other servo holds 0, with
// the damage applied. After move_time, the reading is taken as soon as the body centre has
// been still (below rest_speed) for a whole read window, or at max_action_time. Empty when
// the simulation failed.
template <ActionPhysics P>
std::optional<AccelerometerTrace> perform_one_leg_action(P& physics, const BodyPlan& plan,
                                                         const OneLegAction& action,
                                                         const ActionSchedule& schedule) {
  const ServoSpec& servo = plan.servo;
  const double dt = physics.timestep();
  const int min_steps = static_cast<int>(std::lround(schedule.move_time / dt));
  const int max_steps =
      std::max(min_steps, static_cast<int>(std::lround(schedule.max_action_time / dt)));
  const int per_sample = std::max(1, static_cast<int>(std::lround(schedule.sample_period / dt)));
  const std::size_t window =
      std::max(1, static_cast<int>(std::lround(schedule.read_window / (per_sample * dt))));
  JointTargets targets{}, hold{};
  for (int j = 0; j < kJointsPerLeg; ++j)
    targets[action.leg * kJointsPerLeg + j] =
        std::clamp(action.targets[j], -servo.joint_limit, servo.joint_limit);
  for (int i = 0; i < kJoints; ++i)
    if (plan.legs[i / kJointsPerLeg].present) hold[i] = physics.joint_angle(i);

  AccelerometerTrace trace;
  std::size_t still = 0;  // consecutive samples, up to the last, taken with the body still
  BodyKinematics sample_start = physics.body_kinematics();
  for (int s = 1; s <= max_steps; ++s) {
    detail::drive_action_step(physics, plan, targets, hold, schedule.blocked_torque);
    physics.step();
    if (physics.failure()) return std::nullopt;
    if (s % per_sample != 0) continue;
    const BodyKinematics now = physics.body_kinematics();
    const double span = per_sample * dt;
    const Vec3 a{(now.velocity.x - sample_start.velocity.x) / span,
                 (now.velocity.y - sample_start.velocity.y) / span,
                 (now.velocity.z - sample_start.velocity.z) / span};
    const Vec3 f = detail::specific_force_in_body(now, a);
    if (!std::isfinite(f.x + f.y + f.z)) return std::nullopt;
    trace.samples.push_back(f);
    still = std::hypot(now.velocity.x, now.velocity.y, now.velocity.z) < schedule.rest_speed
                ? still + 1
                : 0;
    sample_start = now;
    trace.action_time = s * dt;
    if (s >= min_steps && still >= window) break;
  }
  if (trace.samples.size() > window)
    trace.samples.erase(trace.samples.begin(), trace.samples.end() - window);
  return trace;
}

}  // namespace tres::hexapod
