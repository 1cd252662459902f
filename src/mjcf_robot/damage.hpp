#pragma once
// Damage by name on any model: items joined by '+', each one of
//   NAME             a damage case of the description
//   none
//   lose:BODY        the body and everything that hangs on it are gone (BODY may also be a
//                    joint or a geom on that body: a model's bodies may be unnamed)
//   shorten:GEOM:F   a capsule or cylinder geom (its body's only geom) scaled by
//                    kMinShortenFactor <= F < 1 in length, its body's mass too
//   unpower:JOINT    the joint's servo gives no torque
//   block:JOINT      held where it was when the trial started
// or a JSON file {"items": [{"type": "lose", "body": B (or "joint": J, "geom": G)}, {"type":
// "shorten", "geom": G, "factor": F}, {"type": "unpower", "joint": J}, {"type": "block", "joint":
// J}]}.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mjcf_robot/description.hpp"

namespace tres::mjcf_robot {

inline constexpr double kMinShortenFactor = 0.05;  // as the hexapod's (src/hexapod/damage.hpp)

enum class DamageType { lose, shorten, unpower, block };

// What a lost part's name is: its body's, or a joint's or geom's on that body.
enum class LoseBy { body, joint, geom };

struct DamageItem {
  DamageType type = DamageType::lose;
  std::string name;          // body (lose), geom (shorten) or joint (unpower, block)
  double factor = 1.0;       // shorten
  LoseBy by = LoseBy::body;  // lose
  bool operator==(const DamageItem&) const = default;
};

struct Damage {
  std::vector<DamageItem> items;  // in the order given
  bool operator==(const Damage&) const = default;
};

// What damage may name: the model's bodies below the root, its capsule and cylinder geoms that
// are their body's only geom, and the joints the oscillators drive.
struct DamageTargets {
  std::vector<std::string> bodies, geoms, joints;
  std::vector<std::string> body_joints, body_geoms;  // named, on the bodies below the root (lose)
};

// The text syntax above (or FILE.json); core::InputError naming the item and listing the names
// that are allowed.
Damage parse_damage(const std::string& text, const Description& robot,
                    const DamageTargets& targets);
Damage damage_from_json(const nlohmann::json& json, const DamageTargets& targets);
std::string to_string(const Damage& damage);  // "none" when undamaged
nlohmann::ordered_json to_json(const Damage& damage);

}  // namespace tres::mjcf_robot
