#include "mjcf_robot/tracking.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::mjcf_robot {
namespace {

using core::InputError;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kConditions =
    "tilt_above (radians in (0, pi)), upside_down (true or false), turn_rate_above (radians per "
    "second > 0), floor_contact (a list of parts: a geom's name, {\"geom\": NAME} or {\"body\": "
    "NAME}; it may be empty)";

[[noreturn]] void refuse(const std::string& what, const std::string& field, const json& value,
                         const std::string& allowed) {
  throw InputError(fmt::format("{}: field '{}' is {}; it must be {}", what, field,
                               value.dump().substr(0, 80), allowed));
}

double number_in(const json& node, const std::string& what, const std::string& field, double low,
                 double high, const std::string& allowed) {
  if (!node.is_number()) refuse(what, field, node, allowed);
  const double v = node.get<double>();
  if (!(v > low && v < high)) refuse(what, field, node, allowed);
  return v;
}

}  // namespace

Part read_part(const json& node, const std::string& what, const std::string& field) {
  constexpr const char* allowed = "a geom's name, {\"geom\": NAME} or {\"body\": NAME}";
  if (node.is_string()) return {Part::Kind::geom, node.get<std::string>()};
  if (!node.is_object() || node.size() != 1) refuse(what, field, node, allowed);
  const std::string key = node.begin().key();
  const json& name = node.begin().value();
  if ((key != "geom" && key != "body") || !name.is_string() || name.get<std::string>().empty())
    refuse(what, field, node, allowed);
  return {key == "geom" ? Part::Kind::geom : Part::Kind::body, name.get<std::string>()};
}

ordered_json part_json(const Part& part) {
  return {{part.kind == Part::Kind::geom ? "geom" : "body", part.name}};
}

std::string part_text(const Part& part) {
  return fmt::format("{} '{}'", part.kind == Part::Kind::geom ? "geom" : "body", part.name);
}

TrackingLoss read_tracking(const json& node, const std::string& what, const std::string& field) {
  if (!node.is_object())
    refuse(what, field, node,
           fmt::format("an object of the conditions that lose tracking, each optional: {}",
                       kConditions));
  TrackingLoss t;
  for (const auto& [key, value] : node.items()) {
    const std::string at = fmt::format("{}.{}", field, key);
    if (key == "tilt_above") {
      t.tilt_above = number_in(value, what, at, 0, std::numbers::pi,
                               "radians in (0, pi): the tilt of the body's up axis from vertical "
                               "beyond which the odometry loses track");
    } else if (key == "upside_down") {
      if (!value.is_boolean()) refuse(what, at, value, "true or false");
      t.upside_down = value.get<bool>();
    } else if (key == "turn_rate_above") {
      t.turn_rate_above =
          number_in(value, what, at, 0, INFINITY,
                    "radians per second > 0: the body's turn over one control step, divided by "
                    "the step, beyond which the odometry loses track");
    } else if (key == "floor_contact") {
      if (!value.is_array())
        refuse(what, at, value,
               "a list of the parts whose touching the floor loses tracking (it may be empty)");
      for (std::size_t i = 0; i < value.size(); ++i)
        t.floor_contact.push_back(read_part(value[i], what, fmt::format("{}[{}]", at, i)));
    } else {
      throw InputError(fmt::format("{}: field '{}' is no tracking condition; the conditions are {}",
                                   what, at, kConditions));
    }
  }
  return t;
}

ordered_json tracking_json(const TrackingLoss& t) {
  ordered_json j = ordered_json::object();
  if (t.tilt_above) j["tilt_above"] = *t.tilt_above;
  j["upside_down"] = t.upside_down;
  if (t.turn_rate_above) j["turn_rate_above"] = *t.turn_rate_above;
  ordered_json parts = ordered_json::array();
  for (const Part& p : t.floor_contact) parts.push_back(part_json(p));
  j["floor_contact"] = parts;
  return j;
}

TrackingLoss tracking_before_described(double lost_tilt, const std::string& root_body) {
  TrackingLoss t;
  t.tilt_above = lost_tilt;
  t.floor_contact = {{Part::Kind::body, root_body}};
  return t;
}

}  // namespace tres::mjcf_robot
