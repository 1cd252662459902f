#include "hexapod/damage.hpp"

#include <cmath>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/json_input.hpp"
#include "core/parse.hpp"

namespace tres::hexapod {
namespace {

using core::InputError;

constexpr std::array<const char*, kSegmentsPerLeg> kSegmentNames = {"coxa", "femur", "tibia"};
constexpr std::array<const char*, kJointsPerLeg> kJointNames = {"j0", "j1", "j2"};
// What the text syntax allows, for messages; the bound of FACTOR from kMinShortenFactor.
const std::string& syntax_help() {
  static const std::string help = fmt::format(
      "allowed: A..G, none, lose:LEG, shorten:LEG.coxa|femur|tibia:FACTOR ({} <= FACTOR < 1), "
      "unpower:LEG[.j0|j1|j2], block:LEG[.j0|j1|j2], joined by '+'; LEG is 0..5",
      kMinShortenFactor);
  return help;
}

// One damage item in a neutral form, shared by the text and JSON readers.
struct Item {
  std::string type;
  int leg = -1;
  std::optional<int> index;  // segment (shorten) or joint (unpower, block)
  double factor = 1.0;
};

int parse_leg(const std::string& text, const std::string& item) {
  if (text.size() == 1 && text[0] >= '0' && text[0] <= '5') return text[0] - '0';
  throw InputError(
      fmt::format("damage '{}': leg '{}' does not exist; legs are 0..5 "
                  "(0 front-right, 1 middle-right, 2 rear-right, 3 rear-left, "
                  "4 middle-left, 5 front-left)",
                  item, text));
}

template <std::size_t N>
int find_name(const std::array<const char*, N>& names, const std::string& text,
              const std::string& item, const char* what) {
  for (std::size_t i = 0; i < N; ++i)
    if (text == names[i]) return static_cast<int>(i);
  throw InputError(fmt::format("damage '{}': unknown {} '{}'; {}s are {}", item, what, text, what,
                               fmt::join(names, ", ")));
}

void check_leg(int leg, const std::string& item) {
  if (leg < 0 || leg >= kLegs)
    throw InputError(fmt::format("damage '{}': leg {} does not exist; legs are 0..5", item, leg));
}

void apply(const Item& item, const std::string& label, Damage& damage) {
  check_leg(item.leg, label);
  LegDamage& leg = damage.legs[item.leg];
  auto refuse_if_lost = [&] {
    if (leg.lost)
      throw InputError(
          fmt::format("damage '{}': leg {} is already lost; a lost leg cannot also "
                      "be shortened, unpowered or blocked",
                      label, item.leg));
  };
  if (item.type == "lose") {
    if (leg.lost)
      throw InputError(fmt::format("damage '{}': leg {} is lost twice", label, item.leg));
    if (leg != LegDamage{})
      throw InputError(
          fmt::format("damage '{}': leg {} has other damage; a lost leg cannot also "
                      "be shortened, unpowered or blocked",
                      label, item.leg));
    leg.lost = true;
  } else if (item.type == "shorten") {
    refuse_if_lost();
    if (!item.index)
      throw InputError(fmt::format("damage '{}': name the segment; {}", label, syntax_help()));
    if (!std::isfinite(item.factor) || item.factor < kMinShortenFactor || item.factor >= 1.0)
      throw InputError(
          fmt::format("damage '{}': factor {} is not allowed; a segment is shortened by a "
                      "factor from {} (shorter segments make the simulation fail) to less than "
                      "1 (use lose:LEG to remove a leg)",
                      label, item.factor, kMinShortenFactor));
    double& scale = leg.segment_scale[*item.index];
    if (scale != 1.0)
      throw InputError(fmt::format("damage '{}': that segment is shortened twice", label));
    scale = item.factor;
  } else if (item.type == "unpower" || item.type == "block") {
    refuse_if_lost();
    const JointCondition condition =
        item.type == "block" ? JointCondition::blocked : JointCondition::unpowered;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      if (item.index && *item.index != j) continue;
      if (leg.joints[j] != JointCondition::working)
        throw InputError(
            fmt::format("damage '{}': joint {}.{} is already {}; a joint is either "
                        "unpowered or blocked, once",
                        label, item.leg, kJointNames[j],
                        leg.joints[j] == JointCondition::blocked ? "blocked" : "unpowered"));
      leg.joints[j] = condition;
    }
  } else {
    throw InputError(
        fmt::format("damage '{}': unknown damage '{}'; {}", label, item.type, syntax_help()));
  }
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

double parse_factor(const std::string& text, const std::string& label) {
  const std::optional<double> value = core::parse_number(text);
  if (!value)
    throw InputError(fmt::format("damage '{}': factor '{}' is not a number", label, text));
  return *value;
}

// "KIND:LEG[.PART][:FACTOR]" to an Item.
Item parse_item(const std::string& text) {
  const std::vector<std::string> fields = split(text, ':');
  Item item;
  item.type = fields[0];
  const bool shorten = item.type == "shorten";
  const std::size_t expected = shorten ? 3 : 2;
  if (item.type != "lose" && !shorten && item.type != "unpower" && item.type != "block")
    throw InputError(
        fmt::format("damage '{}': unknown damage '{}'; {}", text, item.type, syntax_help()));
  if (fields.size() != expected)
    throw InputError(fmt::format("damage '{}' is malformed; {}", text, syntax_help()));
  const std::vector<std::string> where = split(fields[1], '.');
  if (where.size() > 2 || (item.type == "lose" && where.size() != 1) ||
      (shorten && where.size() != 2))
    throw InputError(fmt::format("damage '{}' is malformed; {}", text, syntax_help()));
  item.leg = parse_leg(where[0], text);
  if (where.size() == 2)
    item.index = shorten ? find_name(kSegmentNames, where[1], text, "segment")
                         : find_name(kJointNames, where[1], text, "joint");
  if (shorten) item.factor = parse_factor(fields[2], text);
  return item;
}

void merge_named(char name, const std::string& label, Damage& damage);

// A JSON damage item as messages show it: short, and encodable whatever it holds.
std::string label_of(const nlohmann::json& entry) {
  std::string text = entry.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 200) text = text.substr(0, 200) + "...";
  return text;
}

Damage parse_text(const std::string& text) {
  if (text.empty()) throw InputError("damage is empty; " + syntax_help());
  Damage damage;
  for (const std::string& part : split(text, '+')) {
    if (part.empty())
      throw InputError(fmt::format("damage '{}' has an empty item; {}", text, syntax_help()));
    if (part == "none") continue;
    if (part.size() == 1 && std::isalpha(static_cast<unsigned char>(part[0]))) {
      merge_named(part[0], part, damage);
      continue;
    }
    apply(parse_item(part), part, damage);
  }
  return damage;
}

std::vector<Item> named_items(char name) {
  switch (name) {
    case 'A':
      return {};
    case 'B':
      return {{"unpower", 4, std::nullopt, 1.0}};
    case 'C':
      return {{"shorten", 0, static_cast<int>(Segment::tibia), 0.5}};
    case 'D':
      return {{"lose", 2, std::nullopt, 1.0}};
    case 'E':
      return {{"lose", 1, std::nullopt, 1.0}};
    case 'F':
      return {{"lose", 1, std::nullopt, 1.0}, {"lose", 5, std::nullopt, 1.0}};
    case 'G':
      return {{"block", 1, std::nullopt, 1.0}, {"block", 4, std::nullopt, 1.0}};
  }
  throw InputError(
      fmt::format("unknown damage case '{}'; the named cases are A..G "
                  "(A none, B leg 4 unpowered, C leg 0 tibia halved, D leg 2 lost, "
                  "E leg 1 lost, F legs 1 and 5 lost, G legs 1 and 4 blocked)",
                  name));
}

void merge_named(char name, const std::string& label, Damage& damage) {
  for (const Item& item : named_items(name)) apply(item, label, damage);
}

}  // namespace

