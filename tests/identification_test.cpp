// Scoring self-modeling's chosen model against the robot's damage (hexapod/identification.hpp):
// the harness's tres identify.
#include <gtest/gtest.h>

#include "hexapod/candidate_model.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/identification.hpp"

namespace tres::hexapod {
namespace {

TEST(Identification, ALostLegIsRightWhenTheModelHasItGone) {
  const Damage truth = parse_damage("lose:2");
  CandidateParameters model;
  model.legs[2].femur = 0;
  const ModelScore right = score_model(truth, model);
  EXPECT_TRUE(right.any_damaged_leg_scored);
  EXPECT_TRUE(right.damaged_legs_right);
  EXPECT_TRUE(right.whole_model_right);

  CandidateParameters shortened = model;  // the damaged leg right, an undamaged tibia short
  shortened.legs[0].tibia = 0;
  const ModelScore partly = score_model(truth, shortened);
  EXPECT_TRUE(partly.damaged_legs_right);
  EXPECT_FALSE(partly.whole_model_right);

  const ModelScore wrong = score_model(truth, CandidateParameters{});  // the undamaged robot
  EXPECT_FALSE(wrong.damaged_legs_right);
  EXPECT_FALSE(wrong.whole_model_right);
}

TEST(Identification, AnUnpoweredLegIsRightWithExactlyItsMotorsOff) {
  const Damage truth = parse_damage("unpower:4.j1");
  CandidateParameters model;
  model.legs[4].motor_works = {true, false, true};
  EXPECT_TRUE(score_model(truth, model).whole_model_right);
  model.legs[4].motor_works = {false, false, false};  // too many off
  EXPECT_FALSE(score_model(truth, model).damaged_legs_right);
  model.legs[4] = LegModel{};
  model.legs[4].femur = 0;  // gone, not unpowered
  EXPECT_FALSE(score_model(truth, model).damaged_legs_right);
}

TEST(Identification, OtherDamageIsNotScored) {
  const ModelScore s = score_model(parse_damage("block:1+shorten:0.tibia:0.5"), {});
  EXPECT_FALSE(s.any_damaged_leg_scored);
  EXPECT_TRUE(s.legs[0].damaged && !s.legs[0].scored);
  EXPECT_FALSE(s.whole_model_right);
}

}  // namespace
}  // namespace tres::hexapod
