#pragma once
// The hexapod as Bongard's self-modeling sees it: the candidate MuJoCo models of appendix
// D.3 as a self_modeling::ModelFamily, the simulated robot's one-leg actions and
// accelerometer as an adaptation::ActionRobot, and the one entry point the harness calls.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "adaptation/robot.hpp"
#include "hexapod/candidate_model.hpp"
#include "hexapod/simulated_robot.hpp"
#include "self_modeling/self_modeling.hpp"

namespace tres::app {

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

// Progress of a run as lines on `out`: every action, the model search once per action
// period, the controller search every 100 generations, with the time since construction.
class SelfModelingPrinter final : public self_modeling::Observer {
 public:
  // Actions 1..journaled_actions were replayed from actions.jsonl: marked "(from journal)".
  explicit SelfModelingPrinter(std::FILE* out = stdout, std::size_t journaled_actions = 0);
  void on_action(const self_modeling::ActionRecord& a) override;
  void on_model_generation(const self_modeling::ModelGenerationReport& r) override;
  void on_controller_generation(const self_modeling::ControllerGenerationReport& r) override;

 private:
  double elapsed() const;
  std::FILE* out_;
  std::size_t journaled_actions_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The harness's entry: Algorithm 4 with the hexapod's candidate models. `action_robot` does
// the one-leg actions (trial ids 1..actions), `gait_robot` the final controller trial
// (trial id actions + 1); both must be the same damaged robot. The seed fixes the run
// whatever the number of threads.
self_modeling::Result run_self_modeling(const SelfModelingSettings& settings, std::uint64_t seed,
                                        adaptation::Robot& gait_robot,
                                        adaptation::ActionRobot& action_robot,
                                        self_modeling::Observer* observer = nullptr);

}  // namespace tres::app
