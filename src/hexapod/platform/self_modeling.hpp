#pragma once
// The hexapod as Bongard's self-modeling sees it: the candidate MuJoCo models of appendix
// D.3 as a self_modeling::ModelFamily, the simulated robot's one-leg actions and
// accelerometer as an adaptation::ActionRobot, and the one entry point the harness calls.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "adaptation/robot.hpp"
#include "hexapod/candidate_model.hpp"
#include "hexapod/simulated_robot.hpp"
#include "self_modeling/self_modeling.hpp"

namespace tres::hexapod {

class HexapodModelFamily final : public self_modeling::ModelFamily {
 public:
  explicit HexapodModelFamily(const hexapod::CandidateModels& models) : models_(&models) {}
  std::vector<int> gene_levels() const override;
  self_modeling::ModelGenome initial_model() const override;
  self_modeling::ModelGenome canonical(const self_modeling::ModelGenome& genome) const override;
  std::size_t action_count() const override { return hexapod::kActions; }
  std::vector<std::optional<adaptation::Orientation>> predict(
      const self_modeling::ModelGenome& genome,
      std::span<const std::size_t> actions) const override;
  std::unique_ptr<adaptation::SelfModel> controller_model(
      const self_modeling::ModelGenome& genome) const override;

 private:
  const hexapod::CandidateModels* models_;
};

// The robot's one-leg actions, read by its accelerometer; ground truth stays in the robot's
// GroundTruthLog, out of reach of this class.
class HexapodActionRobot final : public adaptation::ActionRobot {
 public:
  HexapodActionRobot(hexapod::SimulatedRobot& robot, hexapod::ActionSchedule schedule = {})
      : robot_(&robot), schedule_(schedule) {}
  std::size_t action_count() const override { return hexapod::kActions; }
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override;

 private:
  hexapod::SimulatedRobot* robot_;
  hexapod::ActionSchedule schedule_;
};

// Every setting of a self-modeling run, defaults in one place.
struct SelfModelingSettings {
  self_modeling::Params params;
  hexapod::MujocoSettings mujoco;    // the candidates' physics (the self-model's)
  hexapod::ActionSchedule schedule;  // timing of a one-leg action, robot and models alike
};
// The paper's settings for the budget (`tests`: 25 actions, `time`: 11).
SelfModelingSettings self_modeling_settings(self_modeling::Budget budget);

// Algorithm 4 with the hexapod's candidate models (for `tres self-modeling` and tests).
// `action_robot` does the one-leg actions (trial ids 1..actions), `gait_robot` the final controller
// trial (trial id actions + 1); both must be the same damaged robot. The seed fixes the run
// whatever the number of threads.
self_modeling::Result run_self_modeling(const SelfModelingSettings& settings, std::uint64_t seed,
                                        adaptation::Robot& gait_robot,
                                        adaptation::ActionRobot& action_robot,
                                        self_modeling::Observer* observer = nullptr);

}  // namespace tres::hexapod
