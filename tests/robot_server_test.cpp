// tres adapt against a remote robot on loopback: the simulated robot served by the real
// server gives the built-in robot's result.json; an interrupted remote run resumes without
// running a trial twice; a robot the harness cannot simulate has no ground truth; and the
// Python example robot (examples/robot.py) speaks the protocol.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/error.hpp"
#include "harness/adapt.hpp"
#include "harness/robots.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "protocol/remote_robot.hpp"
#include "protocol/server.hpp"

namespace tres::harness {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json without_timing(json result) {
  for (const char* field : kTimingFields) result.erase(field);
  return result;
}

std::vector<json> journal(const fs::path& dir) {
  std::vector<json> entries;
  std::ifstream file(dir / "trials.jsonl");
  for (std::string line; std::getline(file, line);) {
    json entry = json::parse(line);
    // The checksums differ with the time and with the configuration (the robot's address).
    for (const char* field : {"time", "chain", "config"}) entry.erase(field);
    entries.push_back(entry);
  }
  return entries;
}

// The simulated robot of `tres robot-server --damage DAMAGE --seed SEED`, in process.
struct SimulatedServer {
  SimulatedServer(const std::string& damage, std::uint64_t seed)
      : service(hexapod::hexapod_platform(), spec(damage, seed), seed), server(service, {}) {
    server.start();
  }
  static platform::RobotSpec spec(const std::string& damage, std::uint64_t seed) {
    const platform::Platform& hexapod = hexapod::hexapod_platform();
    return {hexapod.parse_damage(damage), sensor_seed_for(seed), hexapod.robot_settings()};
  }
  std::string address() const { return fmt::format("tcp://127.0.0.1:{}", server.port()); }
  SimulatedRobotService service;
  protocol::Server server;
};

// Stops the run: before the k+1-th trial reaches the robot, or just after it answered
// (the answer then never reaches the journal, as when the process dies at that moment).
class Interrupt final : public adaptation::Robot {
 public:
  Interrupt(adaptation::Robot& inner, std::size_t limit, bool after_answer)
      : inner_(&inner), limit_(limit), after_answer_(after_answer) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    if (calls_++ < limit_) return inner_->trial(parameters, trial_id);
    if (after_answer_) inner_->trial(parameters, trial_id);
    throw std::runtime_error("simulated crash");
  }

 private:
  adaptation::Robot* inner_;
  std::size_t limit_, calls_ = 0;
  bool after_answer_;
};

AdaptHooks quiet() {
  AdaptHooks hooks;
  hooks.progress = nullptr;
  return hooks;
}

AdaptHooks interrupt(std::size_t limit, bool after_answer) {
  AdaptHooks hooks = quiet();
  hooks.decorate_robot = [=](adaptation::Robot& inner) {
    return std::make_unique<Interrupt>(inner, limit, after_answer);
  };
  return hooks;
}

class RemoteAdaptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        fmt::format("tres-remote-{}-{}",
                    ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  // As tests/adapt_test.cpp: population 8, 12 generations, a trial every 4 (3 + 1 trials).
  AdaptOptions tiny(const std::string& name, std::optional<std::string> robot) const {
    AdaptOptions o;
    o.damage = "C";
    o.seed = 3;
    o.set("--population", 8);
    o.set("--generations", 12);
    o.set("--transfer-every", 4);
    o.out = (root_ / name).string();
    o.robot = robot;
    return o;
  }
  static AdaptOptions resume(const fs::path& dir) {
    AdaptOptions o;
    o.resume = dir.string();
    return o;
  }
  fs::path root_;
};

// (A remote run overlaps its trials unless told otherwise: the built-in run is told to.)
TEST_F(RemoteAdaptTest, TheServedSimulatedRobotGivesTheBuiltInResult) {
  AdaptOptions local = tiny("built-in", std::nullopt);
  local.set("--overlap", std::string("on"));
  const AdaptOutcome built_in = run_adapt(local, quiet());
  SimulatedServer server("C", 3);
  const AdaptOutcome remote = run_adapt(tiny("remote", server.address()), quiet());
  EXPECT_EQ(without_timing(remote.result), without_timing(built_in.result));
  EXPECT_EQ(journal(remote.directory), journal(built_in.directory));
  EXPECT_TRUE(remote.result["true_displacement"].is_number());  // scored on a local twin
  EXPECT_EQ(server.server.requests_run(), 4u);
  const json config = json::parse(std::ifstream(remote.directory / "config.json"));
  EXPECT_EQ(config["remote_robot"]["address"], server.address());
  EXPECT_FALSE(config["remote_robot"]["session"].get<std::string>().empty());
}

