#include "hexapod/body_plan.hpp"

#include <algorithm>
#include <cmath>

namespace tres::hexapod {
namespace {

Vec3 along(const Vec3& p, const Vec3& d, double length) {
  return {p.x + d.x * length, p.y + d.y * length, p.z + d.z * length};
}

LegPlan plan_leg(const RobotDescription& robot, const LegMount& mount, const LegDamage& damage) {
  LegPlan leg;
  leg.present = !damage.lost;
  const Vec3 out{std::cos(mount.heading), std::sin(mount.heading), 0};
  const Vec3 down{0, 0, -1};
  // Pitch axis d x z: a positive angle raises the far end of a segment that points outward.
  const Vec3 pitch_axis{out.y, -out.x, 0};
  const std::array<Vec3, kSegmentsPerLeg> directions = {out, out, down};

  Vec3 joint{mount.x, mount.y, 0};
  for (int s = 0; s < kSegmentsPerLeg; ++s) {
    const Capsule& capsule = robot.segments[s];
    const double scale = damage.segment_scale[s];
    const Vec3 end = along(joint, directions[s], capsule.length * scale);
    leg.segments[s] = {joint, end, capsule.radius, capsule.mass * scale};
    leg.joints[s] = {joint, s == 0 ? Vec3{0, 0, 1} : pitch_axis, damage.joints[s]};
    joint = end;
  }
  return leg;
}

}  // namespace

BodyPlan plan_body(const RobotDescription& robot, const Damage& damage) {
  BodyPlan plan;
  plan.body = robot.body;
  plan.servo = robot.servo;
  plan.ground_friction = robot.ground_friction;
  double lowest = -robot.body.size_z / 2;  // the body's own underside
  for (int leg = 0; leg < kLegs; ++leg) {
    plan.legs[leg] = plan_leg(robot, robot.mounts[leg], damage.legs[leg]);
    if (!plan.legs[leg].present) continue;
    for (const SegmentPlan& s : plan.legs[leg].segments)
      lowest = std::min({lowest, s.from.z - s.radius, s.to.z - s.radius});
  }
  plan.standing_height = -lowest;
  return plan;
}

}  // namespace tres::hexapod
