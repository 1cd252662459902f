// tres validate: measurements that justify the physics set-up (docs/self-model.md).
//   timestep     the self-model's answer against a fine reference step
//   reality-gap  the self-model against the undamaged simulated robot (ground truth)
#include <chrono>
#include <memory>
#include <vector>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/thread_cap.hpp"
#include "core/whole_number_option.hpp"
#include "harness/platform_tools.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/ode_robot.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "hexapod/tools/commands.hpp"
#include "stats/descriptive.hpp"

namespace tres::hexapod::tools {

namespace {

using namespace tres::hexapod;

struct ValidateOptions {
  int controllers = 200;
  std::uint64_t seed = 1;
  int threads = 0;
  double reference_step = 0.0005;
  std::vector<double> steps{0.010, 0.005, 0.0025, 0.001};
  std::string engine = "mujoco";  // validate timestep: mujoco (the self-model) | ode (the robot)
  hexapod::MujocoSettings model;
  std::vector<double> gap_steps{hexapod::MujocoSettings{}.timestep};
  std::vector<double> gap_gains{hexapod::MujocoSettings{}.servo_velocity_gain};
  std::string platform = kPlatformName;  // reality-gap: another platform's, generically
};

struct Sample {
  std::vector<double> displacement;
  std::vector<bool> fell;
};

// Trials of `count` random controllers; a diverged trial is an error, not a number.
template <class Engine>
Sample displacements(const Engine& engine, const ValidateOptions& o, double* seconds) {
  Sample result{std::vector<double>(o.controllers), std::vector<bool>(o.controllers)};
  std::vector<std::string> failures(o.controllers);
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(0, o.controllers, [&](int i) {
    const RolloutOutcome outcome = engine.simulate(random_controller(core::derive_seed(o.seed, i)));
    if (const auto* d = std::get_if<Divergence>(&outcome))
      failures[i] = d->reason;
    else {
      result.displacement[i] = std::get<Rollout>(outcome).x_displacement;
      result.fell[i] = std::get<Rollout>(outcome).fell();
    }
  });
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (int i = 0; i < o.controllers; ++i)
    if (!failures[i].empty())
      throw std::runtime_error(fmt::format("random controller {} diverged: {}", i, failures[i]));
  return result;
}

// Correlation over all trials, and over those upright in both samples: a robot that tips
// over is a chaotic event, which one step size may see and another not.
struct Agreement {
  double all = 0, upright = 0, mean_abs_diff = 0;
  int fell_in_one = 0;
};

Agreement agreement(const Sample& a, const Sample& b) {
  Agreement result;
  std::vector<double> upright_a, upright_b;
  for (std::size_t i = 0; i < a.displacement.size(); ++i) {
    result.mean_abs_diff += std::abs(a.displacement[i] - b.displacement[i]) / a.displacement.size();
    result.fell_in_one += a.fell[i] != b.fell[i];
    if (a.fell[i] || b.fell[i]) continue;
    upright_a.push_back(a.displacement[i]);
    upright_b.push_back(b.displacement[i]);
  }
  result.all = stats::pearson(a.displacement, b.displacement);
  result.upright = stats::pearson(upright_a, upright_b);
  return result;
}

// The engine `o.engine` names, at `step`.
template <class Run>
auto with_engine(const ValidateOptions& o, double step, Run run) {
  if (o.engine == "ode") {
    OdeSettings s;
    s.timestep = step;
    return run(OdeHexapod(paper_hexapod(), {}, s));
  }
  MujocoSettings s = o.model;
  s.timestep = step;
  return run(MujocoHexapod(paper_hexapod(), {}, s));
}

void validate_timestep(const ValidateOptions& o) {
  if (o.engine == "ode" && (o.model.armature != MujocoSettings{}.armature ||
                            o.model.servo_velocity_gain != MujocoSettings{}.servo_velocity_gain))
    throw core::InputError(
        "--armature and --servo-gain set the self-model's servo (MuJoCo); the robot's (--engine "
        "ode) is ODE's hinge motor, which has neither");
  double seconds = 0;
  auto sample = [&](double step) {
    return with_engine(o, step,
                       [&](const auto& engine) { return displacements(engine, o, &seconds); });
  };
  const Sample reference = sample(o.reference_step);
  const double default_step =
      o.engine == "ode" ? OdeSettings{}.timestep : MujocoSettings{}.timestep;
  fmt::print("{} time step against a {} ms reference, {} random controllers\n",
             o.engine == "ode" ? "robot (ODE)"
                               : fmt::format("self-model (MuJoCo, servo gain {}, armature {})",
                                             o.model.servo_velocity_gain, o.model.armature),
             o.reference_step * 1000, o.controllers);
  fmt::print("{:>9} {:>11} {:>16} {:>14} {:>13} {:>13}\n", "step (ms)", "correlation",
             "upright in both", "mean |diff| m", "fell in one", "ms/trial wall");
  fmt::print("{:>9} {:>11} {:>16} {:>14} {:>13} {:>13.2f}\n", o.reference_step * 1000, "-", "-",
             "-", "-", 1000 * seconds / o.controllers);
  for (double step : o.steps) {
    const Agreement a = agreement(sample(step), reference);
    fmt::print("{:>9} {:>11.4f} {:>16.4f} {:>14.4f} {:>13} {:>13.2f}{}\n", step * 1000, a.all,
               a.upright, a.mean_abs_diff, a.fell_in_one, 1000 * seconds / o.controllers,
               step == default_step ? "   <- default" : "");
  }
}

void validate_reality_gap(const ValidateOptions& o) {
  double robot_seconds = 0;
  const Sample robot = displacements(OdeHexapod(paper_hexapod(), {}), o, &robot_seconds);
  fmt::print(
      "reality gap: self-model (MuJoCo, armature {}) against the undamaged robot (ODE, ground "
      "truth), {} random controllers; robot {:.1f} ms/trial wall, mean displacement {:+.4f} m\n",
      o.model.armature, o.controllers, 1000 * robot_seconds / o.controllers,
      stats::mean(robot.displacement));
  fmt::print("{:>9} {:>6} {:>11} {:>16} {:>14} {:>13} {:>13}\n", "step (ms)", "gain", "correlation",
             "upright in both", "mean |diff| m", "fell in one", "ms/trial wall");
  for (double step : o.gap_steps)
    for (double gain : o.gap_gains) {
      MujocoSettings s = o.model;
      s.timestep = step;
      s.servo_velocity_gain = gain;
      double seconds = 0;
      const Sample self = displacements(MujocoHexapod(paper_hexapod(), {}, s), o, &seconds);
      const Agreement a = agreement(self, robot);
      fmt::print("{:>9} {:>6} {:>11.4f} {:>16.4f} {:>14.4f} {:>13} {:>13.2f}\n", step * 1000, gain,
                 a.all, a.upright, a.mean_abs_diff, a.fell_in_one, 1000 * seconds / o.controllers);
    }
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
    sub->add_option("--seed", o->seed, "Seed of the random controllers")
        ->check(core::seed_number())
        ->capture_default_str();
    sub->add_option("--threads", o->threads, "Worker threads (0: all cores)")
        ->check(core::whole_number<int>(0, core::kMaxThreads));
    sub->add_option("--armature", o->model.armature, "Self-model servo armature [kg.m^2]")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  };
  auto with_threads = [o](void (*run)(const ValidateOptions&)) {
    return [o, run] {
      const core::ThreadCap threads_cap(o->threads);
      run(*o);
    };
  };
  CLI::App* step = cmd->add_subcommand("timestep", "Self-model answer against a fine time step");
  common(step);
  step->add_option("--reference-step", o->reference_step, "Reference step [s]")
      ->capture_default_str();
  step->add_option("--engine", o->engine, "mujoco (the self-model) | ode (the robot)")
      ->check(CLI::IsMember({"mujoco", "ode"}))
      ->capture_default_str();
  step->add_option("--servo-gain", o->model.servo_velocity_gain,
                   "Self-model servo velocity gain [N.m.s/rad]")
      ->capture_default_str();
  step->add_option("--steps", o->steps, "Steps to compare [s], comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  step->callback(with_threads(validate_timestep));
  CLI::App* gap = cmd->add_subcommand("reality-gap", "Self-model against the undamaged robot");
  common(gap);
  gap->add_option("--steps", o->gap_steps, "Self-model steps [s], comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  gap->add_option("--gains", o->gap_gains, "Self-model servo gains, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  gap->add_option("--platform", o->platform,
                  "Another platform (a robot description: FILE.json or a shipped name): its "
                  "self-model against its simulated robot, through the platform interface; "
                  "--steps, --gains and --armature are the hexapod's")
      ->capture_default_str();
  gap->callback([o, hexapod = with_threads(validate_reality_gap)] {
    if (o->platform == kPlatformName) return hexapod();
    harness::reality_gap_on_platform({o->platform, o->controllers, o->seed, o->threads});
  });
}

}  // namespace tres::hexapod::tools
