#include "app/robots.hpp"

#include <unistd.h>

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "app/hexapod_bindings.hpp"
#include "app/self_modeling_bindings.hpp"
#include "core/clock.hpp"
#include "core/error.hpp"
#include "protocol/remote_robot.hpp"

#ifndef TRES_VERSION
#define TRES_VERSION "unknown"
#endif

namespace tres::app {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kSimulatedRobotName = "tres simulated hexapod (ODE)";
constexpr const char* kRequestLogFile = "robot-requests.jsonl";

// The built-in robot: the simulated robot behind the generic interfaces, gait trials and
// one-leg actions, its ground truth kept here unread (the harness scores it on a robot of
// its own, see ground_truth()).
class BuiltInRobot final : public adaptation::Robot, public adaptation::ActionRobot {
 public:
  BuiltInRobot(const SimulatedRobotSpec& s, const hexapod::ActionSchedule& schedule)
      : simulated_(build_simulated_robot(s, unread_truth_)),
        robot_(*simulated_),
        actions_(*simulated_, schedule) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    return robot_.trial(parameters, trial_id);
  }
  std::size_t action_count() const override { return actions_.action_count(); }
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override {
    return actions_.act(action, trial_id);
  }

 private:
  hexapod::GroundTruthLog unread_truth_;
  std::unique_ptr<hexapod::SimulatedRobot> simulated_;
  HexapodRobot robot_;
  HexapodActionRobot actions_;
};

// A remote robot behind the generic interfaces: gait trials, and one-leg actions when its
// hello declares them (Fig. 14's actions sent as leg and joint targets).
class RemoteHexapodRobot final : public adaptation::Robot, public adaptation::ActionRobot {
 public:
  explicit RemoteHexapodRobot(std::unique_ptr<protocol::RemoteRobot> remote)
      : remote_(std::move(remote)) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    return remote_->trial(parameters, trial_id);
  }
  std::size_t action_count() const override { return hexapod::kActions; }
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override {
    const hexapod::OneLegAction what = hexapod::one_leg_action(static_cast<int>(action));
    protocol::OneLegAction request;
    request.action_id = trial_id;
    request.leg = what.leg;
    request.joint_targets.assign(what.targets.begin(), what.targets.end());
    const protocol::OneLegAnswer answer = remote_->one_leg_action(request);
    adaptation::ActionMeasurement m;
    if (answer.orientation) m.orientation = {answer.orientation->roll, answer.orientation->pitch};
    m.failure = answer.failure;
    m.duration = answer.duration;
    return m;
  }

 private:
  std::unique_ptr<protocol::RemoteRobot> remote_;
};

double number_field(const json& j, const char* object, const char* name) {
  const json* node = &j;
  if (object) {
    if (!j.contains(object) || !j[object].is_object())
      throw core::InputError(fmt::format("the robot's 'simulation': no object '{}'", object));
    node = &j[object];
  }
  if (!node->contains(name) || !(*node)[name].is_number())
    throw core::InputError(fmt::format("the robot's 'simulation': '{}{}{}' is not a number",
                                       object ? object : "", object ? "." : "", name));
  return (*node)[name].get<double>();
}

}  // namespace

SimulatedRobotSpec simulated_robot_spec(const AdaptConfig& c) {
  return {c.damage, c.sensor_seed, c.sensors, c.physics};
}

std::unique_ptr<hexapod::SimulatedRobot> build_simulated_robot(const SimulatedRobotSpec& s,
                                                               hexapod::GroundTruthLog& truth) {
  return std::make_unique<hexapod::SimulatedRobot>(hexapod::paper_hexapod(), s.damage,
                                                   s.sensor_seed, truth, s.sensors, s.physics);
}

ordered_json sensors_json(const hexapod::SensorSpec& sensors) {
  ordered_json j;
  for (const auto& f : kSensorFields) j[f.name] = sensors.*f.field;
  return j;
}

ordered_json physics_json(const hexapod::OdeSettings& physics) {
  ordered_json j;
  for (const auto& f : kPhysicsFields) j[f.name] = physics.*f.field;
  return j;
}

ordered_json simulation_json(const SimulatedRobotSpec& s) {
  ordered_json sensors = sensors_json(s.sensors);
  sensors["reset_time"] = s.sensors.reset_time;
  return {{"engine", "ode"},
          {"damage", hexapod::to_string(s.damage)},
          {"damage_json", hexapod::to_json(s.damage)},
          {"sensor_seed", s.sensor_seed},
          {"sensors", sensors},
          {"physics", physics_json(s.physics)}};
}

SimulatedRobotSpec simulation_from_json(const json& j) {
  if (!j.is_object()) throw core::InputError("the robot's 'simulation' is not an object");
  if (j.value("engine", "") != "ode")
    throw core::InputError("the robot's 'simulation' is not of the ODE hexapod");
  SimulatedRobotSpec s;
  if (!j.contains("damage_json"))
    throw core::InputError("the robot's 'simulation' has no 'damage_json'");
  s.damage = hexapod::damage_from_json(j["damage_json"]);
  if (!j.contains("sensor_seed") || !j["sensor_seed"].is_number_unsigned())
    throw core::InputError("the robot's 'simulation': 'sensor_seed' is not a whole number");
  s.sensor_seed = j["sensor_seed"].get<std::uint64_t>();
  for (const auto& f : kSensorFields) s.sensors.*f.field = number_field(j, "sensors", f.name);
  s.sensors.reset_time = number_field(j, "sensors", "reset_time");
  for (const auto& f : kPhysicsFields) s.physics.*f.field = number_field(j, "physics", f.name);
  return s;
}

