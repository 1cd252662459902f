#pragma once
// The robots a `tres adapt` run can use, and the simulated robot `tres robot-server` serves.
// The built-in simulated robot, or a remote robot over the protocol (src/protocol). Ground
// truth can be scored only on a simulated robot the harness can build again: the built-in
// one, or a server whose hello declares it is the simulated hexapod ("simulation", below).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "app/adapt.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/ode_robot.hpp"
#include "hexapod/simulated_robot.hpp"
#include "protocol/server.hpp"

namespace tres::app {

// Everything that makes a simulated robot what it is: building one again from this gives the
// same readings and the same ground truth, trial id by trial id.
struct SimulatedRobotSpec {
  hexapod::Damage damage;
  std::uint64_t sensor_seed = 0;
  hexapod::SensorSpec sensors;
  hexapod::OdeSettings physics;
};

// The numbers of the robot's sensors and physics, by the names config.json and the
// simulated server's hello give them (reset_time is placed by each file itself).
template <class Spec>
struct NumberField {
  const char* name;
  double Spec::*field;
};
inline constexpr NumberField<hexapod::SensorSpec> kSensorFields[] = {
    {"noise_sd", &hexapod::SensorSpec::noise_sd},
    {"relative_noise_sd", &hexapod::SensorSpec::relative_noise_sd},
    {"lost_tilt", &hexapod::SensorSpec::lost_tilt}};
inline constexpr NumberField<hexapod::OdeSettings> kPhysicsFields[] = {
    {"timestep", &hexapod::OdeSettings::timestep},
    {"contact_slip", &hexapod::OdeSettings::contact_slip},
    {"contact_erp", &hexapod::OdeSettings::contact_erp},
    {"contact_cfm", &hexapod::OdeSettings::contact_cfm},
    {"world_erp", &hexapod::OdeSettings::world_erp},
    {"world_cfm", &hexapod::OdeSettings::world_cfm}};
nlohmann::ordered_json sensors_json(const hexapod::SensorSpec& sensors);  // without reset_time
nlohmann::ordered_json physics_json(const hexapod::OdeSettings& physics);

SimulatedRobotSpec simulated_robot_spec(const AdaptConfig& config);  // the built-in robot's
// The one way a simulated robot is built from its spec; its trials' ground truth goes to
// `truth`, which only harnesses read.
std::unique_ptr<hexapod::SimulatedRobot> build_simulated_robot(const SimulatedRobotSpec& spec,
                                                               hexapod::GroundTruthLog& truth);
// The "simulation" object of a simulated server's hello, and back (core::InputError naming
// the field when it is malformed).
nlohmann::ordered_json simulation_json(const SimulatedRobotSpec& spec);
SimulatedRobotSpec simulation_from_json(const nlohmann::json& json);

// The simulated hexapod as a protocol::RobotService: each trial runs on a fresh
// SimulatedRobot (a world per trial, noise from the sensor seed and the trial id), so its
// answers do not depend on the order or number of clients.
class SimulatedRobotService final : public protocol::RobotService {
 public:
  explicit SimulatedRobotService(SimulatedRobotSpec spec, std::uint64_t run_seed);
  protocol::RobotHello describe() const override;
  protocol::TrialAnswer run_trial(const protocol::TrialRequest& request) override;
  // Fig. 14's actions only (one_leg_action.hpp), each on a fresh robot, read after the
  // default hexapod::ActionSchedule: the built-in robot's reading for the same action id.
  protocol::OneLegAnswer one_leg_action(const protocol::OneLegAction& request) override;

 private:
  SimulatedRobotSpec spec_;
  std::uint64_t run_seed_;
};

// What connects a run to a remote robot without being part of its outcome (not in
// config.json: a token is a secret).
struct RobotLinkOptions {
  std::optional<std::string> token;
  std::optional<double> reply_timeout;  // [s]
};

struct RunRobot {
  std::unique_ptr<adaptation::Robot> robot;
  // The same robot's one-leg actions (Bongard's self-modeling), owned by `robot`; nullptr
  // when it has none.
  adaptation::ActionRobot* actions = nullptr;
  // The robot ground truth is scored on; empty for a robot the harness cannot simulate.
  std::optional<SimulatedRobotSpec> truth;
  std::string description;  // one line for the run's header
};

// The run's robot: the built-in simulated one, or the remote robot of config.robot_address
// (connected, hellos exchanged). Throws core::InputError when a simulated server's damage is
// not the run's, std::runtime_error naming the run directory when the robot cannot be
// reached (the directory is left intact for --resume).
RunRobot make_robot(const AdaptConfig& config, const std::filesystem::path& dir,
                    const RobotLinkOptions& link);

// A key naming a new run for the robot's record (unique across runs and machines).
std::string new_robot_session();

}  // namespace tres::app
