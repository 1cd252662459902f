#include "mjcf_robot/description.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/input_file.hpp"
#include "core/json_input.hpp"
#include "mjcf_robot/physics.hpp"
#include "mjcf_robot/tracking.hpp"

namespace tres::mjcf_robot {
namespace {

namespace fs = std::filesystem;
using core::InputError;
using nlohmann::json;

// The values a real number of a description may take: finite, and within what a robot of a
// few kilograms, simulated for a trial of at most a couple of minutes, sensibly has. The upper
// bounds on times keep a trial's physics steps (duration / timestep) at most a few million,
// a few seconds of computing; beyond them a value is a typo, and some would overflow counts.
struct Range {
  double low, high;
  bool low_open, high_open;  // (low, ...: low itself is not allowed; ..., high): nor high
  const char* unit;
  bool holds(double v) const {
    return std::isfinite(v) && (low_open ? v > low : v >= low) &&
           (high_open ? v < high : v <= high);
  }
  std::string text() const {
    return fmt::format("a number in {}{}, {}{}{}", low_open ? "(" : "[", low, high,
                       high_open ? ")" : "]", *unit ? fmt::format(" {}", unit) : "");
  }
};
constexpr Range kPeriod{0, 60, true, false, "s"};
constexpr Range kControlStep{1e-3, 1, false, false, "s"};
constexpr Range kDriveScale{0, 10, true, false, "rad"};
constexpr Range kGain{0, 1e6, true, false, ""};
constexpr Range kSpeed{0, 1e3, true, false, "rad/s"};
constexpr Range kDuration{0, 120, true, false, "s"};
constexpr Range kSettleTime{0, 60, false, false, "s"};
constexpr Range kResetTime{0, 3600, false, false, "s"};
constexpr Range kNoise{0, 10, false, false, ""};
constexpr Range kNeutral{-10, 10, false, false, "rad"};
constexpr Range kTimestep{1e-4, 0.1, false, false, "s"};
constexpr Range kScale{0, 100, true, false, ""};
constexpr Range kMassSpread{0, 0.5, false, true, ""};

// Reads fields of one JSON object and refuses values outside what is allowed, naming the field.
class Reader {
 public:
  Reader(const json& root, std::string what, std::string prefix = "")
      : root_(root),
        fields_(root_, what, prefix),
        what_(std::move(what)),
        prefix_(std::move(prefix)) {}

  template <class T>
  T get(const std::string& field) const {
    return fields_.get<T>(field);
  }
  // The number `field`, refused unless within `range`.
  double number(const std::string& field, const Range& range) const {
    const double v = get<double>(field);
    if (!range.holds(v)) refuse(field, fmt::format("{}", v), range.text());
    return v;
  }
  const json& list(const std::string& field) const {
    const json& node = object_at(field);
    if (!node.is_array() || node.empty()) refuse(field, node.dump(), "a list that is not empty");
    return node;
  }
  const json& object_at(const std::string& field) const {
    get<json>(field);  // missing: FieldReader's message
    const json* node = &root_;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = field.find('.', start);
      node = &(*node)[field.substr(start, dot - start)];
      if (dot == std::string::npos) return *node;
      start = dot + 1;
    }
  }
  [[noreturn]] void refuse(const std::string& field, const std::string& value,
                           const std::string& allowed) const {
    throw InputError(fmt::format("{}: field '{}{}' is {}; it must be {}", what_, prefix_, field,
                                 value.substr(0, 80), allowed));
  }
  const std::string& what() const { return what_; }
  std::string at(const std::string& field) const { return prefix_ + field; }

