// tres validate: measurements that justify the physics set-up (docs/self-model.md).
//   timestep     the self-model's answer against a fine reference step
//   reality-gap  the self-model against the undamaged simulated robot (ground truth)
#include <chrono>
#include <memory>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/ode_robot.hpp"
#include "stats/descriptive.hpp"

namespace tres::app {
namespace {

using namespace tres::hexapod;

struct ValidateOptions {
  int controllers = 200;
  std::uint64_t seed = 1;
  int threads = 0;
  double reference_step = 0.0005;
  std::vector<double> steps{0.010, 0.005, 0.0025, 0.001};
};

// Displacements of `count` random controllers; a diverged trial is an error, not a number.
template <class Engine>
std::vector<double> displacements(const Engine& engine, const ValidateOptions& o, double* seconds) {
  std::vector<double> result(o.controllers);
  std::vector<std::string> failures(o.controllers);
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(0, o.controllers, [&](int i) {
    const RolloutOutcome outcome = engine.simulate(random_controller(core::derive_seed(o.seed, i)));
    if (const auto* d = std::get_if<Divergence>(&outcome))
      failures[i] = d->reason;
    else
      result[i] = std::get<Rollout>(outcome).x_displacement;
  });
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (int i = 0; i < o.controllers; ++i)
    if (!failures[i].empty())
      throw std::runtime_error(fmt::format("random controller {} diverged: {}", i, failures[i]));
  return result;
}

void validate_timestep(const ValidateOptions& o) {
  double seconds = 0;
  MujocoSettings fine;
  fine.timestep = o.reference_step;
  const std::vector<double> reference = displacements(MujocoHexapod(paper_hexapod(), {}, fine), o, &seconds);
  fmt::print("self-model time step against a {} ms reference, {} random controllers\n",
             o.reference_step * 1000, o.controllers);
  fmt::print("{:>10} {:>12} {:>14} {:>12}\n", "step (ms)", "correlation", "mean |diff| m", "ms/trial");
  fmt::print("{:>10} {:>12} {:>14} {:>12.2f}\n", o.reference_step * 1000, "1", "0",
             1000 * seconds / o.controllers * std::max(1, o.threads));
  for (double step : o.steps) {
    MujocoSettings s;
    s.timestep = step;
    const std::vector<double> values = displacements(MujocoHexapod(paper_hexapod(), {}, s), o, &seconds);
    double diff = 0;
    for (int i = 0; i < o.controllers; ++i) diff += std::abs(values[i] - reference[i]);
    fmt::print("{:>10} {:>12.4f} {:>14.4f} {:>12.2f}{}\n", step * 1000, stats::pearson(values, reference),
               diff / o.controllers, 1000 * seconds / o.controllers * std::max(1, o.threads),
               step == MujocoSettings{}.timestep ? "   <- default" : "");
  }
  fmt::print("(ms/trial is wall time x threads when --threads is given; wall time otherwise)\n");
}

void validate_reality_gap(const ValidateOptions& o) {
  double self_seconds = 0, robot_seconds = 0;
  const std::vector<double> self = displacements(MujocoHexapod(paper_hexapod()), o, &self_seconds);
  const std::vector<double> robot = displacements(OdeHexapod(paper_hexapod(), {}), o, &robot_seconds);
  double diff = 0;
  for (int i = 0; i < o.controllers; ++i) diff += std::abs(self[i] - robot[i]);
  fmt::print("reality gap: self-model (MuJoCo) against the undamaged robot (ODE, ground truth)\n");
  fmt::print("  random controllers   {}\n", o.controllers);
  fmt::print("  correlation          {:.4f}\n", stats::pearson(self, robot));
  fmt::print("  mean |difference|    {:.4f} m\n", diff / o.controllers);
  fmt::print("  mean displacement    self-model {:+.4f} m, robot {:+.4f} m\n", stats::mean(self),
             stats::mean(robot));
  fmt::print("  wall time            self-model {:.2f} s, robot {:.2f} s\n", self_seconds, robot_seconds);
}

}  // namespace

void add_validate_command(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "Measurements behind the physics set-up");
  cmd->require_subcommand(1);
  auto common = [o](CLI::App* sub) {
    sub->add_option("--controllers", o->controllers, "Number of random controllers")
        ->check(CLI::Range(2, 100000))
        ->capture_default_str();
    sub->add_option("--seed", o->seed, "Seed of the random controllers")->capture_default_str();
    sub->add_option("--threads", o->threads, "Worker threads (0: all cores)")
        ->check(CLI::NonNegativeNumber);
  };
  auto with_threads = [o](void (*run)(const ValidateOptions&)) {
    return [o, run] {
      std::unique_ptr<tbb::global_control> limit;
      if (o->threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, o->threads);
      run(*o);
    };
  };
  CLI::App* step = cmd->add_subcommand("timestep", "Self-model answer against a fine time step");
  common(step);
  step->add_option("--reference-step", o->reference_step, "Reference step [s]")->capture_default_str();
  step->add_option("--steps", o->steps, "Steps to compare [s], comma-separated")->delimiter(',')->capture_default_str();
  step->callback(with_threads(validate_timestep));
  CLI::App* gap = cmd->add_subcommand("reality-gap", "Self-model against the undamaged robot");
  common(gap);
  gap->callback(with_threads(validate_reality_gap));
}

}  // namespace tres::app
