#pragma once
// The hexapod as the generic adaptation interfaces see it: the MuJoCo self-model as an
// adaptation::SelfModel, the simulated robot as an adaptation::Robot. The app binds the two
// worlds; neither src/adaptation nor src/hexapod knows of the other.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "adaptation/robot.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/rollout.hpp"
#include "hexapod/simulated_robot.hpp"

namespace tres::hexapod {

// Exactly 24 parameters in [0, 1] as a controller; throws core::InputError otherwise.
hexapod::Controller to_controller(std::span<const double> parameters);

// The 6 x 100 foot-contact matrix as 600 values 0 or 1, leg by leg (leg 0's 100 steps first).
std::vector<double> contact_descriptor(const hexapod::ContactMatrix& contacts);

// A trial's mean attitude (Rollout::mean_up) as the robot reports it.
adaptation::Attitude attitude(const std::array<double, 3>& mean_up);
// What a self-model predicts of a trial it simulated: the displacement, the contact matrix,
// whether the built-in sensors keep track, the mean attitude.
adaptation::Prediction prediction_of(const hexapod::Rollout& rollout);

// performance = forward displacement in the self-model (F_self); descriptor = the contact
// matrix; attitude = the body's mean attitude; a diverged simulation is no prediction.
class HexapodSelfModel final : public adaptation::SelfModel {
 public:
  explicit HexapodSelfModel(const hexapod::MujocoHexapod& model) : model_(&model) {}
  std::size_t parameter_count() const override { return hexapod::kControllerParameters; }
  std::optional<adaptation::Prediction> predict(std::span<const double> parameters) const override;

 private:
  const hexapod::MujocoHexapod* model_;
};

// The on-board reading of a trial as a measurement; the robot keeps ground truth to the
// GroundTruthLog its owner gave it, and this class has no way to reach it.
class HexapodRobot final : public adaptation::Robot {
 public:
  explicit HexapodRobot(hexapod::SimulatedRobot& robot) : robot_(&robot) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override;

 private:
  hexapod::SimulatedRobot* robot_;
};

}  // namespace tres::hexapod
