#include "mjcf_robot/file_platform.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/number_fields.hpp"
#include "core/rng.hpp"
#include "legged/controller_parameters.hpp"
#include "legged/odometry.hpp"
#include "mjcf_robot/damage.hpp"
#include "mjcf_robot/physics.hpp"
#include "mjcf_robot/render.hpp"
#include "mjcf_robot/tracking.hpp"
#include "platform/settings_json.hpp"

namespace tres::mjcf_robot {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// The fields of the robot's settings, by the names config.json and the server's hello give.
using core::NumberField;
using core::numbers_json;
using core::read_numbers;
constexpr NumberField<RobotPhysics> kPhysicsFields[] = {
    {"timestep", &RobotPhysics::timestep, std::nullopt, 1e-4, 0.1},  // as a description's
    {"servo_velocity_gain", &RobotPhysics::servo_velocity_gain},
    {"friction_scale", &RobotPhysics::friction_scale},
    {"mass_spread", &RobotPhysics::mass_spread}};

ordered_json physics_json(const RobotPhysics& p) {
  ordered_json j = numbers_json(p, kPhysicsFields);
  j["mass_seed"] = p.mass_seed;
  return j;
}

ordered_json sensors_json(const SensorSpec& s) {
  ordered_json j = legged::odometry_noise_json(s.odometry);
  j["lost_when"] = tracking_json(s.lost_when);
  return j;
}

// A config.json made before tracking conditions were described has "lost_tilt" and meant the
// root body's floor contact too.
SensorSpec read_sensor_spec(const core::FieldReader& r, const std::string& object,
                            const Description& robot) {
  SensorSpec s;
  s.odometry = legged::read_odometry_noise(r, object);
  if (const auto lost_when = r.find<json>(object + "lost_when"))
    s.lost_when = read_tracking(*lost_when, r.what(), object + "lost_when");
  else
    s.lost_when = tracking_before_described(r.get<double>(object + "lost_tilt"), robot.root_body);
  return s;
}

RobotPhysics read_physics(const core::FieldReader& r, const std::string& object) {
  RobotPhysics p = read_numbers(r, object, kPhysicsFields);
  p.mass_seed = r.get<std::uint64_t>(object + "mass_seed");
  return p;
}

// The sensors with the parts their floor contact conditions name, as geoms of the model.
struct Sensors {
  SensorSpec spec;
  std::vector<std::pair<int, Part>> watched;  // (geom, the part it is of)
};

Sensors resolve(const SensorSpec& spec, const Layout& layout, const mjModel_& model,
                const std::string& what) {
  Sensors s{spec, {}};
  const std::vector<Part>& parts = spec.lost_when.floor_contact;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    try {
      for (int g : part_geoms(model, parts[i], layout.root_body,
                              fmt::format("sensors.lost_when.floor_contact[{}]", i)))
        s.watched.push_back({g, parts[i]});
    } catch (const core::InputError& e) {
      throw core::InputError(fmt::format("{}: {}", what, e.what()));
    }
  }
  return s;
}

// The robot's settings in this room's types.
struct RobotParts {
  Damage damage;
  std::uint64_t sensor_seed = 0;
  double reset_time = 0;
  Sensors sensors;
  RobotPhysics physics;
};

// Why the odometry lost track of this trial, if it did (TrackingLoss).
std::optional<std::string> tracking_lost(const Trial& r, const Sensors& sensors) {
  const TrackingLoss& when = sensors.spec.lost_when;
  for (const auto& [geom, part] : sensors.watched)
    if (r.touched_floor.at(geom))
      return fmt::format("tracking lost: {} touched the floor", part_text(part));
  if (when.upside_down && r.max_tilt > std::numbers::pi / 2)
    return fmt::format("tracking lost: the body turned upside down (tilted {:.0f} degrees)",
                       legged::degrees(r.max_tilt));
  if (when.tilt_above && r.max_tilt > *when.tilt_above) return legged::tilt_text(r.max_tilt);
  if (when.turn_rate_above && r.max_turn_rate > *when.turn_rate_above)
    return fmt::format("tracking lost: the body shook, turning {:.0f} degrees/s",
                       legged::degrees(r.max_turn_rate));
  return std::nullopt;
}

adaptation::Attitude attitude_of(const Trial& r) {
  return {r.mean_up[0], r.mean_up[1], r.mean_up[2]};
}

