#pragma once
// A self-model used as the robot: each trial is one noise-free prediction (its performance;
// lost when the simulation failed). Appendix E of the paper validates the compared algorithms
// this way, with many more trials than a real robot allows.
#include <cstdint>
#include <span>

#include "adaptation/robot.hpp"

namespace tres::adaptation {

class SelfModelRobot final : public Robot {
 public:
  explicit SelfModelRobot(const SelfModel& model, double trial_duration = 0)
      : model_(&model), trial_duration_(trial_duration) {}
  Measurement trial(std::span<const double> parameters, std::uint64_t) override {
    Measurement m;
    m.duration = trial_duration_;
    if (const auto prediction = model_->predict(parameters)) {
      m.performance = prediction->performance;
      m.attitude = prediction->attitude;
    } else
      m.lost_reason = "the self-model's simulation failed";
    return m;
  }

 private:
  const SelfModel* model_;
  double trial_duration_;
};

}  // namespace tres::adaptation