SimulatedRobotService::SimulatedRobotService(SimulatedRobotSpec spec, std::uint64_t run_seed)
    : spec_(std::move(spec)), run_seed_(run_seed) {}

protocol::RobotHello SimulatedRobotService::describe() const {
  protocol::RobotHello hello;
  hello.robot = kSimulatedRobotName;
  hello.capabilities = {protocol::kGaitTrial, protocol::kOneLegAction};
  hello.parameter_count = hexapod::kControllerParameters;
  hello.trial_duration = hexapod::kTrialDuration;
  json simulation = simulation_json(spec_);
  simulation["run_seed"] = run_seed_;
  hello.message = {{"simulation", simulation}};
  return hello;
}

protocol::TrialAnswer SimulatedRobotService::run_trial(const protocol::TrialRequest& request) {
  if (request.duration && std::abs(*request.duration - hexapod::kTrialDuration) > 1e-9)
    throw protocol::ServiceError(protocol::code::invalid_parameters,
                                 fmt::format("this simulated robot's trials last {} s, not {} s",
                                             hexapod::kTrialDuration, *request.duration));
  BuiltInRobot robot(spec_, {});  // a fresh robot: answers do not depend on the order of clients
  protocol::TrialAnswer answer;
  answer.trial_id = request.trial_id;
  try {
    answer.measurement = robot.trial(request.parameters, request.trial_id);
  } catch (const core::InputError& e) {
    throw protocol::ServiceError(protocol::code::invalid_parameters, e.what());
  }
  return answer;
}

protocol::OneLegAnswer SimulatedRobotService::one_leg_action(
    const protocol::OneLegAction& request) {
  const std::optional<int> action = hexapod::one_leg_action_id(request.leg, request.joint_targets);
  if (!action)
    throw protocol::ServiceError(
        protocol::code::invalid_parameters,
        fmt::format("this simulated robot does only the {} one-leg actions of the paper's Fig. 14 "
                    "(tres's own): leg {} with those joint targets is not one of them",
                    hexapod::kActions, request.leg));
  if (request.duration)
    throw protocol::ServiceError(
        protocol::code::invalid_parameters,
        fmt::format("this simulated robot reads its one-leg actions on its own schedule (once the "
                    "body is still, at most {} s after the move): send no 'duration'",
                    hexapod::ActionSchedule{}.max_action_time));
  BuiltInRobot robot(spec_, {});
  const adaptation::ActionMeasurement m =
      robot.act(static_cast<std::size_t>(*action), request.action_id);
  protocol::OneLegAnswer answer;
  answer.action_id = request.action_id;
  if (m.orientation)
    answer.orientation = protocol::Orientation{m.orientation->roll, m.orientation->pitch};
  answer.failure = m.failure;
  answer.duration = m.duration;
  return answer;
}

std::string new_robot_session() {
  std::random_device entropy;
  const std::uint64_t random = (static_cast<std::uint64_t>(entropy()) << 32) ^ entropy();
  return fmt::format("{}-{}-{:016x}", core::timestamp("%Y%m%dT%H%M%SZ", true), ::getpid(), random);
}

RunRobot make_robot(const AdaptConfig& config, const std::filesystem::path& dir,
                    const RobotLinkOptions& link) {
  RunRobot run;
  if (!config.robot_address) {
    run.truth = simulated_robot_spec(config);
    auto built_in = std::make_unique<BuiltInRobot>(*run.truth, config.self_modeling.schedule);
    run.actions = built_in.get();
    run.robot = std::move(built_in);
    run.description = "the built-in simulated robot (ODE)";
    return run;
  }
  protocol::RemoteRobotOptions options;
  options.token = link.token;
  options.session = config.robot_session;
  options.client = fmt::format("tres {}", TRES_VERSION);
  options.request_log = dir / kRequestLogFile;
  options.trial_duration = hexapod::kTrialDuration;
  if (link.reply_timeout) options.reply_timeout = *link.reply_timeout;
  std::unique_ptr<protocol::RemoteRobot> remote;
  try {
    remote = std::make_unique<protocol::RemoteRobot>(protocol::parse_address(*config.robot_address),
                                                     options);
  } catch (const protocol::RobotLinkError& e) {
    throw std::runtime_error(fmt::format(
        "{}\nno trial was run in this session; continue the run with: tres adapt --resume {}",
        e.what(), dir.string()));
  }
  const protocol::RobotHello& hello = remote->hello();
  if (hello.parameter_count && *hello.parameter_count != hexapod::kControllerParameters)
    throw core::InputError(
        fmt::format("the robot at {} takes {} parameters; the hexapod controller has {}",
                    *config.robot_address, *hello.parameter_count, hexapod::kControllerParameters));
  run.description = fmt::format("'{}' at {}", hello.robot, *config.robot_address);
  if (hello.message.contains("simulation")) {
    SimulatedRobotSpec spec = simulation_from_json(hello.message["simulation"]);
    if (hexapod::to_string(spec.damage) != hexapod::to_string(config.damage))
      throw core::InputError(fmt::format(
          "the robot at {} is the simulated hexapod with damage {}, but this run's damage is {}: "
          "give tres robot-server the same --damage",
          *config.robot_address, hexapod::to_string(spec.damage),
          hexapod::to_string(config.damage)));
    run.truth = spec;
  }
  auto robot = std::make_unique<RemoteHexapodRobot>(std::move(remote));
  if (hello.can(protocol::kOneLegAction)) run.actions = robot.get();
  run.robot = std::move(robot);
  return run;
}

}  // namespace tres::app