// The on-board reading of a trial: a noisy estimate, or lost as the description's tracking
// conditions say; the body's mean attitude either way.
adaptation::Measurement read_sensors(const Outcome& outcome, const Sensors& sensors,
                                     double duration, std::uint64_t noise_seed) {
  adaptation::Measurement m;
  m.duration = duration;
  if (const auto* failure = std::get_if<Divergence>(&outcome)) {
    m.lost_reason = legged::divergence_text(failure->time, failure->reason);
    return m;
  }
  const Trial& r = std::get<Trial>(outcome);
  m.attitude = attitude_of(r);
  if (const auto lost = tracking_lost(r, sensors)) {
    m.lost_reason = *lost;
    return m;
  }
  m.performance = legged::odometry_estimate(r.displacement, sensors.spec.odometry, noise_seed);
  return m;
}

std::vector<double> descriptor_of(const Trial& trial) {
  std::vector<double> d;
  for (const auto& foot : trial.contacts)
    for (std::uint8_t touches : foot) d.push_back(touches ? 1.0 : 0.0);
  return d;
}

class FileSelfModel final : public adaptation::SelfModel {
 public:
  // `sensors`: the description's, which the self-model predicts tracking by.
  FileSelfModel(const Description& robot, const Sensors& sensors, Machine machine)
      : robot_(&robot), sensors_(&sensors), machine_(std::move(machine)) {}
  std::size_t parameter_count() const override { return robot_->parameter_count(); }
  std::optional<adaptation::Prediction> predict(std::span<const double> parameters) const override {
    const Outcome outcome = run_trial(machine_, *robot_, parameters);
    const auto* trial = std::get_if<Trial>(&outcome);
    if (!trial) return std::nullopt;  // diverged: no performance, not a performance of 0
    return adaptation::Prediction{.performance = trial->displacement,
                                  .descriptor = descriptor_of(*trial),
                                  .tracked = !tracking_lost(*trial, *sensors_),
                                  .attitude = attitude_of(*trial)};
  }

 private:
  const Description* robot_;
  const Sensors* sensors_;
  Machine machine_;
};

// The simulated robot: the damaged model with the reality gap, read by its sensors; what
// really happened is not kept (harnesses score trials on a robot of their own, true_trial).
class FileRobot final : public adaptation::Robot {
 public:
  FileRobot(const Description& robot, const RobotParts& parts, Machine machine)
      : robot_(&robot), parts_(parts), machine_(std::move(machine)) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    check(parameters);
    return read_sensors(run_trial(machine_, *robot_, parameters), parts_.sensors,
                        robot_->trial.duration + parts_.reset_time,
                        core::derive_seed(parts_.sensor_seed, trial_id));
  }
  void check(std::span<const double> parameters) const {
    if (parameters.size() != robot_->parameter_count())
      throw core::InputError(fmt::format("a {} controller has {} parameters, not {}", robot_->name,
                                         robot_->parameter_count(), parameters.size()));
  }

 private:
  const Description* robot_;
  RobotParts parts_;
  Machine machine_;
};

class Platform final : public FilePlatform, public platform::Renderer {
 public:
  explicit Platform(Description robot)
      : robot_(std::move(robot)),
        model_(load_model(robot_.model)),
        layout_(Layout::of(robot_, *model_)),
        sensors_(resolve(robot_.trial.sensors, layout_, *model_,
                         fmt::format("robot description '{}'", robot_.file.string()))),
        targets_(damage_targets(robot_, *model_)) {
    for (const NamedDamage& c : robot_.damage_cases) {
      try {
        cases_.push_back({c.name, c.title, parse_damage(c.damage), kCaseAlgorithms});
      } catch (const core::InputError& e) {
        throw core::InputError(fmt::format("robot description '{}': damage case '{}': {}",
                                           robot_.file.string(), c.name, e.what()));
      }
    }
  }

  const Description& robot() const override { return robot_; }
  std::string name() const override { return robot_.name; }
  std::string description() const override {
    return fmt::format("{} (described in {})", robot_.title, robot_.file.filename().string());
  }

  std::size_t parameter_count() const override { return robot_.parameter_count(); }
  int levels() const override { return robot_.controller.levels; }
  adaptation::Parameters reference_controller() const override {
    return robot_.reference_controller;
  }
  void check_controller(std::span<const double> parameters) const override {
    legged::check_controller_parameters(parameters, parameter_count(), name());
  }
  std::string controller_text(std::span<const double> parameters) const override {
    check_controller(parameters);
    return fmt::format("{}", fmt::join(parameters, ","));
  }
  double trial_duration() const override { return robot_.trial.duration; }