// Bongard's self-modeling on a remote robot: the served robot's one-leg actions read what the
// built-in robot's do, bit for bit; an action that is not one of Fig. 14's is refused.
TEST_F(RemoteAdaptTest, TheServedSimulatedRobotDoesTheBuiltInOneLegActions) {
  SimulatedServer server("D", 3);
  AdaptOptions local = tiny("local", std::nullopt), served = tiny("served", server.address());
  local.damage = served.damage = "D";
  fs::create_directories(root_ / "local");
  fs::create_directories(root_ / "served");
  const RunRobot built_in = make_robot(new_run_config(local), root_ / "local", {});
  const RunRobot remote = make_robot(new_run_config(served), root_ / "served", {});
  ASSERT_TRUE(built_in.actions);
  ASSERT_TRUE(remote.actions);
  const std::pair<std::size_t, std::uint64_t> actions[] = {{0, 1}, {7, 2}, {16, 3}, {35, 4}};
  for (const auto& [action, id] : actions) {
    const adaptation::ActionMeasurement a = built_in.actions->act(action, id);
    const adaptation::ActionMeasurement b = remote.actions->act(action, id);
    ASSERT_TRUE(a.orientation && b.orientation) << a.failure << b.failure;
    EXPECT_EQ(b.orientation->roll, a.orientation->roll) << "action " << action;
    EXPECT_EQ(b.orientation->pitch, a.orientation->pitch) << "action " << action;
    EXPECT_EQ(b.duration, a.duration);
  }
  EXPECT_EQ(server.server.requests_run(), 4u);

  protocol::RemoteRobotOptions options;
  options.session = "not-fig-14";
  protocol::RemoteRobot robot(protocol::parse_address(server.address()), options);
  protocol::OneLegAction odd;
  odd.action_id = 1;
  odd.leg = 2;
  odd.joint_targets = {0.1, 0.2, 0.3};
  try {
    robot.one_leg_action(odd);
    FAIL() << "an action outside Fig. 14 was run";
  } catch (const protocol::RobotLinkError& e) {
    EXPECT_EQ(e.fault(), protocol::RobotLinkError::Fault::refused_request);
    EXPECT_NE(std::string(e.what()).find("Fig. 14"), std::string::npos) << e.what();
  }
}

TEST_F(RemoteAdaptTest, AnInterruptedRemoteRunResumesWithoutRunningATrialTwice) {
  SimulatedServer server("C", 3);
  const AdaptOutcome uninterrupted = run_adapt(tiny("whole", server.address()), quiet());
  const std::size_t whole_runs = server.server.requests_run();
  ASSERT_EQ(whole_runs, 4u);

  // Stopped after trial 2 was journaled, and again when trial 3 had run but its answer had
  // not reached the journal: on resume the robot answers trial 3 from its record.
  const fs::path dir = root_ / "stopped";
  EXPECT_THROW(run_adapt(tiny("stopped", server.address()), interrupt(2, false)),
               std::runtime_error);
  EXPECT_EQ(server.server.requests_run(), whole_runs + 2);
  EXPECT_THROW(run_adapt(resume(dir), interrupt(0, true)), std::runtime_error);
  EXPECT_EQ(server.server.requests_run(), whole_runs + 3);
  EXPECT_EQ(journal(dir).size(), 2u);
  const AdaptOutcome resumed = run_adapt(resume(dir), quiet());
  EXPECT_EQ(server.server.requests_run(), whole_runs + 4) << "trial 3 ran twice";
  EXPECT_EQ(resumed.replayed, 2u);
  EXPECT_EQ(without_timing(resumed.result), without_timing(uninterrupted.result));
}