Damage named_damage(char name) {
  Damage damage;
  merge_named(name, std::string(1, name), damage);
  return damage;
}

Damage parse_damage(const std::string& text) {
  if (text.ends_with(".json")) return damage_from_json(core::read_json_file(text, "damage file"));
  return parse_text(text);
}

std::string to_string(const Damage& damage) {
  std::vector<std::string> items;
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegDamage& d = damage.legs[leg];
    if (d.lost) items.push_back(fmt::format("lose:{}", leg));
    for (int s = 0; s < kSegmentsPerLeg; ++s)
      if (d.segment_scale[s] != 1.0)
        items.push_back(fmt::format("shorten:{}.{}:{}", leg, kSegmentNames[s], d.segment_scale[s]));
    for (const auto condition : {JointCondition::unpowered, JointCondition::blocked}) {
      const char* verb = condition == JointCondition::blocked ? "block" : "unpower";
      int count = 0;
      for (int j = 0; j < kJointsPerLeg; ++j) count += d.joints[j] == condition;
      if (count == kJointsPerLeg) {
        items.push_back(fmt::format("{}:{}", verb, leg));
        continue;
      }
      for (int j = 0; j < kJointsPerLeg; ++j)
        if (d.joints[j] == condition)
          items.push_back(fmt::format("{}:{}.{}", verb, leg, kJointNames[j]));
    }
  }
  return items.empty() ? "none" : fmt::format("{}", fmt::join(items, "+"));
}

