#include "mjcf_robot/damage.hpp"

#include <algorithm>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/json_input.hpp"
#include "core/parse.hpp"

namespace tres::mjcf_robot {
namespace {

using core::InputError;
using nlohmann::json;
using nlohmann::ordered_json;

struct TypeName {
  DamageType type;
  const char* text;
  const char* field;  // what the item names, in JSON
};
constexpr TypeName kTypes[] = {{DamageType::lose, "lose", "body"},
                               {DamageType::shorten, "shorten", "geom"},
                               {DamageType::unpower, "unpower", "joint"},
                               {DamageType::block, "block", "joint"}};

const TypeName& type_of(DamageType type) {
  return *std::find_if(std::begin(kTypes), std::end(kTypes),
                       [&](const TypeName& t) { return t.type == type; });
}

const std::vector<std::string>& allowed(const DamageTargets& t, DamageType type) {
  return type == DamageType::lose ? t.bodies : type == DamageType::shorten ? t.geoms : t.joints;
}

const char* what_names(DamageType type) {
  return type == DamageType::lose      ? "bodies below the root"
         : type == DamageType::shorten ? "capsule or cylinder geoms alone on their body"
                                       : "joints the oscillators drive";
}

bool among(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string listed(const std::vector<std::string>& names) {
  return names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
}

const char* lose_field(LoseBy by) {
  return by == LoseBy::body ? "body" : by == LoseBy::joint ? "joint" : "geom";
}

// A lost part by its body's name, else by a joint's, else by a geom's on it.
void check_lost(DamageItem& item, const DamageTargets& targets, const std::string& label,
                std::optional<LoseBy> by) {
  const std::pair<LoseBy, const std::vector<std::string>*> kinds[] = {
      {LoseBy::body, &targets.bodies},
      {LoseBy::joint, &targets.body_joints},
      {LoseBy::geom, &targets.body_geoms}};
  for (const auto& [kind, names] : kinds)
    if ((!by || *by == kind) && among(*names, item.name)) {
      item.by = kind;
      return;
    }
  throw InputError(fmt::format(
      "damage '{}': '{}' cannot be lost; name one of the bodies below the root ({}), or a joint "
      "or a geom on one, which loses the body it is on (joints: {}; geoms: {})",
      label, item.name, listed(targets.bodies), listed(targets.body_joints),
      listed(targets.body_geoms)));
}

void check_item(const DamageItem& item, const DamageTargets& targets, const std::string& label) {
  if (item.type == DamageType::lose) return;  // check_lost
  const std::vector<std::string>& names = allowed(targets, item.type);
  if (std::find(names.begin(), names.end(), item.name) == names.end())
    throw InputError(fmt::format(
        "damage '{}': '{}' cannot be damaged this way; the {} are: {}", label, item.name,
        what_names(item.type), names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
  if (item.type == DamageType::shorten && !(item.factor >= kMinShortenFactor && item.factor < 1))
    throw InputError(fmt::format("damage '{}': factor {} is not allowed; {} <= FACTOR < 1", label,
                                 item.factor, kMinShortenFactor));
}

void check_whole(const Damage& damage, const std::string& label) {
  std::set<std::pair<int, std::string>> seen;
  for (const DamageItem& item : damage.items) {
    const int kind = item.type == DamageType::block ? static_cast<int>(DamageType::unpower)
                                                    : static_cast<int>(item.type);
    if (!seen.insert({kind, item.name}).second)
      throw InputError(fmt::format("damage '{}': '{}' is damaged twice", label, item.name));
  }
}

const std::string& syntax_help() {
  static const std::string help = fmt::format(
      "allowed: a damage case of the description, none, lose:BODY, shorten:GEOM:FACTOR ({} <= "
      "FACTOR < 1), unpower:JOINT, block:JOINT, joined by '+', or FILE.json",
      kMinShortenFactor);
  return help;
}

DamageItem parse_item(const std::string& item, const DamageTargets& targets) {
  const std::size_t colon = item.find(':');
  const std::string type = item.substr(0, colon);
  const auto* found = std::find_if(std::begin(kTypes), std::end(kTypes),
                                   [&](const TypeName& t) { return type == t.text; });
  if (colon == std::string::npos || found == std::end(kTypes))
    throw InputError(fmt::format("damage '{}' is not understood; {}", item, syntax_help()));
  DamageItem d{found->type, item.substr(colon + 1), 1.0};
  if (d.type == DamageType::shorten) {
    const std::size_t last = d.name.rfind(':');
    if (last == std::string::npos)
      throw InputError(fmt::format("damage '{}': give shorten:GEOM:FACTOR", item));
    const std::optional<double> factor = core::parse_number(d.name.substr(last + 1));
    if (!factor)
      throw InputError(fmt::format("damage '{}': factor '{}' is not a decimal number", item,
                                   d.name.substr(last + 1)));
    d.factor = *factor;
    d.name = d.name.substr(0, last);
  }
  if (d.type == DamageType::lose) check_lost(d, targets, item, std::nullopt);
  check_item(d, targets, item);
  return d;
}

}  // namespace

Damage parse_damage(const std::string& text, const Description& robot,
                    const DamageTargets& targets) {
  if (text.ends_with(".json"))
    return damage_from_json(core::read_json_file(text, "damage file"), targets);
  if (text.empty()) throw InputError(fmt::format("damage is empty; {}", syntax_help()));
  Damage damage;
  std::size_t start = 0;
  while (true) {
    const std::size_t plus = text.find('+', start);
    const std::string item = text.substr(start, plus == std::string::npos ? plus : plus - start);
    const auto named = std::find_if(robot.damage_cases.begin(), robot.damage_cases.end(),
                                    [&](const NamedDamage& c) { return c.name == item; });
    if (item == "none") {
    } else if (named != robot.damage_cases.end()) {
      const Damage inner = parse_damage(named->damage, Description{}, targets);
      damage.items.insert(damage.items.end(), inner.items.begin(), inner.items.end());
    } else {
      damage.items.push_back(parse_item(item, targets));
    }
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  check_whole(damage, text);
  return damage;
}

Damage damage_from_json(const json& j, const DamageTargets& targets) {
  const std::string what = "the damage";
  if (!j.is_object() || !j.contains("items") || !j["items"].is_array())
    throw InputError(
        "a damage in JSON is {\"items\": [{\"type\": \"lose\", \"body\": B}, {\"type\": "
        "\"shorten\", \"geom\": G, \"factor\": F}, {\"type\": \"unpower\" or \"block\", "
        "\"joint\": J}, ...]}");
  Damage damage;
  for (std::size_t i = 0; i < j["items"].size(); ++i) {
    const json& node = j["items"][i];
    const core::FieldReader r(node, what, fmt::format("items[{}].", i));
    const std::string type = r.get<std::string>("type");
    const auto* found = std::find_if(std::begin(kTypes), std::end(kTypes),
                                     [&](const TypeName& t) { return type == t.text; });
    if (found == std::end(kTypes))
      throw InputError(fmt::format(
          "the damage: items[{}].type '{}' is not a damage; use lose, shorten, unpower or block", i,
          type));
    DamageItem item{found->type, "", 1.0};
    if (item.type == DamageType::lose) {
      std::optional<LoseBy> by;
      for (LoseBy kind : {LoseBy::body, LoseBy::joint, LoseBy::geom})
        if (node.contains(lose_field(kind))) by = kind;
      item.name = r.get<std::string>(lose_field(by.value_or(LoseBy::body)));
      check_lost(item, targets, node.dump(), by.value_or(LoseBy::body));
    } else {
      item.name = r.get<std::string>(found->field);
    }
    if (item.type == DamageType::shorten) item.factor = r.get<double>("factor");
    check_item(item, targets, node.dump());
    damage.items.push_back(item);
  }
  check_whole(damage, j.dump());
  return damage;
}

std::string to_string(const Damage& damage) {
  if (damage.items.empty()) return "none";
  std::string text;
  for (const DamageItem& item : damage.items) {
    if (!text.empty()) text += '+';
    text += fmt::format("{}:{}", type_of(item.type).text, item.name);
    if (item.type == DamageType::shorten) text += fmt::format(":{}", item.factor);
  }
  return text;
}

ordered_json to_json(const Damage& damage) {
  ordered_json items = ordered_json::array();
  for (const DamageItem& item : damage.items) {
    const char* field =
        item.type == DamageType::lose ? lose_field(item.by) : type_of(item.type).field;
    ordered_json j = {{"type", type_of(item.type).text}, {field, item.name}};
    if (item.type == DamageType::shorten) j["factor"] = item.factor;
    items.push_back(j);
  }
  return {{"items", items}};
}

}  // namespace tres::mjcf_robot
