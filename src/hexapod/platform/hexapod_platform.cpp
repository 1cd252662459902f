#include "hexapod/platform/hexapod_platform.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <variant>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/number_fields.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/one_leg_action.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/published_results.hpp"
#include "hexapod/platform/render_trial.hpp"
#include "hexapod/platform/self_modeling.hpp"
#include "hexapod/simulated_robot.hpp"
#include "legged/odometry.hpp"
#include "platform/settings_json.hpp"

namespace tres::hexapod {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// The numbers of the robot's sensors and physics, by the names config.json and the simulated
// server's hello give them (reset_time is placed by each file itself).
using core::NumberField;
using core::numbers_json;
using core::read_numbers;
constexpr NumberField<SensorSpec> kTrackingFields[] = {{"lost_tilt", &SensorSpec::lost_tilt}};

ordered_json sensors_json(const SensorSpec& s) {
  ordered_json j = legged::odometry_noise_json(s.odometry);
  j.update(numbers_json(s, kTrackingFields));
  return j;
}

SensorSpec read_sensor_spec(const core::FieldReader& r, const std::string& object) {
  SensorSpec s;
  s.odometry = legged::read_odometry_noise(r, object);
  return read_numbers(r, object, kTrackingFields, s);
}
constexpr NumberField<OdeSettings> kPhysicsFields[] = {
    // A time step below 0.1 ms would make a trial millions of steps long.
    {"timestep", &OdeSettings::timestep, std::nullopt, 1e-4, 0.1},
    {"contact_slip", &OdeSettings::contact_slip},
    {"contact_erp", &OdeSettings::contact_erp},
    {"contact_cfm", &OdeSettings::contact_cfm},
    {"world_erp", &OdeSettings::world_erp},
    {"world_cfm", &OdeSettings::world_cfm}};
constexpr NumberField<MujocoSettings> kSelfModelFields[] = {
    {"timestep", &MujocoSettings::timestep, std::nullopt, 1e-4, 0.1},
    {"servo_velocity_gain", &MujocoSettings::servo_velocity_gain},
    {"armature", &MujocoSettings::armature, 0.003}};

// The robot's settings in hexapod types.
struct RobotParts {
  Damage damage;
  std::uint64_t sensor_seed = 0;
  SensorSpec sensors;
  OdeSettings physics;
};

RobotParts robot_of(const platform::RobotSpec& spec) {
  const json fields = spec.settings.fields;
  const core::FieldReader r(fields, "the robot's settings");
  RobotParts robot{damage_from_json(spec.damage.json), spec.sensor_seed,
                   read_sensor_spec(r, "sensors."), read_numbers(r, "physics.", kPhysicsFields)};
  robot.sensors.reset_time = spec.settings.reset_time;
  return robot;
}

platform::Damage platform_damage(const Damage& damage) {
  return {to_string(damage), ordered_json(to_json(damage))};
}

// The built-in robot: the simulated robot behind the generic interfaces, gait trials and
// one-leg actions, its ground truth kept here unread (harnesses score it on a robot of their
// own, see true_trial()).
class BuiltInRobot final : public adaptation::Robot, public adaptation::ActionRobot {
 public:
  explicit BuiltInRobot(const RobotParts& r)
      : simulated_(paper_hexapod(), r.damage, r.sensor_seed, unread_truth_, r.sensors, r.physics),
        robot_(simulated_),
        actions_(simulated_) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    return robot_.trial(parameters, trial_id);
  }
  std::size_t action_count() const override { return actions_.action_count(); }
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override {
    return actions_.act(action, trial_id);
  }

 private:
  GroundTruthLog unread_truth_;
  SimulatedRobot simulated_;
  HexapodRobot robot_;
  HexapodActionRobot actions_;
};

// The undamaged MuJoCo self-model, owning its model.
class OwnedSelfModel final : public adaptation::SelfModel {
 public:
  OwnedSelfModel(const Damage& damage, const MujocoSettings& settings)
      : model_(paper_hexapod(), damage, settings), self_model_(model_) {}
  std::size_t parameter_count() const override { return self_model_.parameter_count(); }
  std::optional<adaptation::Prediction> predict(std::span<const double> parameters) const override {
    return self_model_.predict(parameters);
  }

 private:
  MujocoHexapod model_;
  HexapodSelfModel self_model_;
};

// The candidate models of appendix D.3 at the self-model's physics, owning their template.
class OwnedModelFamily final : public self_modeling::ModelFamily {
 public:
  OwnedModelFamily() : candidates_(paper_hexapod()), family_(candidates_) {}
  std::vector<int> gene_levels() const override { return family_.gene_levels(); }
  self_modeling::ModelGenome initial_model() const override { return family_.initial_model(); }
  self_modeling::ModelGenome canonical(const self_modeling::ModelGenome& genome) const override {
    return family_.canonical(genome);
  }
  std::size_t action_count() const override { return family_.action_count(); }
  std::vector<std::optional<adaptation::Orientation>> predict(
      const self_modeling::ModelGenome& genome,
      std::span<const std::size_t> actions) const override {
    return family_.predict(genome, actions);
  }
  std::unique_ptr<adaptation::SelfModel> controller_model(
      const self_modeling::ModelGenome& genome) const override {
    return family_.controller_model(genome);
  }