 private:
  const json& root_;
  core::FieldReader fields_;
  std::string what_, prefix_;
};

ControllerSpec read_controller(const Reader& r) {
  ControllerSpec c;
  c.levels = r.get<int>("controller.levels");
  if (c.levels < 2) r.refuse("controller.levels", std::to_string(c.levels), "a whole number >= 2");
  c.period = r.number("controller.period", kPeriod);
  c.control_step = r.number("controller.control_step", kControlStep);
  const json& oscillators = r.list("controller.oscillators");
  std::set<std::string> names;
  for (std::size_t i = 0; i < oscillators.size(); ++i) {
    const std::string at = fmt::format("controller.oscillators[{}].", i);
    const Reader o(oscillators[i], r.what(), at);
    Oscillator osc{o.get<std::string>("name"), {}};
    if (!names.insert(osc.name).second) o.refuse("name", osc.name, "a name no other has");
    const json& drives = o.object_at("drives");
    if (!drives.is_array() || drives.empty())
      o.refuse("drives", drives.dump(),
               "a list of the joints it drives, [{\"joint\": NAME, \"sign\": 1 or -1, "
               "\"scale\": RADIANS}, ...]: an oscillator that drives nothing has no use");
    for (std::size_t k = 0; k < drives.size(); ++k) {
      const Reader d(drives[k], r.what(), fmt::format("{}drives[{}].", at, k));
      Drive drive{d.get<std::string>("joint"), d.get<double>("sign"),
                  d.number("scale", kDriveScale)};
      if (drive.sign != 1 && drive.sign != -1)
        d.refuse("sign", fmt::format("{}", drive.sign), "1 or -1");
      osc.drives.push_back(drive);
    }
    c.oscillators.push_back(std::move(osc));
  }
  if (r.object_at("controller").contains("neutral")) {
    const json& neutral = r.object_at("controller.neutral");
    if (!neutral.is_object())
      r.refuse("controller.neutral", neutral.dump(),
               "an object of driven joints' neutral targets, {\"JOINT\": RADIANS, ...}");
    for (const auto& [joint, angle] : neutral.items())
      c.neutral[joint] = r.number("controller.neutral." + joint, kNeutral);
  }
  return c;
}

ServoSpec read_servo(const Reader& r) {
  ServoSpec s;
  const std::string type = r.get<std::string>("servo.type");
  if (type == "actuators") {
    s.kind = ServoKind::actuators;
    return s;
  }
  if (type != "velocity")
    r.refuse(
        "servo.type", type,
        "\"velocity\" (the paper's loop: position_gain, max_speed, max_torque, "
        "velocity_gain, blocked_torque) or \"actuators\" (the model's own position actuators)");
  s.position_gain = r.number("servo.position_gain", kGain);
  s.max_speed = r.number("servo.max_speed", kSpeed);
  s.max_torque = r.number("servo.max_torque", kGain);
  s.velocity_gain = r.number("servo.velocity_gain", kGain);
  s.blocked_torque = r.number("servo.blocked_torque", kGain);
  return s;
}

TrialSpec read_trial(const Reader& r) {
  TrialSpec t;
  t.duration = r.number("trial.duration", kDuration);
  t.settle_time = r.number("trial.settle_time", kSettleTime);
  t.reset_time = r.number("trial.reset_time", kResetTime);
  if (r.object_at("trial").contains("start_pose"))
    t.start_pose = r.get<std::string>("trial.start_pose");
  t.sensors.odometry.noise_sd = r.number("trial.sensors.noise_sd", kNoise);
  t.sensors.odometry.relative_noise_sd = r.number("trial.sensors.relative_noise_sd", kNoise);
  if (r.object_at("trial.sensors").contains("lost_tilt"))
    r.refuse("trial.sensors.lost_tilt", r.object_at("trial.sensors.lost_tilt").dump(),
             "gone: the conditions that lose tracking are \"lost_when\": {\"tilt_above\": "
             "RADIANS, \"upside_down\": true, \"floor_contact\": [PARTS]} "
             "(docs/bring-your-own-robot.md, \"Tracking\")");
  t.sensors.lost_when =
      read_tracking(r.object_at("trial.sensors.lost_when"), r.what(), "trial.sensors.lost_when");
  return t;
}

// The servo's velocity gain applies only to the velocity servo: with the model's own actuators
// it would be a number that changes nothing.
RealityGap read_gap(const Reader& r, ServoKind servo) {
  RealityGap g;
  g.timestep = r.number("reality_gap.timestep", kTimestep);
  if (servo == ServoKind::velocity)
    g.servo_velocity_gain = r.number("reality_gap.servo_velocity_gain", kScale);
  else if (r.object_at("reality_gap").contains("servo_velocity_gain"))
    r.refuse("reality_gap.servo_velocity_gain",
             r.object_at("reality_gap.servo_velocity_gain").dump(),
             "left out with servo.type \"actuators\": the model's own actuators have no "
             "velocity loop for it to change");
  g.friction_scale = r.number("reality_gap.friction_scale", kScale);
  g.mass_spread = r.number("reality_gap.mass_spread", kMassSpread);
  g.mass_seed = r.get<std::uint64_t>("reality_gap.mass_seed");
  return g;
}

void read_axis(const Reader& r, Description& d) {
  const std::string axis = r.get<std::string>("forward_axis");
  const char* names[] = {"x", "-x", "y", "-y"};
  for (int k = 0; k < 4; ++k)
    if (axis == names[k]) {
      d.forward_axis = k / 2;
      d.forward_sign = k % 2 == 0 ? 1 : -1;
      return;
    }
  r.refuse("forward_axis", axis, "one of x, -x, y, -y (the world's, and the root body's at rest)");
}

// Whole control steps per trial, physics steps per control step.
void check_timing(const Reader& r, const Description& d, double model_timestep) {
  const double steps = d.trial.duration / d.controller.control_step;
  if (steps < 1 || std::abs(steps - std::round(steps)) > 1e-9)
    r.refuse("trial.duration", fmt::format("{}", d.trial.duration),
             fmt::format("a whole number of control steps of {} s (at least one)",
                         d.controller.control_step));
  if (!kTimestep.holds(model_timestep))
    throw InputError(fmt::format("{}: the model's <option timestep> is {} s; it must be {}",
                                 r.what(), model_timestep, kTimestep.text()));
  physics_steps_per_control_step(model_timestep, d.controller.control_step,
                                 r.what() + ": the model's <option timestep>");
  physics_steps_per_control_step(d.reality_gap.timestep, d.controller.control_step,
                                 r.what() + ": field 'reality_gap.timestep'");
}

}  // namespace

