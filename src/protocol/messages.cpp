#include "protocol/messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "adaptation/journal.hpp"
#include "core/json_input.hpp"

namespace tres::protocol {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Typed access to the fields of one message, naming the message type and field on error.
class Fields {
 public:
  // json::value would throw the library's type_error for a "type" that is not a string.
  explicit Fields(const json& m)
      : m_(m),
        type_(m.is_object() && m.contains("type") && m["type"].is_string()
                  ? m["type"].get<std::string>()
                  : "?") {}

  const json* find(const char* name) const {
    const auto it = m_.find(name);
    return it == m_.end() || it->is_null() ? nullptr : &*it;
  }
  const json& need(const char* name) const {
    const json* value = find(name);
    if (!value) throw bad(name, "is missing");
    return *value;
  }
  std::string string(const char* name) const {
    const json& value = need(name);
    if (!value.is_string()) throw bad(name, "is not a string");
    return value.get<std::string>();
  }
  std::optional<std::string> optional_string(const char* name) const {
    return find(name) ? std::optional(string(name)) : std::nullopt;
  }
  double number(const char* name) const {
    const json& value = need(name);
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      throw bad(name, "is not a finite number");
    return value.get<double>();
  }
  std::optional<double> optional_number(const char* name) const {
    return find(name) ? std::optional(number(name)) : std::nullopt;
  }
  std::optional<double> non_negative(const char* name) const {
    const auto value = optional_number(name);
    if (value && *value < 0) throw bad(name, "is negative");
    return value;
  }
  std::uint64_t id(const char* name) const {
    const json& value = need(name);
    if (!value.is_number_unsigned() || value.get<std::uint64_t>() == 0)
      throw bad(name, "is not a whole number >= 1");
    return value.get<std::uint64_t>();
  }
  // A whole number that fits an int64 (a larger one would wrap when cast).
  std::int64_t integer(const char* name) const {
    const json& value = need(name);
    if (!value.is_number_integer()) throw bad(name, "is not a whole number");
    const std::optional<std::int64_t> checked = core::json_integer<std::int64_t>(value);
    if (!checked) throw bad(name, "is out of range");
    return *checked;
  }
  std::vector<double> numbers(const char* name, std::size_t max_size) const {
    const json& value = need(name);
    if (!value.is_array()) throw bad(name, "is not a list of numbers");
    if (value.size() > max_size) throw bad(name, fmt::format("has more than {} values", max_size));
    std::vector<double> result;
    for (const json& v : value) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw bad(name, "holds something that is not a finite number");
      result.push_back(v.get<double>());
    }
    return result;
  }
  bool flag(const char* name) const {
    const json* value = find(name);
    if (!value) return false;
    if (!value->is_boolean()) throw bad(name, "is not true or false");
    return value->get<bool>();
  }
  json object(const char* name) const {
    const json* value = find(name);
    if (!value) return json::object();
    if (!value->is_object()) throw bad(name, "is not an object");
    return *value;
  }

 private:
  MessageError bad(const char* name, const std::string& why) const {
    return MessageError(fmt::format("'{}' message: field '{}' {}", type_, name, why));
  }
  const json& m_;
  std::string type_;
};

constexpr std::size_t kMaxValues = 100000;

json optional_json(const std::optional<double>& value) {
  return value ? json(*value) : json();
}

// One message as a line. Invalid UTF-8 in a string (a robot's free text, say) is replaced,
// not thrown: an encoder that throws inside the server's error path would end the process.
std::string line(const ordered_json& j) {
  return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

}  // namespace

json parse_message(const std::string& text) {
  json m;
  try {
    // No size limit here: the connection's line limit (which a server may raise) bounds it.
    m = core::parse_json(
        text, "the line",
        {.max_depth = kMaxDepth, .max_bytes = std::numeric_limits<std::size_t>::max()});
  } catch (const core::InputError& e) {
    throw MessageError(e.what());
  }
  if (!m.is_object()) throw MessageError("not a JSON object");
  const auto type = m.find("type");
  if (type == m.end() || !type->is_string()) throw MessageError("no string field 'type'");
  return m;
}

bool RobotHello::can(const std::string& capability) const {
  return std::find(capabilities.begin(), capabilities.end(), capability) != capabilities.end();
}

std::string encode(const Hello& m) {
  ordered_json j{{"type", "hello"}, {"protocol", m.protocol}, {"session", m.session}};
  if (!m.client.empty()) j["client"] = m.client;
  if (m.token) j["token"] = *m.token;
  return line(j);
}

std::string encode(const TrialRequest& m) {
  ordered_json j{{"type", "trial"}, {"trial_id", m.trial_id}, {"parameters", m.parameters}};
  if (m.duration) j["duration"] = *m.duration;
  if (m.resend) j["resend"] = true;
  return line(j);
}

std::string encode(const OneLegAction& m) {
  ordered_json j{{"type", "one_leg_action"},
                 {"action_id", m.action_id},
                 {"leg", m.leg},
                 {"joint_targets", m.joint_targets}};
  if (m.duration) j["duration"] = *m.duration;
  if (m.resend) j["resend"] = true;
  return line(j);
}

std::string encode(const RobotHello& m) {
  ordered_json j{{"type", "hello"},
                 {"protocol", m.protocol},
                 {"robot", m.robot},
                 {"capabilities", m.capabilities}};
  if (m.parameter_count) j["parameter_count"] = *m.parameter_count;
  if (m.trial_duration) j["trial_duration"] = *m.trial_duration;
  if (m.message.is_object())
    for (const auto& [key, value] : m.message.items())
      if (!j.contains(key)) j[key] = value;
  return line(j);
}

