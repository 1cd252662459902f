#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "hexapod/damage.hpp"

namespace tres::hexapod {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_damage(text);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Damage, NamedCasesAreThePapers) {
  EXPECT_TRUE(named_damage('A').none());
  EXPECT_EQ(named_damage('B').legs[4].joints,
            (std::array{JointCondition::unpowered, JointCondition::unpowered,
                        JointCondition::unpowered}));
  EXPECT_DOUBLE_EQ(named_damage('C').legs[0].segment_scale[2], 0.5);
  EXPECT_TRUE(named_damage('D').legs[2].lost);
  EXPECT_TRUE(named_damage('E').legs[1].lost);
  EXPECT_TRUE(named_damage('F').legs[1].lost && named_damage('F').legs[5].lost);
  EXPECT_EQ(named_damage('G').legs[1].joints[0], JointCondition::blocked);
  EXPECT_EQ(named_damage('G').legs[4].joints[2], JointCondition::blocked);
  EXPECT_EQ(to_string(named_damage('F')), "lose:1+lose:5");
}

TEST(Damage, CombinationsRoundTripThroughTextAndJson) {
  const Damage d = parse_damage("C+unpower:3.j2+block:5.j0+lose:2+shorten:4.femur:0.75");
  EXPECT_EQ(d.legs[3].joints[2], JointCondition::unpowered);
  EXPECT_EQ(d.legs[3].joints[1], JointCondition::working);
  EXPECT_EQ(d.legs[5].joints[0], JointCondition::blocked);
  EXPECT_DOUBLE_EQ(d.legs[4].segment_scale[1], 0.75);
  EXPECT_EQ(parse_damage(to_string(d)), d);
  EXPECT_EQ(damage_from_json(to_json(d)), d);
  EXPECT_TRUE(parse_damage("none").none());
}

TEST(Damage, RefusesBadInputWithAReason) {
  EXPECT_NE(error_of("lose:7").find("legs are 0..5"), std::string::npos);
  EXPECT_NE(error_of("shorten:0.tibia:-1").find("factor from 0.05"), std::string::npos);
  EXPECT_NE(error_of("lose:1+block:1").find("already lost"), std::string::npos);
  EXPECT_NE(error_of("block:1+lose:1").find("cannot also"), std::string::npos);
  EXPECT_NE(error_of("explode:1").find("unknown damage"), std::string::npos);
  EXPECT_NE(error_of("H").find("named cases are A..G"), std::string::npos);
  EXPECT_NE(error_of("unpower:1.j4").find("joints are j0, j1, j2"), std::string::npos);
  EXPECT_NE(error_of("shorten:0.wing:0.5").find("unknown segment"), std::string::npos);
  EXPECT_NE(error_of("unpower:2+block:2.j1").find("already unpowered"), std::string::npos);
  EXPECT_NE(error_of("lose:1+").find("empty item"), std::string::npos);
  EXPECT_NE(error_of("shorten:0.tibia:abc").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("missing.json").find("cannot open"), std::string::npos);
  EXPECT_THROW(damage_from_json(nlohmann::json::parse(R"({"items":[{"type":"lose","leg":9}]})")),
               core::InputError);
  EXPECT_THROW(damage_from_json(nlohmann::json::parse(R"([1,2])")), core::InputError);
}

}  // namespace
}  // namespace tres::hexapod
