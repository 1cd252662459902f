// tres robot-server: the simulated robot served over the robot protocol
// (docs/robot-protocol.md), so `tres adapt --robot tcp://HOST:PORT` runs against it exactly as
// it would against hardware.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/platform_option.hpp"
#include "core/error.hpp"
#include "core/whole_number_option.hpp"
#include "harness/adapt.hpp"
#include "harness/robots.hpp"
#include "platforms/platforms.hpp"
#include "protocol/server.hpp"

namespace tres::cli {

using namespace harness;

namespace {

struct RobotServerArguments {
  std::string platform = platforms::kDefaultPlatform, damage = "none", host = "127.0.0.1", token;
  std::uint64_t seed = 1;
  int port = 5555;
  std::optional<double> reset_time;  // default: the platform's
  std::size_t max_connections = protocol::ServerOptions{}.max_connections;
  double idle_timeout = protocol::ServerOptions{}.idle_timeout;
  double hello_timeout = protocol::ServerOptions{}.hello_timeout;
  std::string record;
  std::optional<double> realtime;  // hold each answer back for this many times its robot time
  bool quiet = false;
};

bool loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.starts_with("127.");
}

}  // namespace

void add_robot_server_command(CLI::App& app) {
  auto a = std::make_shared<RobotServerArguments>();
  CLI::App* cmd = app.add_subcommand(
      "robot-server",
      "Serve the simulated damaged robot over the robot protocol (docs/robot-protocol.md), for "
      "tres adapt --robot tcp://HOST:PORT");
  add_platform_option(*cmd, a->platform);
  cmd->add_option("--damage", a->damage, "Damage of the robot (same syntax as tres eval)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed,
                  "The run seed whose sensor noise to use: with the same seed as tres adapt, "
                  "the readings are the built-in robot's")
      ->check(core::seed_number())
      ->capture_default_str();
  cmd->add_option("--host", a->host, "Address to listen on (loopback unless told otherwise)")
      ->capture_default_str();
  cmd->add_option("--port", a->port, "Port to listen on; 0: a free one (printed)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  auto* token =
      cmd->add_option("--token", a->token, "Shared token every client's hello must carry");
  cmd->add_option_function<double>(
         "--reset-time", [a](const double& seconds) { a->reset_time = seconds; },
         "Robot time to put the robot back between trials [s] [the platform's: 10 for the hexapod]")
      ->check(CLI::Range(0.0, harness::kMaxResetTime));
  // Each client has a thread of its own: at most 1024.
  cmd->add_option("--max-connections", a->max_connections, "Clients served at once")
      ->check(core::whole_number<std::size_t>(1, 1024))
      ->capture_default_str();
  cmd->add_option("--idle-timeout", a->idle_timeout,
                  "Close a connection that sends no whole line for this long [s]; clients "
                  "reconnect")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--hello-timeout", a->hello_timeout,
                  "Close a connection that has not said hello this long after connecting [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--record", a->record,
                  "File keeping the record of answered trials and actions (appended, forced to "
                  "disk before each answer, read back at start): a restarted server still "
                  "answers repeats. Default: in memory only");
  cmd->add_option_function<double>(
         "--realtime", [a](const double& factor) { a->realtime = factor; },
         "Hold each answer back until F times its robot time (reset included) has passed, as a "
         "robot would take: 1 is real time. Default: answer as soon as simulated")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", a->quiet, "Do not log connections and trials to standard error");
  cmd->callback([a, token] {
    const platforms::Choice choice = platforms::choose(a->platform);
    const platform::Platform& platform = *choice;
    platform::RobotSpec spec;
    try {
      spec.damage = platform.parse_damage(a->damage);
    } catch (const core::InputError& e) {
      throw core::InputError(fmt::format("--damage '{}': {}", a->damage, e.what()));
    }
    spec.settings = platform.robot_settings();
    if (a->reset_time) {
      if (!std::isfinite(*a->reset_time) || *a->reset_time < 0)
        throw core::InputError(
            fmt::format("--reset-time must be a number of seconds >= 0 (got {})", *a->reset_time));
      spec.settings.reset_time = *a->reset_time;
    }
    spec.sensor_seed = sensor_seed_for(a->seed);
    SimulatedRobotService simulated(platform, spec, a->seed);
    std::optional<protocol::PacedService> paced;
    if (a->realtime) paced.emplace(simulated, *a->realtime);
    protocol::RobotService& service =
        paced ? static_cast<protocol::RobotService&>(*paced) : simulated;

    protocol::ServerOptions options;
    options.host = a->host;
    options.port = static_cast<std::uint16_t>(a->port);
    if (token->count() > 0) options.token = a->token;
    options.max_connections = a->max_connections;
    options.idle_timeout = a->idle_timeout;
    options.hello_timeout = a->hello_timeout;
    if (!a->record.empty()) options.record = a->record;
    options.log = a->quiet ? nullptr : stderr;
    protocol::Server server(service, options);
    if (!loopback(a->host) && !options.token)
      fmt::print(stderr,
                 "tres robot-server: warning: listening on {} without --token: anyone who can "
                 "reach this address can run trials\n",
                 a->host);
    // The first line of standard output says where to connect (tests read it for --port 0).
    fmt::print("listening on {}  (simulated {}, damage {}, seed {}{})\n",
               protocol::Address{a->host, server.port()}.text(), platform.name(), spec.damage.text,
               a->seed, a->realtime ? fmt::format(", {}x real time", *a->realtime) : "");
    std::fflush(stdout);
    if (options.record && !a->quiet)
      fmt::print(stderr, "tres robot-server: record file {}: answers read back: {}\n", a->record,
                 server.recorded());
    server.serve();
  });
}

}  // namespace tres::cli