std::string encode(const TrialAnswer& m) {
  ordered_json j{{"type", "result"},
                 {"trial_id", m.trial_id},
                 {"performance", optional_json(m.measurement.performance)},
                 {"lost_reason", m.measurement.lost_reason},
                 {"duration", m.measurement.duration}};
  if (const auto& a = m.measurement.attitude) j["attitude"] = adaptation::attitude_json(*a);
  if (!m.readings.empty()) j["readings"] = m.readings;
  if (m.replayed) j["replayed"] = true;
  return line(j);
}

std::string encode(const OneLegAnswer& m) {
  const std::optional<Orientation>& o = m.orientation;
  ordered_json j{
      {"type", "one_leg_result"},
      {"action_id", m.action_id},
      {"orientation",
       o ? ordered_json{{"roll", o->roll}, {"pitch", o->pitch}, {"yaw", o->yaw}} : ordered_json()},
      {"duration", m.duration}};
  if (!o) j["failure"] = m.failure;
  if (!m.readings.empty()) j["readings"] = m.readings;
  if (m.replayed) j["replayed"] = true;
  return line(j);
}

std::string encode(const ErrorReply& m) {
  ordered_json j{{"type", "error"}, {"code", m.code}, {"message", m.message}};
  if (m.id) j["id"] = *m.id;
  return line(j);
}

std::string ping_message() {
  return R"({"type":"ping"})";
}
std::string pong_message() {
  return R"({"type":"pong"})";
}

Hello decode_hello(const json& m) {
  const Fields f(m);
  Hello hello;
  hello.protocol = f.integer("protocol");
  hello.token = f.optional_string("token");
  hello.session = f.optional_string("session").value_or("");
  if (hello.session.size() > 256) throw MessageError("'hello' message: 'session' is too long");
  hello.client = f.optional_string("client").value_or("");
  return hello;
}

TrialRequest decode_trial(const json& m) {
  const Fields f(m);
  TrialRequest trial;
  trial.trial_id = f.id("trial_id");
  trial.parameters = f.numbers("parameters", kMaxValues);
  trial.duration = f.non_negative("duration");
  trial.resend = f.flag("resend");
  return trial;
}

OneLegAction decode_one_leg_action(const json& m) {
  const Fields f(m);
  OneLegAction action;
  action.action_id = f.id("action_id");
  const std::int64_t leg = f.integer("leg");
  if (leg < 0 || leg > 1000)
    throw MessageError("'one_leg_action' message: field 'leg' is out of range");
  action.leg = static_cast<int>(leg);
  action.joint_targets = f.numbers("joint_targets", 64);
  action.duration = f.non_negative("duration");
  action.resend = f.flag("resend");
  return action;
}

RobotHello decode_robot_hello(const json& m) {
  const Fields f(m);
  RobotHello hello;
  hello.protocol = f.integer("protocol");
  hello.robot = f.string("robot");
  const json& capabilities = f.need("capabilities");
  if (!capabilities.is_array()) throw MessageError("'hello' message: 'capabilities' is not a list");
  for (const json& c : capabilities) {
    if (!c.is_string()) throw MessageError("'hello' message: 'capabilities' holds a non-string");
    hello.capabilities.push_back(c.get<std::string>());
  }
  if (f.find("parameter_count")) {
    const std::int64_t count = f.integer("parameter_count");
    if (count < 0) throw MessageError("'hello' message: 'parameter_count' is negative");
    hello.parameter_count = static_cast<std::size_t>(count);
  }
  hello.trial_duration = f.non_negative("trial_duration");
  hello.message = m;
  return hello;
}

TrialAnswer decode_trial_answer(const json& m) {
  const Fields f(m);
  TrialAnswer answer;
  answer.trial_id = f.id("trial_id");
  answer.measurement.performance = f.optional_number("performance");
  answer.measurement.lost_reason = f.optional_string("lost_reason").value_or("");
  if (!answer.measurement.performance && answer.measurement.lost_reason.empty())
    throw MessageError("'result' message: no 'performance' and no 'lost_reason'");
  const std::optional<double> duration = f.non_negative("duration");
  if (!duration) throw MessageError("'result' message: field 'duration' is missing");
  answer.measurement.duration = *duration;
  if (f.find("attitude")) {
    const json attitude = f.object("attitude");
    const Fields a(attitude);
    answer.measurement.attitude =
        adaptation::Attitude{a.number("forward"), a.number("left"), a.number("up")};
  }
  answer.readings = f.object("readings");
  answer.replayed = f.flag("replayed");
  return answer;
}

OneLegAnswer decode_one_leg_answer(const json& m) {
  const Fields f(m);
  OneLegAnswer answer;
  answer.action_id = f.id("action_id");
  if (f.find("orientation")) {
    const json orientation = f.object("orientation");
    const Fields o(orientation);
    answer.orientation =
        Orientation{o.number("roll"), o.number("pitch"), o.optional_number("yaw").value_or(0)};
  } else {
    answer.failure = f.optional_string("failure").value_or("");
    if (answer.failure.empty())
      throw MessageError("'one_leg_result' message: no 'orientation' and no 'failure'");
  }
  answer.duration = f.non_negative("duration").value_or(0);
  answer.readings = f.object("readings");
  answer.replayed = f.flag("replayed");
  return answer;
}

ErrorReply decode_error(const json& m) {
  const Fields f(m);
  ErrorReply error;
  error.code = f.string("code");
  error.message = f.optional_string("message").value_or("");
  if (f.find("id")) error.id = f.id("id");
  return error;
}

}  // namespace tres::protocol
