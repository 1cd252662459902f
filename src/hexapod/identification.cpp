#include "hexapod/identification.hpp"

#include <algorithm>

namespace tres::hexapod {

LegScore score_leg(const LegDamage& truth, const LegModel& model) {
  LegScore s;
  s.damaged = !(truth == LegDamage{});
  const bool unpowered_only =
      !truth.lost && truth.segment_scale == LegDamage{}.segment_scale &&
      std::ranges::find(truth.joints, JointCondition::blocked) == truth.joints.end();
  if (!s.damaged) {
    s.scored = true;
    s.right = model.tibia_present() && std::ranges::count(model.motor_works, true) == kJointsPerLeg;
  } else if (truth.lost) {
    s.scored = true;
    s.right = !model.femur_present();
  } else if (unpowered_only) {
    s.scored = true;
    s.right = model.tibia_present();
    for (int j = 0; j < kJointsPerLeg; ++j)
      s.right = s.right && model.motor_works[j] == (truth.joints[j] == JointCondition::working);
  }
  return s;
}

ModelScore score_model(const Damage& truth, const CandidateParameters& model) {
  ModelScore m;
  m.damaged_legs_right = m.whole_model_right = true;
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegScore s = m.legs[leg] = score_leg(truth.legs[leg], model.legs[leg]);
    if (s.damaged) {
      m.any_damaged_leg_scored = m.any_damaged_leg_scored || s.scored;
      m.damaged_legs_right = m.damaged_legs_right && s.scored && s.right;
    }
    m.whole_model_right = m.whole_model_right && s.scored && s.right;
  }
  return m;
}

}  // namespace tres::hexapod
