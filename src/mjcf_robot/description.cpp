#include "mjcf_robot/description.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/json_input.hpp"
#include "mjcf_robot/physics.hpp"
#include "mjcf_robot/tracking.hpp"

namespace tres::mjcf_robot {
namespace {

namespace fs = std::filesystem;
using core::InputError;
using nlohmann::json;

std::string read_bytes(const fs::path& path, const std::string& what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(core::system_error_text("cannot open " + what, path.string()));
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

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
  double positive(const std::string& field) const {
    const double v = get<double>(field);
    if (!(v > 0) || !std::isfinite(v)) refuse(field, fmt::format("{}", v), "a number > 0");
    return v;
  }
  double non_negative(const std::string& field) const {
    const double v = get<double>(field);
    if (!(v >= 0) || !std::isfinite(v)) refuse(field, fmt::format("{}", v), "a number >= 0");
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
  c.period = r.positive("controller.period");
  c.control_step = r.positive("controller.control_step");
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
      Drive drive{d.get<std::string>("joint"), d.get<double>("sign"), d.positive("scale")};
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
      c.neutral[joint] = r.get<double>("controller.neutral." + joint);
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
  s.position_gain = r.positive("servo.position_gain");
  s.max_speed = r.positive("servo.max_speed");
  s.max_torque = r.positive("servo.max_torque");
  s.velocity_gain = r.positive("servo.velocity_gain");
  s.blocked_torque = r.positive("servo.blocked_torque");
  return s;
}

TrialSpec read_trial(const Reader& r) {
  TrialSpec t;
  t.duration = r.positive("trial.duration");
  t.settle_time = r.non_negative("trial.settle_time");
  t.reset_time = r.non_negative("trial.reset_time");
  t.sensors.noise_sd = r.non_negative("trial.sensors.noise_sd");
  t.sensors.relative_noise_sd = r.non_negative("trial.sensors.relative_noise_sd");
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
  g.timestep = r.positive("reality_gap.timestep");
  if (servo == ServoKind::velocity)
    g.servo_velocity_gain = r.positive("reality_gap.servo_velocity_gain");
  else if (r.object_at("reality_gap").contains("servo_velocity_gain"))
    r.refuse("reality_gap.servo_velocity_gain",
             r.object_at("reality_gap.servo_velocity_gain").dump(),
             "left out with servo.type \"actuators\": the model's own actuators have no "
             "velocity loop for it to change");
  g.friction_scale = r.positive("reality_gap.friction_scale");
  g.mass_spread = r.non_negative("reality_gap.mass_spread");
  if (g.mass_spread >= 0.5)
    r.refuse("reality_gap.mass_spread", fmt::format("{}", g.mass_spread), "in [0, 0.5)");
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
  if (std::abs(steps - std::round(steps)) > 1e-9)
    r.refuse("trial.duration", fmt::format("{}", d.trial.duration),
             fmt::format("a whole number of control steps of {} s", d.controller.control_step));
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
  const std::string text = read_bytes(file, "robot description");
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
  if (!fs::is_regular_file(d.model))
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
