// tres identify: how often self-modeling's chosen model has the robot's damage right, scored
// from finished run directories (hexapod/identification.hpp).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "harness/run_format.hpp"
#include "hexapod/candidate_model.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/identification.hpp"
#include "hexapod/tools/commands.hpp"

namespace tres::hexapod::tools {

namespace {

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
    const ModelScore score = score_model(parse_damage(r.damage), model);
    if (!score.any_damaged_leg_scored) {
      fmt::print("{}  {}  not scored: only lost and unpowered legs are\n", directory, r.damage);
      continue;
    }
    std::string legs;
    for (int leg = 0; leg < kLegs; ++leg)
      if (score.legs[leg].damaged)
        legs += fmt::format("  leg {} ({}): {}", leg, score.legs[leg].right ? "right" : "wrong",
                            leg_text(model.legs[leg]));
    ++runs;
    damaged_right += score.damaged_legs_right;
    whole_right += score.whole_model_right;
    fmt::print("{}  {}  budget {}  damaged leg {}  whole model {}{}\n", directory, r.damage,
               r.budget.value_or("-"), score.damaged_legs_right ? "right" : "wrong",
               score.whole_model_right ? "right" : "wrong", legs);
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
