// tres adapt: an adaptation algorithm on a platform's damaged robot (src/harness/adapt.hpp does
// the work). The algorithms' own options come from their declarations (AlgorithmOption).
#include <cstdint>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/algorithm_option.hpp"
#include "cli/commands.hpp"
#include "cli/platform_option.hpp"
#include "core/thread_cap.hpp"
#include "core/whole_number_option.hpp"
#include "harness/adapt.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/platform_tools.hpp"
#include "platforms/platforms.hpp"

namespace tres::cli {

using namespace harness;

namespace {

// Raw values from CLI11; only the options actually given become AdaptOptions fields.
struct AdaptArguments {
  std::string platform, algorithm, budget, damage, out, resume, robot, robot_token;
  double robot_timeout = 0;
  std::uint64_t seed = 1;
  long long threads = 0;
  double reset_time = 0;
  bool render = false;
  AdaptOptions given;  // the algorithm options, filled as CLI11 reads them
};

template <class T>
std::optional<T> given(const CLI::Option* option, const T& value) {
  return option->count() > 0 ? std::optional<T>(value) : std::nullopt;
}

// Every algorithm's own options, once each, with the algorithms that own them in the help.
void add_algorithm_options(CLI::App& cmd, const std::shared_ptr<AdaptArguments>& a) {
  for (const AlgorithmFlag& f : algorithm_flags()) {
    const std::string flag = f.option.flag;
    const std::string help = fmt::format("{}: {}", fmt::join(f.owners, ", "), f.option.help);
    add_algorithm_option(cmd, f.option, help,
                         [a, flag](OptionValue value) { a->given.set(flag, std::move(value)); });
  }
}

std::string damage_help(const std::string& platform) {
  return damage_option_help(platform_help(platform));
}

}  // namespace

void add_adapt_command(CLI::App& app) {
  auto a = std::make_shared<AdaptArguments>();
  CLI::App* cmd = app.add_subcommand(
      "adapt",
      "Find a new gait for the damaged robot: T-Resilience (25 + 1 robot trials) or a compared "
      "algorithm (or continue a stopped run with --resume)");
  auto* platform = add_platform_option(*cmd, a->platform);
  auto* algorithm = cmd->add_option("--algorithm", a->algorithm,
                                    fmt::format("{} [{}]", algorithm_names(), kAlgorithm));
  auto* budget = cmd->add_option(
      "--budget", a->budget,
      "tests: about 25 robot trials (local-search 25, policy-gradient 2 iterations = 30); time: "
      "about T-Resilience's running time (local-search 50, policy-gradient 4 iterations = 60); "
      "paper's Table 5 [tests]");
  auto* damage = cmd->add_option("--damage", a->damage, damage_help(platforms::kDefaultPlatform));
  // CLI11 runs the callback before it prints help: --help describes the chosen platform's
  // damage, whichever side of --help --platform stands.
  platform->each([damage](const std::string& name) { damage->description(damage_help(name)); });
  auto* seed =
      cmd->add_option("--seed", a->seed, "Seed of the run (algorithm and sensor noise) [1]")
          ->check(core::seed_number());
  add_algorithm_options(*cmd, a);
  auto* threads = cmd->add_option("--threads", a->threads,
                                  "Worker threads (0: all cores; the result is the same)")
                      ->check(core::whole_number<long long>(0, core::kMaxThreads));
  auto* out = cmd->add_option("--out", a->out,
                              "Run directory, new or empty [runs/DAMAGE-SEED-YYYYmmdd-HHMMSS]");
  auto* resume = cmd->add_option("--resume", a->resume,
                                 "Continue the stopped run in DIR: its configuration comes from "
                                 "DIR/config.json, its finished trials from DIR/trials.jsonl");
  auto* reset_time = cmd->add_option(
      "--reset-time", a->reset_time,
      fmt::format("Robot time to put the robot back between trials, 0 to {} [s] [the "
                  "platform's: 10 for the hexapod]",
                  kMaxResetTime));
  auto* robot = cmd->add_option("--robot", a->robot,
                                "A remote robot, tcp://HOST:PORT, speaking docs/robot-protocol.md "
                                "(e.g. tres robot-server) [the built-in simulated robot]");
  auto* robot_token = cmd->add_option("--robot-token", a->robot_token,
                                      "Shared token the remote robot requires (not stored; give "
                                      "it again with --resume)");
  auto* robot_timeout = cmd->add_option(
      "--robot-timeout", a->robot_timeout,
      fmt::format("Seconds to wait for a remote robot's answer to a trial before reconnecting, "
                  "at most {} [600]",
                  kMaxRobotTimeout));
  cmd->add_flag("--render", a->render,
                "Afterwards, draw the chosen gait next to the reference gait on the damaged robot: "
                "render.mp4 and render.png in the run directory");
  cmd->callback([=] {
    AdaptOptions o = a->given;
    o.platform = given(platform, a->platform);
    o.algorithm = given(algorithm, a->algorithm);
    o.budget = given(budget, a->budget);
    o.damage = given(damage, a->damage);
    o.seed = given(seed, a->seed);
    o.reset_time = given(reset_time, a->reset_time);
    o.out = given(out, a->out);
    o.resume = given(resume, a->resume);
    o.threads = threads->count() > 0 ? a->threads : 0;
    o.robot = given(robot, a->robot);
    o.robot_token = given(robot_token, a->robot_token);
    o.robot_timeout = given(robot_timeout, a->robot_timeout);
    o.render = a->render;
    run_adapt(o);
  });
}

}  // namespace tres::cli
