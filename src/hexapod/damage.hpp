#pragma once
// Damage to the robot (SPEC section 4). Applies to the robot only, never to the self-model.
//
// Text syntax: items joined by '+', each one of
//   A..G                      a named case of the paper (A is no damage)
//   none
//   lose:LEG                  the leg is gone
//   shorten:LEG.SEGMENT:F     coxa|femur|tibia scaled by F, kMinShortenFactor <= F < 1
//   unpower:LEG[.JOINT]       the leg's motors (or one, j0|j1|j2) give no torque
//   block:LEG[.JOINT]         held where it was at the start of the trial
// e.g. "lose:1+lose:5", "C+unpower:3.j2", "block:1+block:4".
#include <array>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "hexapod/description.hpp"

namespace tres::hexapod {

// The shortest a segment may be made: 0.05, with a margin of 100 over what was measured
// (bench/shorten_bound.cpp, three controllers per case: each segment of legs 0 and 3 at
// factors 1e-9 to 0.2, and of every leg at 0.05, 0.06, 0.08, 0.12 and 0.3). ODE aborts on a
// failed assertion (exit 134) with a femur at 2e-4 and below, and a tibia at 1e-9 and 2e-4 but
// not between (leg 3): failures are erratic that close to zero. MuJoCo's model does not
// compile at 1e-9 (an error, not a crash). Both ran every case from 5e-4 up. A segment
// shorter than 5% is a lost leg in all but name anyway.
inline constexpr double kMinShortenFactor = 0.05;

enum class JointCondition { working, unpowered, blocked };

struct LegDamage {
  bool lost = false;
  std::array<double, kSegmentsPerLeg> segment_scale{1.0, 1.0, 1.0};
  std::array<JointCondition, kJointsPerLeg> joints{};
  bool operator==(const LegDamage&) const = default;
};

struct Damage {
  std::array<LegDamage, kLegs> legs{};
  bool operator==(const Damage&) const = default;
  bool none() const { return *this == Damage{}; }
};

// Parses the text syntax above, or a path to a JSON file (ending in .json).
// Throws core::InputError saying what is wrong and what is allowed.
Damage parse_damage(const std::string& text);

// The named case 'A'..'G'; throws core::InputError for any other letter.
Damage named_damage(char name);
inline constexpr const char* kNamedCases = "ABCDEFG";

// Canonical text form, parseable by parse_damage ("none" when undamaged).
std::string to_string(const Damage& damage);

// JSON form: {"items": [{"type": "lose", "leg": 1}, {"type": "shorten", "leg": 0,
// "segment": "tibia", "factor": 0.5}, {"type": "unpower", "leg": 4, "joint": "j1"}, ...]};
// "joint" is optional for unpower and block.
Damage damage_from_json(const nlohmann::json& json);
nlohmann::json to_json(const Damage& damage);

}  // namespace tres::hexapod
