#pragma once
// The robots a `tres adapt` run can use, and the simulated robot `tres robot-server` serves:
// the platform's simulated robot, or a remote robot over the protocol (src/protocol). Ground
// truth can be scored only on a simulated robot the harness can build again: the built-in
// one, or a server whose hello declares it is a simulated robot ("simulation", below).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "adaptation/robot.hpp"
#include "platform/platform.hpp"
#include "protocol/server.hpp"

namespace tres::harness {

// A platform's simulated robot as a protocol::RobotService: each trial runs on a fresh robot
// (noise from the sensor seed and the trial id), so its answers do not depend on the order or
// number of clients.
class SimulatedRobotService final : public protocol::RobotService {
 public:
  SimulatedRobotService(const platform::Platform& platform, platform::RobotSpec spec,
                        std::uint64_t run_seed);
  protocol::RobotHello describe() const override;
  protocol::TrialAnswer run_trial(const protocol::TrialRequest& request) override;
  // The platform's one-leg actions only, each on a fresh robot: the built-in robot's reading
  // for the same action id.
  protocol::OneLegAnswer one_leg_action(const protocol::OneLegAction& request) override;

 private:
  const platform::Platform* platform_;
  platform::RobotSpec spec_;
  std::uint64_t run_seed_;
};

// What connects a run to a remote robot without being part of its outcome (not in
// config.json: a token is a secret).
struct RobotLinkOptions {
  std::optional<std::string> token;
  std::optional<double> reply_timeout;  // [s]
};

// A robot of the caller's, run in the same process instead of the built-in one (e.g. a robot
// written in Python). config.json records its name, so that a resume asks for it again; the
// harness cannot simulate it, so its runs have no ground truth.
struct OwnRobot {
  std::shared_ptr<adaptation::Robot> robot;
  std::string name;  // one line: what the robot is
};

struct RunRobot {
  std::unique_ptr<adaptation::Robot> robot;
  // The same robot's one-leg actions (Bongard's self-modeling), owned by `robot`; nullptr
  // when it has none.
  adaptation::ActionRobot* actions = nullptr;
  // The robot ground truth is scored on; empty for a robot the harness cannot simulate.
  std::optional<platform::RobotSpec> truth;
  std::string description;  // one line for the run's header
};

// Where a run's robot is: the platform's simulated robot of `spec`, or a remote robot.
struct RobotChoice {
  platform::RobotSpec spec;            // the built-in robot's, and the run's damage
  std::optional<std::string> address;  // tcp://HOST:PORT; empty: the built-in robot
  std::string session;                 // the run's key in the remote robot's record
};

// The run's robot (connected and hellos exchanged when remote). Throws core::InputError when
// a simulated server's damage is not the run's, std::runtime_error naming the run directory
// when the robot cannot be reached (the directory is left intact for --resume).
RunRobot make_robot(const platform::Platform& platform, const RobotChoice& choice,
                    const std::filesystem::path& dir, const RobotLinkOptions& link);

// A key naming a new run for the robot's record (unique across runs and machines).
std::string new_robot_session();

}  // namespace tres::harness
