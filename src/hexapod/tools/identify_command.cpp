// tres identify: how often self-modeling's chosen model has the robot's damage right, scored
// by the harness from finished run directories (the damage is ground truth: the algorithm never
// saw it). A damaged leg is right when the model has it as the robot does: gone for a lost leg,
// present with the same motors off for an unpowered one; the model is right as a whole when,
// besides, every undamaged leg is there with its motors on.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "harness/run_format.hpp"
#include "hexapod/candidate_model.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/tools/commands.hpp"

namespace tres::hexapod::tools {

namespace {

struct LegScore {
  bool damaged = false, scored = false, right = false;
};

LegScore score_leg(const LegDamage& truth, const LegModel& model) {
  LegScore s;
  s.damaged = !(truth == LegDamage{});
  const bool unpowered_only = !truth.lost && truth.segment_scale == LegDamage{}.segment_scale &&
                              std::find(truth.joints.begin(), truth.joints.end(),
                                        JointCondition::blocked) == truth.joints.end();
  if (!s.damaged) {
    s.scored = true;
    s.right = model.tibia_present() &&
              std::count(model.motor_works.begin(), model.motor_works.end(), true) == kJointsPerLeg;
  } else if (truth.lost) {
    s.scored = true;
    s.right = !model.femur_present();
  } else if (unpowered_only) {
    s.scored = true;
    s.right = model.tibia_present();
    for (int j = 0; j < kJointsPerLeg; ++j)
      s.right = s.right && model.motor_works[j] == (truth.joints[j] == JointCondition::working);
  }
  return s;
}

std::string leg_text(const LegModel& l) {
  if (!l.femur_present()) return "gone";
  return fmt::format("femur x{:.2f} tibia x{:.2f} motors {}{}{}", l.femur, l.tibia,
                     l.motor_works[0] ? "on" : "off", l.motor_works[1] ? " on" : " off",
                     l.motor_works[2] ? " on" : " off");
}

void identify(const std::vector<std::string>& directories) {
  int runs = 0, damaged_right = 0, whole_right = 0;
  for (const std::string& directory : directories) {
    const harness::RunResult r = harness::read_result(directory);
    if (r.algorithm != "self-modeling")
      throw core::InputError(fmt::format("{}: a {} run; tres identify reads self-modeling runs",
                                         directory, r.algorithm));
    if (!r.details.contains(harness::kChosenModelField))
      throw core::InputError(fmt::format("{}: result.json has no chosen model", directory));
    const CandidateParameters model =
        candidate_from_genome(r.details[harness::kChosenModelField].get<std::vector<int>>());
    const Damage truth = parse_damage(r.damage);
    bool damaged_ok = true, whole_ok = true, any_scored = false;
    std::string legs;
    for (int leg = 0; leg < kLegs; ++leg) {
      const LegScore s = score_leg(truth.legs[leg], model.legs[leg]);
      if (s.damaged) {
        any_scored = any_scored || s.scored;
        damaged_ok = damaged_ok && s.scored && s.right;
        legs += fmt::format("  leg {} ({}): {}", leg, s.right ? "right" : "wrong",
                            leg_text(model.legs[leg]));
      }
      whole_ok = whole_ok && s.scored && s.right;
    }
    if (!any_scored) {
      fmt::print("{}  {}  not scored: only lost and unpowered legs are\n", directory, r.damage);
      continue;
    }
    ++runs;
    damaged_right += damaged_ok;
    whole_right += whole_ok;
    fmt::print("{}  {}  budget {}  damaged leg {}  whole model {}{}\n", directory, r.damage,
               r.budget.value_or("-"), damaged_ok ? "right" : "wrong", whole_ok ? "right" : "wrong",
               legs);
  }
  fmt::print("{} runs: damaged leg right in {}, whole model right in {}\n", runs, damaged_right,
             whole_right);
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto directories = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "How often self-modeling's chosen model has the damage right (the harness scores it with "
      "the run's damage, which the algorithm never saw)");
  cmd->add_option("runs", *directories, "Finished self-modeling run directories")->required();
  cmd->callback([directories] { identify(*directories); });
}

}  // namespace tres::hexapod::tools