  platform::Damage parse_damage(const std::string& text) const override {
    return platform_damage(mjcf_robot::parse_damage(text, robot_, targets_));
  }
  platform::Damage damage_from_json(const json& j) const override {
    return platform_damage(mjcf_robot::damage_from_json(j, targets_));
  }
  std::vector<platform::NamedCase> named_cases() const override { return cases_; }
  std::string damage_syntax() const override {
    std::string names;
    for (const platform::NamedCase& c : cases_) names += c.name + ", ";
    return names +
           "none, lose:BODY (or a joint or geom on it), shorten:GEOM:F, unpower:JOINT, "
           "block:JOINT, joined by '+', or FILE.json";
  }
  std::vector<std::string> candidate_damage_items() const override {
    std::vector<std::string> items;
    for (const std::string& leg : leg_bodies(robot_, *model_)) items.push_back("lose:" + leg);
    for (const std::string& joint : targets_.joints)
      for (const char* kind : {"unpower", "block"})
        items.push_back(fmt::format("{}:{}", kind, joint));
    return items;
  }

  ordered_json self_model_settings() const override {
    return {{"engine", "mujoco"},
            {"timestep", model_timestep(*model_)},
            {"servo_velocity_gain", robot_.servo.velocity_gain}};
  }
  ordered_json read_self_model_settings(const json& j, const std::string& what) const override {
    const core::FieldReader r(j, what, "self_model.");
    return {{"engine", "mujoco"},
            {"timestep", r.get<double>("timestep")},
            {"servo_velocity_gain", r.get<double>("servo_velocity_gain")}};
  }
  std::unique_ptr<adaptation::SelfModel> self_model(
      const json& settings, const std::optional<platform::Damage>& damage) const override {
    const RobotPhysics exact = exact_physics(settings);
    if (!damage)
      return std::make_unique<FileSelfModel>(
          robot_, sensors_,
          self_model_machine(robot_, *model_, exact.timestep, exact.servo_velocity_gain));
    return std::make_unique<FileSelfModel>(robot_, sensors_,
                                           damaged_machine(robot_, *model_, of(*damage), exact));
  }
  std::optional<std::size_t> contact_feet() const override { return robot_.feet.size(); }
  std::string descriptor_text() const override {
    return fmt::format("foot contacts, {} x {}", robot_.feet.size(), robot_.control_steps());
  }

