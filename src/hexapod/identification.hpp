#pragma once
// Whether self-modeling's chosen model has the robot's damage right: scored by the harness
// (tres identify), which knows the damage; the algorithm never sees it. A damaged leg is right
// when the model has it as the robot does: gone for a lost leg, present with the same motors
// off for an unpowered one (other damage is not scored). The model is right as a whole when,
// besides, every undamaged leg is there with its motors on.
#include <array>

#include "hexapod/candidate_model.hpp"
#include "hexapod/damage.hpp"

namespace tres::hexapod {

struct LegScore {
  bool damaged = false;  // in the robot
  bool scored = false;   // undamaged, lost, or unpowered only
  bool right = false;    // the model has it as the robot does (when scored)
};
LegScore score_leg(const LegDamage& truth, const LegModel& model);

struct ModelScore {
  std::array<LegScore, kLegs> legs;
  bool any_damaged_leg_scored = false;
  bool damaged_legs_right = false;  // every damaged leg scored and right
  bool whole_model_right = false;   // every leg scored and right
};
ModelScore score_model(const Damage& truth, const CandidateParameters& model);

}  // namespace tres::hexapod
