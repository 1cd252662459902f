#pragma once
// The one description of the paper's hexapod (SPEC section 2). Both physics builders read it;
// no number describing the robot is written anywhere else.
#include <array>
#include <numbers>

namespace tres::hexapod {

inline constexpr int kLegs = 6;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kJoints = kLegs * kJointsPerLeg;
inline constexpr int kSegmentsPerLeg = 3;

// Leg numbering is the paper's: 0 front-right, 1 middle-right, 2 rear-right, 3 rear-left,
// 4 middle-left, 5 front-left.
enum class Segment { coxa = 0, femur = 1, tibia = 2 };
// j0 turns the leg about the vertical axis; j1 and j2 pitch it (positive j1 lifts the femur).
enum class JointId { j0 = 0, j1 = 1, j2 = 2 };

struct Box {
  double size_x, size_y, size_z, mass;
};

struct Capsule {
  double radius, length, mass;  // length between the joints at either end, caps excluded
};

struct LegMount {
  double x, y;     // hip position on the body, body frame, at the body's mid-height
  double heading;  // direction of the leg at rest, radians from +x (counter-clockwise)
};

// MX-28-like servo as the authors modelled it: a velocity loop run every physics step.
struct ServoSpec {
  double position_gain = 16.0;                // v = gain * (target - q)   [1/s]
  double max_speed = 6.28;                    // |v| bound                  [rad/s]
  double max_torque = 1.5;                    // |torque| bound             [N.m]
  double joint_limit = std::numbers::pi / 2;  // |q| bound   [rad]
};

struct RobotDescription {
  Box body;
  std::array<Capsule, kSegmentsPerLeg> segments;  // coxa, femur, tibia
  std::array<LegMount, kLegs> mounts;
  ServoSpec servo;
  double ground_friction;  // Coulomb coefficient between feet or body and the floor
};

// Geometry and masses of the authors' own simulator (m, kg; x forward, y left, z up).
inline RobotDescription paper_hexapod() {
  constexpr double pi = std::numbers::pi;
  constexpr double front = 3 * pi / 8, middle = pi / 2, rear = 5 * pi / 8;
  return RobotDescription{
      .body = {0.24, 0.20, 0.04, 1.5},
      .segments = {{{0.02, 0.06, 0.02}, {0.02, 0.085, 0.18}, {0.025, 0.145, 0.06}}},
      .mounts = {{{+0.12, -0.06, -front},
                  {0.00, -0.10, -middle},
                  {-0.12, -0.06, -rear},
                  {-0.12, +0.06, +rear},
                  {0.00, +0.10, +middle},
                  {+0.12, +0.06, +front}}},
      .servo = {},
      .ground_friction = 0.9,
  };
}

inline constexpr int joint_index(int leg, JointId joint) {
  return leg * kJointsPerLeg + static_cast<int>(joint);
}

}  // namespace tres::hexapod