Damage damage_from_json(const nlohmann::json& json) {
  if (!json.is_object() || !json.contains("items") || !json["items"].is_array())
    throw InputError(
        "damage JSON must be an object with an array \"items\", e.g. "
        "{\"items\": [{\"type\": \"lose\", \"leg\": 1}]}");
  Damage damage;
  for (const nlohmann::json& entry : json["items"]) {
    const std::string label = label_of(entry);
    if (!entry.is_object() || !entry.contains("type") || !entry["type"].is_string() ||
        !entry.contains("leg") || !entry["leg"].is_number_integer())
      throw InputError(
          fmt::format("damage item {} needs a string \"type\" and an integer \"leg\"", label));
    Item item;
    item.type = entry["type"].get<std::string>();
    // Checked before any cast: 4294967297 cast to int would be leg 1.
    const std::optional<int> leg = core::json_integer<int>(entry["leg"]);
    if (!leg || *leg < 0 || *leg >= kLegs)
      throw InputError(fmt::format("damage item {}: leg {} does not exist; legs are 0..5", label,
                                   entry["leg"].dump()));
    item.leg = *leg;
    if (item.type == "shorten") {
      if (!entry.contains("segment") || !entry["segment"].is_string() ||
          !entry.contains("factor") || !entry["factor"].is_number())
        throw InputError(
            fmt::format("damage item {} needs \"segment\" (coxa|femur|tibia) and a "
                        "numeric \"factor\"",
                        label));
      item.index = find_name(kSegmentNames, entry["segment"].get<std::string>(), label, "segment");
      item.factor = entry["factor"].get<double>();
    } else if (entry.contains("joint")) {
      if (!entry["joint"].is_string())
        throw InputError(fmt::format("damage item {}: \"joint\" is one of j0, j1, j2", label));
      item.index = find_name(kJointNames, entry["joint"].get<std::string>(), label, "joint");
    }
    apply(item, label, damage);
  }
  return damage;
}

nlohmann::json to_json(const Damage& damage) {
  nlohmann::json items = nlohmann::json::array();
  for (const std::string& text : split(to_string(damage), '+')) {
    if (text == "none") continue;
    const Item item = parse_item(text);
    nlohmann::json entry = {{"type", item.type}, {"leg", item.leg}};
    if (item.type == "shorten") {
      entry["segment"] = kSegmentNames[*item.index];
      entry["factor"] = item.factor;
    } else if (item.index) {
      entry["joint"] = kJointNames[*item.index];
    }
    items.push_back(entry);
  }
  return {{"items", items}};
}

}  // namespace tres::hexapod
