#include "harness/robots.hpp"

#include <unistd.h>

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "harness/run_format.hpp"
#include "harness/version.hpp"
#include "protocol/remote_robot.hpp"

namespace tres::harness {
namespace {

using nlohmann::json;

// A remote robot behind the generic interfaces: gait trials, and one-leg actions when its
// hello declares them (the platform's actions sent as leg and joint targets).
class RemoteRobot final : public adaptation::Robot, public adaptation::ActionRobot {
 public:
  RemoteRobot(std::unique_ptr<protocol::RemoteRobot> remote, const platform::OneLegActions* actions)
      : remote_(std::move(remote)), actions_(actions) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    return remote_->trial(parameters, trial_id);
  }
  std::size_t action_count() const override { return actions_ ? actions_->count() : 0; }
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override {
    protocol::OneLegAction request;
    request.action_id = trial_id;
    request.leg = actions_->leg(action);
    request.joint_targets = actions_->joint_targets(action);
    const protocol::OneLegAnswer answer = remote_->one_leg_action(request);
    adaptation::ActionMeasurement m;
    if (answer.orientation) m.orientation = {answer.orientation->roll, answer.orientation->pitch};
    m.failure = answer.failure;
    m.duration = answer.duration;
    return m;
  }

 private:
  std::unique_ptr<protocol::RemoteRobot> remote_;
  const platform::OneLegActions* actions_;
};

std::unique_ptr<protocol::RemoteRobot> connect(const platform::Platform& platform,
                                               const RobotChoice& choice,
                                               const std::filesystem::path& dir,
                                               const RobotLinkOptions& link) {
  protocol::RemoteRobotOptions options;
  options.token = link.token;
  options.session = choice.session;
  options.client = fmt::format("tres {}", kVersion);
  options.request_log = dir / kRequestLogFile;
  options.trial_duration = platform.trial_duration();
  if (link.reply_timeout) options.reply_timeout = *link.reply_timeout;
  try {
    return std::make_unique<protocol::RemoteRobot>(protocol::parse_address(*choice.address),
                                                   options);
  } catch (const protocol::RobotLinkError& e) {
    throw std::runtime_error(fmt::format(
        "{}\nno trial was run in this session; continue the run with: tres adapt --resume {}",
        e.what(), dir.string()));
  }
}

}  // namespace

SimulatedRobotService::SimulatedRobotService(const platform::Platform& platform,
                                             platform::RobotSpec spec, std::uint64_t run_seed)
    : platform_(&platform), spec_(std::move(spec)), run_seed_(run_seed) {}

protocol::RobotHello SimulatedRobotService::describe() const {
  protocol::RobotHello hello;
  hello.robot = platform_->simulated_robot_name();
  hello.capabilities = {protocol::kGaitTrial};
  if (platform_->one_leg_actions()) hello.capabilities.push_back(protocol::kOneLegAction);
  hello.parameter_count = platform_->parameter_count();
  hello.trial_duration = platform_->trial_duration();
  json simulation = platform_->spec_json(spec_);
  simulation["run_seed"] = run_seed_;
  hello.message = {{"simulation", simulation}};
  return hello;
}

protocol::TrialAnswer SimulatedRobotService::run_trial(const protocol::TrialRequest& request) {
  const double duration = platform_->trial_duration();
  if (request.duration && std::abs(*request.duration - duration) > 1e-9)
    throw protocol::ServiceError(protocol::code::invalid_parameters,
                                 fmt::format("this simulated robot's trials last {} s, not {} s",
                                             duration, *request.duration));
  // A fresh robot: answers do not depend on the order of clients.
  const platform::SimulatedRobot robot = platform_->simulated_robot(spec_);
  protocol::TrialAnswer answer;
  answer.trial_id = request.trial_id;
  try {
    answer.measurement = robot.robot->trial(request.parameters, request.trial_id);
  } catch (const core::InputError& e) {
    throw protocol::ServiceError(protocol::code::invalid_parameters, e.what());
  }
  return answer;
}

protocol::OneLegAnswer SimulatedRobotService::one_leg_action(
    const protocol::OneLegAction& request) {
  const platform::OneLegActions* actions = platform_->one_leg_actions();
  const std::optional<std::size_t> action =
      actions ? actions->find(request.leg, request.joint_targets) : std::nullopt;
  if (!action)
    throw protocol::ServiceError(
        protocol::code::invalid_parameters,
        fmt::format("this simulated robot does {} (tres's own): leg {} with those joint targets "
                    "is not one of them",
                    actions ? "only " + actions->describe() : std::string("no one-leg actions"),
                    request.leg));
  if (request.duration)
    throw protocol::ServiceError(
        protocol::code::invalid_parameters,
        fmt::format("this simulated robot reads its one-leg actions on its own schedule (once the "
                    "body is still, at most {} s after the move): send no 'duration'",
                    actions->max_action_time()));
  const platform::SimulatedRobot robot = platform_->simulated_robot(spec_);
  const adaptation::ActionMeasurement m = robot.actions->act(*action, request.action_id);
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

RunRobot make_robot(const platform::Platform& platform, const RobotChoice& choice,
                    const std::filesystem::path& dir, const RobotLinkOptions& link) {
  RunRobot run;
  if (!choice.address) {
    platform::SimulatedRobot built_in = platform.simulated_robot(choice.spec);
    run.truth = choice.spec;
    run.actions = built_in.actions;
    run.robot = std::move(built_in.robot);
    run.description = fmt::format("the built-in {}", platform.simulated_robot_name());
    return run;
  }
  std::unique_ptr<protocol::RemoteRobot> remote = connect(platform, choice, dir, link);
  const protocol::RobotHello& hello = remote->hello();
  if (hello.parameter_count && *hello.parameter_count != platform.parameter_count())
    throw core::InputError(fmt::format(
        "the robot at {} takes {} parameters; the {} controller has {}", *choice.address,
        *hello.parameter_count, platform.name(), platform.parameter_count()));
  run.description = fmt::format("'{}' at {}", hello.robot, *choice.address);
  if (hello.message.contains("simulation")) {
    platform::RobotSpec spec = platform.spec_from_json(hello.message["simulation"]);
    if (spec.damage != choice.spec.damage)
      throw core::InputError(fmt::format(
          "the robot at {} is the simulated {} with damage {}, but this run's damage is {}: "
          "give tres robot-server the same --damage",
          *choice.address, platform.name(), spec.damage.text, choice.spec.damage.text));
    run.truth = spec;
  }
  const platform::OneLegActions* actions =
      hello.can(protocol::kOneLegAction) ? platform.one_leg_actions() : nullptr;
  auto robot = std::make_unique<RemoteRobot>(std::move(remote), actions);
  if (actions) run.actions = robot.get();
  run.robot = std::move(robot);
  return run;
}

}  // namespace tres::harness
