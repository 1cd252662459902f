// tres self-modeling: Bongard's self-modeling (paper appendix D.3) on the damaged simulated
// robot, for a quick manual check; prints progress and the result, writes no files.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <variant>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/thread_cap.hpp"
#include "core/whole_number_option.hpp"
#include "harness/adapt.hpp"
#include "harness/progress.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "hexapod/platform/self_modeling.hpp"
#include "hexapod/tools/commands.hpp"

namespace tres::hexapod::tools {

namespace {

struct Options {
  std::string damage, budget = "tests";
  std::uint64_t seed = 1;
  long long actions = 0, generations = 0, population = 0, controller_generations = 0,
            controller_population = 0, threads = 0;
  bool noise_free = false;
};

std::string describe_model(const self_modeling::ModelGenome& genome) {
  const hexapod::CandidateParameters c = hexapod::candidate_from_genome(genome);
  std::string text;
  for (int leg = 0; leg < hexapod::kLegs; ++leg) {
    const auto& l = c.legs[leg];
    text += fmt::format("  leg {}: femur x{:.2f} tibia x{:.2f} motors {}{}{}\n", leg, l.femur,
                        l.tibia, l.motor_works[0] ? "on" : "off", l.motor_works[1] ? " on" : " off",
                        l.motor_works[2] ? " on" : " off");
  }
  return text;
}

void run_command(const Options& o) {
  if (o.budget != "tests" && o.budget != "time")
    throw core::InputError("--budget must be tests or time, not " + o.budget);
  const hexapod::Damage damage = hexapod::parse_damage(o.damage);
  hexapod::SelfModelingSettings s = hexapod::self_modeling_settings(
      o.budget == "tests" ? self_modeling::Budget::tests : self_modeling::Budget::time);
  auto set = [](std::size_t& field, long long value, const char* name) {
    if (value < 0) throw core::InputError(fmt::format("{} must be positive", name));
    if (value > 0) field = static_cast<std::size_t>(value);
  };
  set(s.params.actions, o.actions, "--actions");
  set(s.params.generations_per_action, o.generations, "--generations");
  set(s.params.model_population, o.population, "--population");
  set(s.params.controller_generations, o.controller_generations, "--controller-generations");
  set(s.params.controller_population, o.controller_population, "--controller-population");
  self_modeling::validate(s.params);
  const core::ThreadCap threads_cap(o.threads);

  // The sensor noise of tres adapt's and tres eval's robot for the same seed.
  const std::uint64_t sensor_seed = harness::sensor_seed_for(o.seed);
  hexapod::GroundTruthLog truth;
  hexapod::SimulatedRobot robot(
      hexapod::paper_hexapod(), damage, sensor_seed, truth, {}, {},
      o.noise_free ? hexapod::AccelerometerSpec::ideal() : hexapod::AccelerometerSpec{});
  hexapod::HexapodRobot gait(robot);
  hexapod::HexapodActionRobot actions(robot, s.schedule);
  harness::SelfModelingPrinter progress(*hexapod::hexapod_platform().one_leg_actions());
  const auto start = std::chrono::steady_clock::now();
  const self_modeling::Result r = hexapod::run_self_modeling(s, o.seed, gait, actions, &progress);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  fmt::print("chosen model (mean squared error {:.3e} rad^2):\n{}", r.model_error,
             describe_model(r.model));
  fmt::print("controller {} : {:.3f} m in the model, robot estimate {}\n",
             fmt::join(r.controller, ","), r.self_performance,
             r.measurement.performance ? fmt::format("{:.3f} m", *r.measurement.performance)
                                       : r.measurement.lost_reason);
  // Ground truth, read here by the harness only, after the algorithm has finished.
  const auto* rollout = std::get_if<hexapod::Rollout>(&truth.last().outcome);
  fmt::print("true displacement {}\n", rollout ? fmt::format("{:.3f} m", rollout->x_displacement)
                                               : std::string("(diverged)"));
  fmt::print(
      "trials: {} actions + {} gait, robot time {:.0f} s; {} model predictions asked, {} "
      "simulated; {} controller evaluations; compute {:.1f} s\n",
      r.action_trials, r.gait_trials, r.robot_time, r.model_predictions, r.model_simulations,
      r.controller_evaluations, seconds);
}

}  // namespace

void add_self_modeling_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "self-modeling",
      "Bongard's self-modeling (paper appendix D.3) on the damaged simulated robot: prints "
      "progress and the result");
  cmd->add_option("--damage", o->damage, "The robot's damage, as for tres eval")->required();
  cmd->add_option("--budget", o->budget, "tests (25 actions, default) or time (11)");
  cmd->add_option("--seed", o->seed, "Seed of the run [1]")->check(core::seed_number());
  // Sizes up to about 100 times the paper's: beyond, a run would take days.
  cmd->add_option("--actions", o->actions, "Robot actions (overrides the budget)")
      ->check(core::whole_number<long long>(0, 1000));
  cmd->add_option("--generations", o->generations, "Model generations per action [80]")
      ->check(core::whole_number<long long>(0, 10000));
  cmd->add_option("--population", o->population, "Candidate models [36]")
      ->check(core::whole_number<long long>(0, 10000));
  cmd->add_option("--controller-generations", o->controller_generations,
                  "NSGA-II generations in the chosen model [1000]")
      ->check(core::whole_number<long long>(0, 100000));
  cmd->add_option("--controller-population", o->controller_population,
                  "NSGA-II population in the chosen model [100]")
      ->check(core::whole_number<long long>(0, 10000));
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores; same result)")
      ->check(core::whole_number<long long>(0, core::kMaxThreads));
  cmd->add_flag("--noise-free", o->noise_free, "An ideal accelerometer (no noise or offset)");
  cmd->callback([o] { run_command(*o); });
}

}  // namespace tres::hexapod::tools
