// tres adapt: an adaptation algorithm on the damaged simulated robot (src/app/adapt.hpp does
// the work).
#include <memory>

#include <fmt/format.h>

#include "app/adapt.hpp"
#include "app/adapt_algorithms.hpp"
#include "app/commands.hpp"

namespace tres::app {
namespace {

// Raw values from CLI11; only the options actually given become AdaptOptions fields.
struct AdaptArguments {
  std::string algorithm, budget, damage, preset, out, resume, controllers, robot, robot_token;
  double robot_timeout = 0;
  std::uint64_t seed = 1;
  long long population = 0, generations = 0, transfer_every = 0, threads = 0;
  long long trials = 0, iterations = 0, perturbations = 0;
  double reset_time = 0;
  bool render = false;
};

template <class T>
std::optional<T> given(const CLI::Option* option, const T& value) {
  return option->count() > 0 ? std::optional<T>(value) : std::nullopt;
}

}  // namespace

void add_adapt_command(CLI::App& app) {
  auto a = std::make_shared<AdaptArguments>();
  CLI::App* cmd = app.add_subcommand(
      "adapt",
      "Find a new gait for the damaged robot: T-Resilience (25 + 1 robot trials) or a compared "
      "algorithm (or continue a stopped run with --resume)");
  auto* algorithm = cmd->add_option("--algorithm", a->algorithm,
                                    fmt::format("{} [{}]", algorithm_names(), kAlgorithm));
  auto* budget = cmd->add_option(
      "--budget", a->budget,
      "tests: about 25 robot trials (local-search 25, policy-gradient 2 iterations = 30); time: "
      "about T-Resilience's running time (local-search 50, policy-gradient 4 iterations = 60); "
      "paper's Table 5 [tests]");
  auto* damage =
      cmd->add_option("--damage", a->damage,
                      "Damage of the robot: A..G, none, lose:LEG, shorten:LEG.SEGMENT:F, "
                      "unpower:LEG[.jJ], block:LEG[.jJ], joined by '+', or FILE.json");
  auto* seed =
      cmd->add_option("--seed", a->seed, "Seed of the run (algorithm and sensor noise) [1]");
  auto describe = [](const char* name) {
    const resilience::Params p = preset_params(name);
    return fmt::format("population {}, {} generations, a robot trial every {}", p.population,
                       p.generations, p.transfer_every);
  };
  auto* preset = cmd->add_option(
      "--preset", a->preset,
      fmt::format("t-resilience: paper: {} (the paper's set-up); quick: {} (about a "
                  "minute on two cores) [paper]",
                  describe("paper"), describe("quick")));
  auto* population =
      cmd->add_option("--population", a->population,
                      "t-resilience: population size (at least 4; overrides the preset)");
  auto* generations = cmd->add_option("--generations", a->generations,
                                      "t-resilience: generations (overrides the preset)");
  auto* transfer_every = cmd->add_option(
      "--transfer-every", a->transfer_every,
      "t-resilience: a robot trial every this many generations, 1..generations (overrides "
      "the preset)");
  auto* trials = cmd->add_option("--trials", a->trials,
                                 "local-search: robot trials in all (overrides the budget)");
  auto* iterations = cmd->add_option("--iterations", a->iterations,
                                     "policy-gradient: iterations (overrides the budget)");
  auto* perturbations = cmd->add_option("--perturbations", a->perturbations,
                                        "policy-gradient: perturbations per iteration [15]");
  auto* controllers = cmd->add_option(
      "--controllers", a->controllers,
      fmt::format("predefined: the controllers file (tres predefined learn) [{}, built in]",
                  kDefaultPredefinedFile));
  auto* threads = cmd->add_option("--threads", a->threads,
                                  "Worker threads (0: all cores; the result is the same)");
  auto* out = cmd->add_option("--out", a->out,
                              "Run directory, new or empty [runs/DAMAGE-SEED-YYYYmmdd-HHMMSS]");
  auto* resume = cmd->add_option("--resume", a->resume,
                                 "Continue the stopped run in DIR: its configuration comes from "
                                 "DIR/config.json, its finished trials from DIR/trials.jsonl");
  auto* reset_time = cmd->add_option("--reset-time", a->reset_time,
                                     "Robot time to put the robot back between trials [s] [10]");
  auto* robot = cmd->add_option("--robot", a->robot,
                                "A remote robot, tcp://HOST:PORT, speaking docs/robot-protocol.md "
                                "(e.g. tres robot-server) [the built-in simulated robot]");
  auto* robot_token = cmd->add_option("--robot-token", a->robot_token,
                                      "Shared token the remote robot requires (not stored; give "
                                      "it again with --resume)");
  auto* robot_timeout = cmd->add_option(
      "--robot-timeout", a->robot_timeout,
      "Seconds to wait for a remote robot's answer to a trial before reconnecting [600]");
  cmd->add_flag("--render", a->render,
                "Afterwards, draw the chosen gait next to the reference gait on the damaged robot: "
                "render.mp4 and render.png in the run directory");
  cmd->callback([=] {
    AdaptOptions o;
    o.algorithm = given(algorithm, a->algorithm);
    o.budget = given(budget, a->budget);
    o.damage = given(damage, a->damage);
    o.seed = given(seed, a->seed);
    o.preset = given(preset, a->preset);
    o.population = given(population, a->population);
    o.generations = given(generations, a->generations);
    o.transfer_every = given(transfer_every, a->transfer_every);
    o.trials = given(trials, a->trials);
    o.iterations = given(iterations, a->iterations);
    o.perturbations = given(perturbations, a->perturbations);
    o.controllers = given(controllers, a->controllers);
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

}  // namespace tres::app