 private:
  CandidateModels candidates_;
  HexapodModelFamily family_;
};

// The paper's cases (Fig. 7, section 4.5) and its design (sections 4.4-4.5): every algorithm
// on cases A-D, T-Resilience and local search on E-F, T-Resilience and predefined
// controllers on G, the reference gait everywhere.
struct Case {
  const char* title;
  std::vector<std::string> algorithms;
};
const std::vector<std::string> kFirstCases = {"t-resilience", "local-search", "policy-gradient",
                                              "self-modeling", "reference"};
const std::vector<std::string> kLegLostCases = {"t-resilience", "local-search", "reference"};
const std::map<char, Case> kCases = {
    {'A', {"Undamaged robot (case A)", kFirstCases}},
    {'B', {"Middle left leg not powered (case B)", kFirstCases}},
    {'C', {"Front right leg shortened by half (case C)", kFirstCases}},
    {'D', {"Hind right leg lost (case D)", kFirstCases}},
    {'E', {"Middle right leg lost (case E)", kLegLostCases}},
    {'F', {"Middle right and front left legs lost (case F)", kLegLostCases}},
    {'G', {"Middle legs blocked (case G)", {"t-resilience", "reference", "predefined"}}}};

class HexapodPlatform final : public platform::Platform,
                              public platform::OneLegActions,
                              public platform::Renderer {
 public:
  std::string name() const override { return kPlatformName; }
  std::string description() const override {
    return "the paper's hexapod (MuJoCo self-model, ODE robot)";
  }

  std::size_t parameter_count() const override { return kControllerParameters; }
  int levels() const override { return 5; }  // {0, 0.25, 0.5, 0.75, 1}
  adaptation::Parameters reference_controller() const override {
    const auto& p = reference_gait().parameters;
    return {p.begin(), p.end()};
  }
  void check_controller(std::span<const double> parameters) const override {
    to_controller(parameters);
  }
  std::string controller_text(std::span<const double> parameters) const override {
    return to_string(to_controller(parameters));
  }
  double trial_duration() const override { return kTrialDuration; }

  platform::Damage parse_damage(const std::string& text) const override {
    return platform_damage(hexapod::parse_damage(text));
  }
  platform::Damage damage_from_json(const json& j) const override {
    return platform_damage(hexapod::damage_from_json(j));
  }
  std::vector<std::string> candidate_damage_items() const override {
    std::vector<std::string> items;
    for (int leg = 0; leg < kLegs; ++leg) {
      items.push_back(fmt::format("lose:{}", leg));
      for (const char* kind : {"unpower", "block"}) {
        items.push_back(fmt::format("{}:{}", kind, leg));
        for (int joint = 0; joint < kJointsPerLeg; ++joint)
          items.push_back(fmt::format("{}:{}.j{}", kind, leg, joint));
      }
    }
    return items;
  }
  std::string damage_syntax() const override {
    return "A..G, none, lose:LEG, shorten:LEG.SEGMENT:F, unpower:LEG[.jJ], block:LEG[.jJ], "
           "joined by '+', or FILE.json";
  }
  std::vector<platform::NamedCase> named_cases() const override {
    std::vector<platform::NamedCase> cases;
    for (const char* name = kNamedCases; *name != '\0'; ++name)
      cases.push_back({std::string(1, *name), kCases.at(*name).title,
                       platform_damage(named_damage(*name)), kCases.at(*name).algorithms});
    return cases;
  }

  ordered_json self_model_settings() const override {
    ordered_json j = {{"engine", "mujoco"}};
    j.update(numbers_json(MujocoSettings{}, kSelfModelFields));
    return j;
  }
  ordered_json read_self_model_settings(const json& j, const std::string& what) const override {
    const core::FieldReader r(j, what, "self_model.");
    ordered_json canonical = {{"engine", "mujoco"}};
    canonical.update(numbers_json(read_numbers(r, "", kSelfModelFields), kSelfModelFields));
    return canonical;
  }
  std::unique_ptr<adaptation::SelfModel> self_model(
      const json& settings, const std::optional<platform::Damage>& damage) const override {
    const core::FieldReader r(settings, "the self-model's settings");
    return std::make_unique<OwnedSelfModel>(
        damage ? hexapod::damage_from_json(damage->json) : Damage{},
        read_numbers(r, "", kSelfModelFields));
  }
  std::string descriptor_text() const override { return "foot contacts, 6 x 100"; }
  std::optional<std::size_t> contact_feet() const override { return hexapod::kLegs; }

  platform::RobotSettings robot_settings() const override {
    return {SensorSpec{}.reset_time,
            {{"sensors", sensors_json(SensorSpec{})},
             {"physics", numbers_json(OdeSettings{}, kPhysicsFields)}}};
  }
  ordered_json robot_settings_json(const platform::RobotSettings& s) const override {
    return platform::settings_json("ode", s);
  }
  platform::RobotSettings read_robot_settings(const json& j,
                                              const std::string& what) const override {
    const core::FieldReader r(j, what, "robot.");
    return {
        r.get<double>("reset_time"),
        {{"sensors", sensors_json(read_sensor_spec(r, "sensors."))},
         {"physics", numbers_json(read_numbers(r, "physics.", kPhysicsFields), kPhysicsFields)}}};
  }
  platform::SimulatedRobot simulated_robot(const platform::RobotSpec& spec) const override {
    auto robot = std::make_unique<BuiltInRobot>(robot_of(spec));
    platform::SimulatedRobot simulated;
    simulated.actions = robot.get();
    simulated.robot = std::move(robot);
    return simulated;
  }
  platform::TrueTrial true_trial(const platform::RobotSpec& spec,
                                 std::span<const double> parameters,
                                 std::uint64_t trial_id) const override {
    const RobotParts r = robot_of(spec);
    GroundTruthLog log;
    SimulatedRobot robot(paper_hexapod(), r.damage, r.sensor_seed, log, r.sensors, r.physics);
    platform::TrueTrial truth;
    truth.estimate = robot.run(to_controller(parameters), trial_id).displacement;
    if (const auto* rollout = std::get_if<Rollout>(&log.last().outcome)) {
      truth.displacement = rollout->x_displacement;
      for (const PlanarPose& p : rollout->trajectory) truth.trajectory.push_back({p.x, p.y, p.yaw});
    }
    return truth;
  }
  ordered_json spec_json(const platform::RobotSpec& spec) const override {
    return platform::spec_json({{"engine", "ode"}}, spec);
  }
  platform::RobotSpec spec_from_json(const json& j) const override {
    const std::string what = "the robot's 'simulation'";
    if (!j.is_object()) throw core::InputError(what + " is not an object");
    if (j.value("engine", "") != "ode") throw core::InputError(what + " is not of the ODE hexapod");
    if (!j.contains("damage_json")) throw core::InputError(what + " has no 'damage_json'");
    const core::FieldReader r(j, what);
    platform::RobotSpec spec;
    spec.damage = damage_from_json(j["damage_json"]);
    spec.sensor_seed = r.get<std::uint64_t>("sensor_seed");
    spec.settings.reset_time = r.get<double>("sensors.reset_time");
    spec.settings.fields = {
        {"sensors", sensors_json(read_sensor_spec(r, "sensors."))},
        {"physics", numbers_json(read_numbers(r, "physics.", kPhysicsFields), kPhysicsFields)}};
    return spec;
  }
  std::string simulated_robot_name() const override { return "tres simulated hexapod (ODE)"; }

  const platform::OneLegActions* one_leg_actions() const override { return this; }
  std::shared_ptr<const platform::PublishedResults> published_results() const override {
    return koos_2013();
  }
  const platform::Renderer* renderer() const override { return this; }
  std::optional<platform::ModelFile> mujoco_model(const platform::Damage& damage) const override {
    // Compiling the model checks that MuJoCo accepts what we write.
    const hexapod::Damage d = hexapod::damage_from_json(damage.json);
    const bool servo_damage = std::ranges::any_of(d.legs, [](const LegDamage& leg) {
      return std::ranges::any_of(leg.joints,
                                 [](JointCondition c) { return c != JointCondition::working; });
    });
    return platform::ModelFile{
        "xml", MujocoHexapod(paper_hexapod(), d).mjcf(),
        servo_damage ? "unpowered and blocked joints are the servo loop's: the file marks them "
                       "with comments only"
                     : ""};
  }

  // One-leg actions (Fig. 14).
  std::size_t count() const override { return kActions; }
  std::string describe() const override {
    return fmt::format("the {} one-leg actions of the paper's Fig. 14", kActions);
  }
  std::string name(std::size_t action) const override {
    return action_name(static_cast<int>(action));
  }
  int leg(std::size_t action) const override {
    return one_leg_action(static_cast<int>(action)).leg;
  }
  std::vector<double> joint_targets(std::size_t action) const override {
    const auto targets = one_leg_action(static_cast<int>(action)).targets;
    return {targets.begin(), targets.end()};
  }
  std::optional<std::size_t> find(int leg, std::span<const double> targets) const override {
    const std::optional<int> id = one_leg_action_id(leg, targets);
    return id ? std::optional<std::size_t>(static_cast<std::size_t>(*id)) : std::nullopt;
  }
  double max_action_time() const override { return ActionSchedule{}.max_action_time; }
  std::unique_ptr<self_modeling::ModelFamily> candidate_models() const override {
    return std::make_unique<OwnedModelFamily>();
  }

  // Rendering.
  std::vector<std::filesystem::path> render_comparison(
      const std::filesystem::path& directory, const platform::RobotSpec& spec,
      std::span<const double> chosen) const override {
    const RobotParts r = robot_of(spec);
    return hexapod::render_comparison(directory, r.damage, r.physics, to_controller(chosen));
  }
};

}  // namespace

const platform::Platform& hexapod_platform() {
  static const HexapodPlatform platform;
  return platform;
}

}  // namespace tres::hexapod