int Description::control_steps() const {
  return static_cast<int>(std::lround(trial.duration / controller.control_step));
}

std::string fingerprint_of(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

Description read_description(const fs::path& path) {
  // Every message names the description by one path, absolute, whatever the user typed.
  const fs::path file = fs::absolute(path).lexically_normal();
  const std::string what = fmt::format("robot description '{}'", file.string());
  const std::string text = core::read_input_file(file, "robot description");
  const json j = core::parse_json(text, what);
  if (!j.is_object()) throw InputError(what + " is not a JSON object");
  const Reader r(j, what);
  Description d;
  d.file = file;
  d.name = r.get<std::string>("name");
  if (d.name.empty() || d.name.find_first_of("/\\ ") != std::string::npos)
    r.refuse("name", d.name, "a name without spaces or slashes (it names runs)");
  d.title = r.get<std::string>("title");
  const std::string model = r.get<std::string>("model");
  d.model = (d.file.parent_path() / model).lexically_normal();
  if (!core::path_exists(d.model))
    r.refuse("model", model,
             fmt::format("the path of an MJCF file, relative to the description ('{}' is no file)",
                         d.model.string()));
  d.root_body = r.get<std::string>("root_body");
  d.floor_geom = r.get<std::string>("floor_geom");
  read_axis(r, d);
  const json& feet = r.list("feet");
  for (std::size_t i = 0; i < feet.size(); ++i) {
    d.feet.push_back(read_part(feet[i], what, fmt::format("feet[{}]", i)));
  }
  d.controller = read_controller(r);
  d.servo = read_servo(r);
  d.trial = read_trial(r);
  d.reality_gap = read_gap(r, d.servo.kind);
  d.reference_controller = r.get<std::vector<double>>("reference_controller");
  if (d.reference_controller.size() != d.parameter_count())
    r.refuse("reference_controller", fmt::format("{} numbers", d.reference_controller.size()),
             fmt::format("{} numbers (amplitude and phase of each of the {} oscillators)",
                         d.parameter_count(), d.controller.oscillators.size()));
  for (double p : d.reference_controller)
    if (!(p >= 0 && p <= 1)) r.refuse("reference_controller", fmt::format("{}", p), "in [0, 1]");
  const json& cases = r.object_at("damage_cases");
  if (!cases.is_array()) r.refuse("damage_cases", cases.dump(), "a list (it may be empty)");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Reader c(cases[i], what, fmt::format("damage_cases[{}].", i));
    d.damage_cases.push_back(
        {c.get<std::string>("name"), c.get<std::string>("title"), c.get<std::string>("damage")});
  }
  const ModelPtr compiled = load_model(d.model);
  // The compiled model, not the MJCF's bytes: it holds what the files the MJCF includes (parts,
  // meshes, height fields) give, and nothing of comments or layout.
  d.fingerprint = fingerprint_of(text + '\0' + saved_model(*compiled));
  check_timing(r, d, model_timestep(*compiled));
  Layout::of(d, *compiled);  // every name is in the model, every driven joint has a servo
  return d;
}

}  // namespace tres::mjcf_robot
