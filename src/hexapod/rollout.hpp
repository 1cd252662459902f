#pragma once
// What one 3 s trial did, in physical terms: the common output of both engines.
#include <array>
#include <cstdint>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "hexapod/controller.hpp"
#include "legged/trial_schedule.hpp"

namespace tres::hexapod {

struct PlanarPose {
  double x = 0, y = 0, yaw = 0;  // metres, metres, radians
};

// The whole robot at one instant, in generalized coordinates: enough to draw it again.
struct RobotPose {
  double time = 0;                                // trial time [s]; 0 when the trial starts
  std::array<double, 3> position{};               // body centre, world frame [m]
  std::array<double, 4> orientation{1, 0, 0, 0};  // body, world frame: unit quaternion w, x, y, z
  std::array<double, kJoints> joint_angles{};     // [rad], index joint_index(leg, j); lost legs: 0
};

// contacts[leg][step] is 1 when the leg's foot touches the floor at the end of control step
// `step` (a lost leg never does).
using ContactMatrix = std::array<std::array<std::uint8_t, kControlSteps>, kLegs>;

struct Rollout {
  PlanarPose start;  // world pose when the trial starts (after settling)
  // Pose at the end of each control step, relative to the start position (x, y) and
  // absolute in yaw.
  std::array<PlanarPose, kControlSteps> trajectory{};
  ContactMatrix contacts{};
  double x_displacement = 0;  // forward displacement of the body centre over the 3 s [m]
  double max_tilt = 0;        // largest angle between the body's up axis and vertical [rad]
  // World up in the body's axes (forward, left, up), averaged over the control steps
  // (legged/attitude.hpp).
  std::array<double, 3> mean_up{0, 0, 1};
  bool body_touched_ground = false;
  bool tipped_over = false;  // max_tilt exceeded kTippedOverTilt
  // Frames at TrialSchedule::pose_frame_rate from t = 0 to 3 s; empty unless it was asked for.
  std::vector<RobotPose> poses;
  bool fell() const { return body_touched_ground || tipped_over; }
};

inline constexpr double kTippedOverTilt = std::numbers::pi / 3;

using legged::Divergence;

using RolloutOutcome = std::variant<Rollout, Divergence>;

// Fraction of control steps in which each leg's foot touches the floor.
std::array<double, kLegs> duty_factors(const ContactMatrix& contacts);

}  // namespace tres::hexapod