  platform::RobotSettings robot_settings() const override {
    return {robot_.trial.reset_time,
            {{"sensors", sensors_json(robot_.trial.sensors)},
             {"physics", physics_json(robot_physics(robot_.reality_gap))}}};
  }
  ordered_json robot_settings_json(const platform::RobotSettings& s) const override {
    return platform::settings_json("mujoco", s);
  }
  platform::RobotSettings read_robot_settings(const json& j,
                                              const std::string& what) const override {
    const core::FieldReader r(j, what, "robot.");
    return {r.get<double>("reset_time"),
            {{"sensors", sensors_json(read_sensor_spec(r, "sensors.", robot_))},
             {"physics", physics_json(read_physics(r, "physics."))}}};
  }
  platform::SimulatedRobot simulated_robot(const platform::RobotSpec& spec) const override {
    const RobotParts parts = parts_of(spec);
    platform::SimulatedRobot simulated;
    simulated.robot = std::make_unique<FileRobot>(
        robot_, parts, damaged_machine(robot_, *model_, parts.damage, parts.physics));
    return simulated;
  }
  platform::TrueTrial true_trial(const platform::RobotSpec& spec,
                                 std::span<const double> parameters,
                                 std::uint64_t trial_id) const override {
    check_controller(parameters);
    const RobotParts parts = parts_of(spec);
    const Machine machine = damaged_machine(robot_, *model_, parts.damage, parts.physics);
    const Outcome outcome = run_trial(machine, robot_, parameters);
    platform::TrueTrial truth;
    truth.estimate =
        read_sensors(outcome, parts.sensors, 0, core::derive_seed(parts.sensor_seed, trial_id))
            .performance;
    if (const auto* trial = std::get_if<Trial>(&outcome)) {
      truth.displacement = trial->displacement;
      for (const Pose& p : trial->trajectory) truth.trajectory.push_back({p.x, p.y, p.yaw});
    }
    return truth;
  }
  ordered_json spec_json(const platform::RobotSpec& spec) const override {
    return platform::spec_json(
        {{"engine", "mujoco"}, {"platform", name()}, {"fingerprint", robot_.fingerprint}}, spec);
  }
  platform::RobotSpec spec_from_json(const json& j) const override {
    const std::string what = "the robot's 'simulation'";
    if (!j.is_object()) throw core::InputError(what + " is not an object");
    const core::FieldReader r(j, what);
    if (r.get<std::string>("platform") != name() ||
        r.get<std::string>("fingerprint") != robot_.fingerprint)
      throw core::InputError(fmt::format(
          "{} is of another robot or another version of its description (platform '{}', "
          "fingerprint {}; this one is '{}', {})",
          what, r.get<std::string>("platform"), r.get<std::string>("fingerprint"), name(),
          robot_.fingerprint));
    platform::RobotSpec spec;
    spec.damage = damage_from_json(r.get<json>("damage_json"));
    spec.sensor_seed = r.get<std::uint64_t>("sensor_seed");
    spec.settings.reset_time = r.get<double>("sensors.reset_time");
    spec.settings.fields = {{"sensors", sensors_json(read_sensor_spec(r, "sensors.", robot_))},
                            {"physics", physics_json(read_physics(r, "physics."))}};
    return spec;
  }
  const platform::Renderer* renderer() const override { return this; }
  std::optional<platform::ModelFile> mujoco_model(const platform::Damage& damage) const override {
    // The damaged self-model as the transferability approach's accurate model has it; MuJoCo
    // 2.2 cannot write an edited model back as MJCF, so it is the compiled model.
    const Damage d = of(damage);
    const RobotPhysics exact = exact_physics(self_model_settings());
    const bool servo_damage = std::ranges::any_of(d.items, [](const DamageItem& item) {
      return item.type == DamageType::unpower || item.type == DamageType::block;
    });
    return platform::ModelFile{
        "mjb", saved_model(*damaged_machine(robot_, *model_, d, exact).model),
        servo_damage ? "unpowered and blocked joints are the servo loop's: the file does not show "
                       "them"
                     : ""};
  }
  std::vector<std::filesystem::path> render_comparison(
      const std::filesystem::path& directory, const platform::RobotSpec& spec,
      std::span<const double> chosen) const override {
    check_controller(chosen);
    const RobotParts parts = parts_of(spec);
    return mjcf_robot::render_comparison(
        directory, robot_, damaged_machine(robot_, *model_, parts.damage, parts.physics), chosen,
        robot_.reference_controller);
  }
  std::string simulated_robot_name() const override {
    return fmt::format("tres simulated {} (MuJoCo, reality gap of its description)", name());
  }

 private:
  // The algorithms a campaign runs on a described robot's cases: all but self-modeling, which
  // needs one-leg actions a description does not give.
  inline static const std::vector<std::string> kCaseAlgorithms = {"t-resilience", "local-search",
                                                                  "policy-gradient", "reference"};

  static platform::Damage platform_damage(const Damage& damage) {
    return {to_string(damage), to_json(damage)};
  }
  // The self-model's physics with none of the reality gap.
  static RobotPhysics exact_physics(const json& settings) {
    const core::FieldReader r(settings, "the self-model's settings");
    return {r.get<double>("timestep"), r.get<double>("servo_velocity_gain"), 1.0, 0.0, 0};
  }
  Damage of(const platform::Damage& damage) const {
    return mjcf_robot::damage_from_json(json(damage.json), targets_);
  }
  RobotParts parts_of(const platform::RobotSpec& spec) const {
    const json fields = spec.settings.fields;
    const core::FieldReader r(fields, "the robot's settings");
    RobotParts parts{of(spec.damage), spec.sensor_seed, spec.settings.reset_time,
                     resolve(read_sensor_spec(r, "sensors.", robot_), layout_, *model_, r.what()),
                     read_physics(r, "physics.")};
    return parts;
  }

  Description robot_;
  ModelPtr model_;
  Layout layout_;
  Sensors sensors_;  // the description's
  DamageTargets targets_;
  std::vector<platform::NamedCase> cases_;
};

}  // namespace

std::shared_ptr<const FilePlatform> load_platform(const std::filesystem::path& path) {
  return std::make_shared<const Platform>(read_description(path));
}

}  // namespace tres::mjcf_robot
