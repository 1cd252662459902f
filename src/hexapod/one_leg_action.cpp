#include "hexapod/one_leg_action.hpp"

#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::hexapod {

OneLegAction one_leg_action(int id) {
  if (id < 0 || id >= kActions)
    throw core::InputError(
        fmt::format("action {} does not exist: actions are 0 to {}", id, kActions - 1));
  constexpr double pi = std::numbers::pi;
  const int position = (id % kActionsPerLeg) / 3;  // (1) or (2)
  const int posture = id % 3;                      // (a), (b), (c)
  const double yaw = position == 0 ? -pi / 6 : pi / 6;
  static constexpr std::array<std::array<double, 2>, 3> kPitch = {{
      {pi / 6, -pi / 6},     // (a) femur up, tibia vertical
      {-pi / 6, pi / 6},     // (b) femur down, tibia vertical
      {pi / 6, -2 * pi / 3}  // (c) femur up, tibia folded (clamped to the joint limit)
  }};
  return {id / kActionsPerLeg, {yaw, kPitch[posture][0], kPitch[posture][1]}};
}

std::optional<int> one_leg_action_id(int leg, std::span<const double> targets) {
  if (leg < 0 || leg >= kLegs) return std::nullopt;
  for (int id = leg * kActionsPerLeg; id < (leg + 1) * kActionsPerLeg; ++id) {
    const auto& t = one_leg_action(id).targets;
    if (std::equal(t.begin(), t.end(), targets.begin(), targets.end())) return id;
  }
  return std::nullopt;
}

std::string action_name(int id) {
  const OneLegAction a = one_leg_action(id);
  return fmt::format("leg {}, ({},{})", a.leg, (id % kActionsPerLeg) / 3 + 1,
                     static_cast<char>('a' + id % 3));
}

BodyOrientation orientation_from_specific_force(const Vec3& f) {
  return {std::atan2(f.y, f.z), std::atan2(-f.x, std::hypot(f.y, f.z))};
}

BodyOrientation ideal_reading(const AccelerometerTrace& trace) {
  Vec3 mean;
  for (const Vec3& s : trace.samples) {
    mean.x += s.x;
    mean.y += s.y;
    mean.z += s.z;
  }
  return orientation_from_specific_force(mean);  // the scale does not change the angles
}

}  // namespace tres::hexapod
