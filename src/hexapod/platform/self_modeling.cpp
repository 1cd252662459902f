#include "hexapod/platform/self_modeling.hpp"

#include <variant>

#include <fmt/format.h>

#include "core/error.hpp"
#include "hexapod/platform/bindings.hpp"

namespace tres::hexapod {
namespace {

// A chosen candidate as the controller optimization's self-model: F_self and foot contacts,
// as HexapodSelfModel gives them for the fixed self-model.
class CandidateSelfModel final : public adaptation::SelfModel {
 public:
  explicit CandidateSelfModel(hexapod::CandidateModel model) : model_(std::move(model)) {}
  std::size_t parameter_count() const override { return hexapod::kControllerParameters; }
  std::optional<adaptation::Prediction> predict(std::span<const double> parameters) const override {
    const hexapod::RolloutOutcome outcome = model_.simulate(to_controller(parameters));
    const auto* rollout = std::get_if<hexapod::Rollout>(&outcome);
    if (!rollout) return std::nullopt;
    return prediction_of(*rollout);
  }

 private:
  hexapod::CandidateModel model_;
};

}  // namespace

std::vector<int> HexapodModelFamily::gene_levels() const {
  return hexapod::candidate_gene_levels();
}

self_modeling::ModelGenome HexapodModelFamily::initial_model() const {
  return hexapod::nominal_candidate_genome();
}

self_modeling::ModelGenome HexapodModelFamily::canonical(
    const self_modeling::ModelGenome& genome) const {
  return hexapod::canonical_candidate_genome(genome);
}

std::vector<std::optional<adaptation::Orientation>> HexapodModelFamily::predict(
    const self_modeling::ModelGenome& genome, std::span<const std::size_t> actions) const {
  const std::vector<int> ids(actions.begin(), actions.end());
  std::vector<std::optional<adaptation::Orientation>> out;
  for (const auto& reading : models_->edit(hexapod::candidate_from_genome(genome)).predict(ids))
    out.push_back(reading ? std::optional(adaptation::Orientation{reading->roll, reading->pitch})
                          : std::nullopt);
  return out;
}

std::unique_ptr<adaptation::SelfModel> HexapodModelFamily::controller_model(
    const self_modeling::ModelGenome& genome) const {
  return std::make_unique<CandidateSelfModel>(
      models_->edit(hexapod::candidate_from_genome(genome)));
}

adaptation::ActionMeasurement HexapodActionRobot::act(std::size_t action, std::uint64_t trial_id) {
  hexapod::ActionReading reading = robot_->act(static_cast<int>(action), trial_id, schedule_);
  adaptation::ActionMeasurement m;
  if (reading.orientation) m.orientation = {reading.orientation->roll, reading.orientation->pitch};
  m.failure = std::move(reading.failure);
  m.duration = reading.duration;
  return m;
}

SelfModelingSettings self_modeling_settings(self_modeling::Budget budget) {
  SelfModelingSettings s;
  s.params = self_modeling::paper_params(budget);
  return s;
}

self_modeling::Result run_self_modeling(const SelfModelingSettings& settings, std::uint64_t seed,
                                        adaptation::Robot& gait_robot,
                                        adaptation::ActionRobot& action_robot,
                                        self_modeling::Observer* observer) {
  const hexapod::CandidateModels candidates(hexapod::paper_hexapod(), settings.mujoco,
                                            settings.schedule);
  const HexapodModelFamily family(candidates);
  return self_modeling::run(settings.params, family, action_robot, gait_robot, seed, observer);
}

}  // namespace tres::hexapod
