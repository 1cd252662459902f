#pragma once
// The robot as both physics builders need it: the description with a damage applied, in
// the body frame at the rest pose (all joint angles 0). One place computes it, so the two
// engines cannot disagree on geometry.
#include <array>

#include "hexapod/damage.hpp"
#include "hexapod/description.hpp"

namespace tres::hexapod {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

struct SegmentPlan {
  Vec3 from, to;  // axis end points (joint to joint, or joint to foot for the tibia)
  double radius = 0, mass = 0;
};

struct JointPlan {
  Vec3 anchor, axis;
  JointCondition condition = JointCondition::working;
};

struct LegPlan {
  bool present = true;
  std::array<SegmentPlan, kSegmentsPerLeg> segments;  // coxa, femur, tibia
  std::array<JointPlan, kJointsPerLeg> joints;        // j0, j1, j2
};

struct BodyPlan {
  Box body;
  std::array<LegPlan, kLegs> legs;
  ServoSpec servo;
  double ground_friction = 0;
  // Height of the body centre at which the lowest foot of the rest pose just touches the floor.
  double standing_height = 0;
};

BodyPlan plan_body(const RobotDescription& robot, const Damage& damage);

}  // namespace tres::hexapod