TEST_F(RemoteAdaptTest, ARobotThatIsNotThereStopsTheRunAndLeavesItResumable) {
  std::string address;
  {
    SimulatedServer gone("C", 3);
    address = gone.address();
  }
  try {
    run_adapt(tiny("nowhere", address), quiet());
    FAIL() << "ran without a robot";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("connection refused"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(root_ / "nowhere" / "config.json"));
  EXPECT_FALSE(fs::exists(root_ / "nowhere" / "result.json"));
}

TEST_F(RemoteAdaptTest, ASimulatedServerWithAnotherDamageIsRefused) {
  SimulatedServer server("B", 3);
  try {
    run_adapt(tiny("mismatch", server.address()), quiet());
    FAIL() << "accepted a robot with another damage";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--damage"), std::string::npos) << e.what();
  }
  EXPECT_EQ(server.server.requests_run(), 0u);
}

TEST_F(RemoteAdaptTest, BadRobotOptionsAreRefused) {
  AdaptOptions o = tiny("bad", "127.0.0.1:5555");
  EXPECT_THROW(run_adapt(o, quiet()), core::InputError);
  o = tiny("bad", "tcp://127.0.0.1:5555");
  o.reset_time = 5;
  EXPECT_THROW(run_adapt(o, quiet()), core::InputError);
  o = tiny("bad", "tcp://127.0.0.1:5555");
  o.robot_timeout = 0;
  EXPECT_THROW(run_adapt(o, quiet()), core::InputError);
  EXPECT_FALSE(fs::exists(root_ / "bad"));
}

// A robot the harness cannot simulate: its trials are measured, its ground truth unknown.
// With `one_leg_actions` it also moves single legs, but its accelerometer never reads.
class OpaqueRobot final : public protocol::RobotService {
 public:
  explicit OpaqueRobot(bool one_leg_actions = false) : one_leg_actions_(one_leg_actions) {}
  protocol::RobotHello describe() const override {
    protocol::RobotHello hello;
    hello.robot = "opaque";
    hello.capabilities = {protocol::kGaitTrial};
    if (one_leg_actions_) hello.capabilities.push_back(protocol::kOneLegAction);
    hello.parameter_count = 24;
    return hello;
  }
  protocol::TrialAnswer run_trial(const protocol::TrialRequest& request) override {
    protocol::TrialAnswer answer;
    answer.measurement = {.performance = request.parameters[0] + 0.01 * request.trial_id,
                          .duration = 12.0};
    return answer;
  }
  protocol::OneLegAnswer one_leg_action(const protocol::OneLegAction& request) override {
    protocol::OneLegAnswer answer;
    answer.action_id = request.action_id;
    answer.failure = "accelerometer not mounted";
    answer.duration = 4.0;
    return answer;
  }

 private:
  bool one_leg_actions_;
};

TEST_F(RemoteAdaptTest, SelfModelingNeedsARobotWithOneLegActions) {
  OpaqueRobot without;
  protocol::Server server(without, {});
  server.start();
  AdaptOptions o;
  o.algorithm = "self-modeling";
  o.damage = "B";
  o.set("--preset", "quick");
  o.out = (root_ / "sm").string();
  o.robot = fmt::format("tcp://127.0.0.1:{}", server.port());
  try {
    run_adapt(o, quiet());
    FAIL() << "self-modeling ran on a robot without one-leg actions";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs one-leg actions"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  EXPECT_EQ(server.requests_run(), 0u);
  EXPECT_FALSE(fs::exists(root_ / "sm" / "trials.jsonl"));
  EXPECT_FALSE(fs::exists(root_ / "sm" / "actions.jsonl"));
}

TEST_F(RemoteAdaptTest, AFailedReadingOfARemoteRobotReachesTheAlgorithmAsAFailure) {
  OpaqueRobot with(/*one_leg_actions=*/true);
  protocol::Server server(with, {});
  server.start();
  fs::create_directories(root_ / "sm");
  const RunRobot robot =
      make_robot(new_run_config(tiny("sm", fmt::format("tcp://127.0.0.1:{}", server.port()))),
                 root_ / "sm", {});
  ASSERT_TRUE(robot.actions);
  const adaptation::ActionMeasurement m = robot.actions->act(7, 1);
  EXPECT_FALSE(m.orientation);
  EXPECT_EQ(m.failure, "accelerometer not mounted");
  EXPECT_EQ(m.duration, 4.0);
}

// A one-leg action that ran but whose answer never reached the journal (the process died in
// between) is answered from the robot's record on resume, not run again.
TEST_F(RemoteAdaptTest, AnActionWhoseAnswerWasLostIsNotRunAgain) {
  SimulatedServer server("D", 3);
  AdaptOptions o = tiny("sm", server.address());
  o.damage = "D";
  const AdaptConfig config = new_run_config(o);
  const fs::path dir = root_ / "sm";
  fs::create_directories(dir);
  adaptation::ActionMeasurement lost;
  {
    const RunRobot robot = make_robot(config, dir, {});
    adaptation::JournaledActionRobot journal(*robot.actions, dir / "actions.jsonl", "a run");
    journal.act(4, 1);
    journal.act(13, 2);
    lost = robot.actions->act(25, 3);  // ran; its answer never reached the journal
  }
  EXPECT_EQ(server.server.requests_run(), 3u);
  const RunRobot robot = make_robot(config, dir, {});  // the resumed process
  adaptation::JournaledActionRobot journal(*robot.actions, dir / "actions.jsonl", "a run");
  journal.act(4, 1);
  journal.act(13, 2);
  const adaptation::ActionMeasurement third = journal.act(25, 3);
  EXPECT_EQ(server.server.requests_run(), 3u) << "action 3 ran twice";
  EXPECT_EQ(journal.replayed(), 2u);
  EXPECT_EQ(journal.recorded(), 1u);
  ASSERT_TRUE(third.orientation && lost.orientation);
  EXPECT_EQ(third.orientation->pitch, lost.orientation->pitch);
}

TEST_F(RemoteAdaptTest, ARealRobotHasNoGroundTruth) {
  OpaqueRobot robot;
  protocol::Server server(robot, {});
  server.start();
  const AdaptOutcome run =
      run_adapt(tiny("real", fmt::format("tcp://127.0.0.1:{}", server.port())), quiet());
  EXPECT_TRUE(run.result["true_displacement"].is_null());
  EXPECT_TRUE(run.result["reference_true_displacement"].is_null());
  EXPECT_TRUE(run.result["measured_displacement"].is_number());
  EXPECT_DOUBLE_EQ(run.result["robot_time_s"].get<double>(), 4 * 12.0);
}

// ---------------------------------------------------------------------------------------
// examples/robot.py

class PythonRobot {
 public:
  PythonRobot() {
    // TRES_SOURCE_DIR, not __FILE__: ccache may compile with relative paths.
    const fs::path script = fs::path(TRES_SOURCE_DIR) / "examples/robot.py";
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      ::close(out[0]);
      ::execlp("python3", "python3", script.c_str(), "--port", "0", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(out[1]);
    stdout_ = ::fdopen(out[0], "r");
    char line[256] = {};
    if (!std::fgets(line, sizeof line, stdout_)) return;  // did not start: port_ stays 0
    const std::string text = line;
    const std::size_t colon = text.rfind(':');
    if (text.starts_with("listening on tcp://") && colon != std::string::npos)
      port_ = static_cast<std::uint16_t>(std::stoi(text.substr(colon + 1)));
  }
  ~PythonRobot() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
    if (stdout_) std::fclose(stdout_);
  }
  std::uint16_t port() const { return port_; }

 private:
  pid_t pid_ = -1;
  std::FILE* stdout_ = nullptr;
  std::uint16_t port_ = 0;
};

TEST(PythonExampleRobot, SpeaksTheProtocol) {
  PythonRobot python;
  ASSERT_NE(python.port(), 0) << "examples/robot.py did not start (is python3 installed?)";
  protocol::RemoteRobotOptions options;
  options.session = "python-test";
  options.trial_duration = 3.0;
  protocol::RemoteRobot robot({"127.0.0.1", python.port()}, options);
  EXPECT_EQ(robot.hello().robot, "example robot (fake walk)");
  EXPECT_EQ(robot.hello().parameter_count, 24u);
  std::vector<double> parameters(24, 0.0);
  for (int trial = 1; trial <= 3; ++trial) {
    parameters[trial] = 1.0;  // its fake walk: sum of (i + 1) p_i, over 100
    double expected = 0;
    for (std::size_t i = 0; i < parameters.size(); ++i) expected += (i + 1) * parameters[i] / 100;
    const adaptation::Measurement m = robot.trial(parameters, trial);
    ASSERT_TRUE(m.performance) << m.lost_reason;
    EXPECT_NEAR(*m.performance, expected, 1e-12);
    EXPECT_DOUBLE_EQ(m.duration, 13.0);
    EXPECT_EQ(robot.last_readings()["fake_walk"], true);
  }
  // Repeated from another connection of the same session: answered from its record.
  protocol::RemoteRobot again({"127.0.0.1", python.port()}, options);
  again.trial(parameters, 3);
  EXPECT_EQ(again.replayed(), 1u);
  // Its refusals are protocol errors the client names.
  try {
    again.trial(std::vector<double>(5, 0.5), 4);
    ADD_FAILURE() << "5 parameters accepted";
  } catch (const protocol::RobotLinkError& e) {
    EXPECT_EQ(e.fault(), protocol::RobotLinkError::Fault::refused_request) << e.what();
    EXPECT_NE(std::string(e.what()).find("invalid_parameters"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tres::harness
