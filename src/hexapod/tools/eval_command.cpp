// tres eval: one controller on the self-model or on the simulated robot; --table: the
// reference gait on the robot in every named damage case (the paper's Table 2).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/error.hpp"
#include "core/whole_number_option.hpp"
#include "harness/adapt.hpp"
#include "harness/platform_tools.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "hexapod/platform/rollout_json.hpp"
#include "hexapod/simulated_robot.hpp"
#include "hexapod/tools/commands.hpp"
#include "hexapod/tools/platform_help.hpp"

namespace tres::hexapod::tools {

namespace {

using namespace tres::hexapod;

struct EvalOptions {
  std::string controller = "reference";
  std::string damage = "none";
  std::string on = "self-model";
  std::uint64_t seed = 1;
  bool json = false;
  bool table = false;
  std::string platform = kPlatformName;
};

std::string degrees(double radians) {
  return fmt::format("{:.0f} deg", radians * 180 / std::numbers::pi);
}

std::string duty_text(const Rollout& r) {
  std::string text;
  const auto duty = duty_factors(r.contacts);
  for (int leg = 0; leg < kLegs; ++leg) text += fmt::format("  {}:{:.2f}", leg, duty[leg]);
  return text;
}

nlohmann::json rollout_fields(const Rollout& r) {
  const auto duty = duty_factors(r.contacts);
  return {{"contacts", contacts_json(r.contacts)},
          {"duty_factors", std::vector<double>(duty.begin(), duty.end())},
          {"trajectory", trajectory_json(r)},
          {"fell", r.fell()},
          {"tipped_over", r.tipped_over},
          {"body_touched_ground", r.body_touched_ground},
          {"max_tilt", r.max_tilt},
          {"attitude", adaptation::attitude_json(attitude(r.mean_up))}};
}

void print_rollout(const Rollout& r) {
  fmt::print("  duty factor     {}\n", duty_text(r));
  fmt::print("  fell            {} (max tilt {}, body touched floor: {})\n",
             r.fell() ? "yes" : "no", degrees(r.max_tilt), r.body_touched_ground ? "yes" : "no");
  fmt::print("  final pose      x {:+.3f} m  y {:+.3f} m  yaw {}\n", r.trajectory.back().x,
             r.trajectory.back().y, degrees(r.trajectory.back().yaw));
  harness::print_attitude(attitude(r.mean_up));
}

const Rollout& rollout_or_throw(const RolloutOutcome& outcome, const char* engine) {
  if (const auto* d = std::get_if<Divergence>(&outcome))
    throw std::runtime_error(
        fmt::format("the {} simulation diverged at t = {:.2f} s ({}); there is "
                    "no displacement to report",
                    engine, d->time, d->reason));
  return std::get<Rollout>(outcome);
}

void eval_self_model(const Controller& controller, const EvalOptions& o) {
  const MujocoHexapod self_model(paper_hexapod());
  const Rollout& r = rollout_or_throw(self_model.simulate(controller), "self-model");
  if (o.json) {
    nlohmann::json out = rollout_fields(r);
    out["on"] = "self-model";
    out["displacement"] = r.x_displacement;
    out["controller"] = controller.parameters;
    fmt::print("{}\n", out.dump());
    return;
  }
  fmt::print("self-model (MuJoCo, undamaged), controller {}\n", to_string(controller));
  fmt::print("  displacement    {:+.3f} m in 3 s\n", r.x_displacement);
  print_rollout(r);
}

void eval_robot(const Controller& controller, const Damage& damage, const EvalOptions& o) {
  GroundTruthLog truth;
  SimulatedRobot robot(paper_hexapod(), damage, harness::sensor_seed_for(o.seed), truth);
  const OnboardReading reading = robot.run(controller, 0);
  const Rollout& r = rollout_or_throw(truth.last().outcome, "robot");
  if (o.json) {
    nlohmann::json out = rollout_fields(r);
    out["on"] = "robot";
    out["damage"] = to_string(damage);
    out["displacement"] =
        reading.displacement ? nlohmann::json(*reading.displacement) : nlohmann::json();
    if (!reading.displacement) out["lost_reason"] = reading.lost_reason;
    out["true_displacement"] = r.x_displacement;
    out["duration"] = reading.duration;
    out["controller"] = controller.parameters;
    fmt::print("{}\n", out.dump());
    return;
  }
  fmt::print("robot (ODE), damage {}, controller {}\n", to_string(damage), to_string(controller));
  if (reading.displacement)
    fmt::print("  estimate        {:+.3f} m (on-board)\n", *reading.displacement);
  else
    fmt::print("  estimate        lost ({})\n", reading.lost_reason);
  fmt::print("  ground truth    {:+.3f} m in 3 s\n", r.x_displacement);
  print_rollout(r);
}

void print_table(const EvalOptions& o) {
  const Controller gait = reference_gait();
  const double f_self =
      rollout_or_throw(MujocoHexapod(paper_hexapod()).simulate(gait), "self-model").x_displacement;
  nlohmann::json rows = nlohmann::json::array();
  if (!o.json) {
    fmt::print("Reference gait on the simulated robot, 3 s trials (the paper's Table 2).\n");
    fmt::print("Self-model (undamaged, MuJoCo): {:+.3f} m\n\n", f_self);
    fmt::print("{:<5} {:<28} {:>13} {:>10} {:>8} {:>6}\n", "case", "damage", "ground truth",
               "estimate", "% of A", "fell");
  }
  double case_a = 0;
  for (const char* name = kNamedCases; *name; ++name) {
    const Damage damage = named_damage(*name);
    GroundTruthLog truth;
    SimulatedRobot robot(paper_hexapod(), damage, harness::sensor_seed_for(o.seed), truth);
    const OnboardReading reading = robot.run(gait, 0);
    const Rollout& r = rollout_or_throw(truth.last().outcome, "robot");
    if (*name == 'A') case_a = r.x_displacement;
    const std::string estimate =
        reading.displacement ? fmt::format("{:+.3f}", *reading.displacement) : "lost";
    rows.push_back({{"case", std::string(1, *name)},
                    {"damage", to_string(damage)},
                    {"true_displacement", r.x_displacement},
                    {"displacement", reading.displacement ? nlohmann::json(*reading.displacement)
                                                          : nlohmann::json()},
                    {"fell", r.fell()}});
    if (!o.json)
      fmt::print("{:<5} {:<28} {:>+13.3f} {:>10} {:>7.0f}% {:>6}\n", *name, to_string(damage),
                 r.x_displacement, estimate, 100 * r.x_displacement / case_a,
                 r.fell() ? "yes" : "no");
  }
  if (o.json)
    fmt::print("{}\n", nlohmann::json{{"self_model_displacement", f_self}, {"cases", rows}}.dump());
}

void run_eval(const EvalOptions& o) {
  if (o.platform != kPlatformName)
    return harness::eval_on_platform(
        {o.platform, o.controller, o.damage, o.on, o.seed, o.json, o.table});
  if (o.table) return print_table(o);
  const Controller controller =
      to_controller(harness::platform_controller(hexapod_platform(), o.controller));
  const Damage damage = parse_damage(o.damage);
  if (o.on == "self-model") {
    if (!damage.none())
      throw core::InputError(
          "--damage applies to the robot only: the self-model is always the "
          "undamaged robot (use --on robot)");
    return eval_self_model(controller, o);
  }
  eval_robot(controller, damage, o);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Run one 3 s trial of a controller and report it");
  PlatformOptions described;
  described.controller =
      cmd->add_option("--controller", options->controller, controller_help(hexapod_help()))
          ->capture_default_str();
  described.damage =
      cmd->add_option("--damage", options->damage, harness::damage_option_help(hexapod_help()))
          ->capture_default_str();
  cmd->add_option("--on", options->on, "Where to run it")
      ->check(CLI::IsMember({"self-model", "robot"}))
      ->capture_default_str();
  cmd->add_option(
         "--seed", options->seed,
         "The run seed whose sensor noise to use (as tres adapt --seed: the same readings)")
      ->check(core::seed_number())
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "Print one JSON object instead of text");
  described.table = cmd->add_flag(
      "--table", options->table,
      "Reference gait on the robot in cases A-G, ground truth and estimate (Table 2)");
  auto* platform =
      cmd->add_option(
             "--platform", options->platform,
             "Another platform (a robot description: FILE.json or a shipped name such as "
             "quadruped), run through the platform interface; --damage then takes its names")
          ->capture_default_str();
  describe_chosen_platform(platform, described);
  cmd->callback([options] { run_eval(*options); });
}

}  // namespace tres::hexapod::tools
