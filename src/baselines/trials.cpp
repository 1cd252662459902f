#include "baselines/trials.hpp"

#include <algorithm>
#include <stdexcept>

namespace tres::baselines {

bool better(const std::optional<double>& candidate, const std::optional<double>& incumbent) {
  if (!candidate) return false;
  return !incumbent || *candidate > *incumbent;
}

adaptation::Parameters random_controller(std::size_t parameter_count, int levels, core::Rng& rng) {
  if (levels < 2) throw std::invalid_argument("random_controller: levels must be at least 2");
  adaptation::Parameters controller(parameter_count);
  for (double& value : controller)
    value = static_cast<double>(rng.below(static_cast<std::uint64_t>(levels))) / (levels - 1);
  return controller;
}

adaptation::Parameters perturbation(std::span<const double> controller, double step,
                                    core::Rng& rng) {
  adaptation::Parameters perturbed(controller.begin(), controller.end());
  for (double& value : perturbed) {
    const double deviation = (static_cast<double>(rng.below(3)) - 1.0) * step;  // -step, 0, +step
    value = std::clamp(value + deviation, 0.0, 1.0);
  }
  return perturbed;
}

const Trial& TrialRecorder::run(const adaptation::Parameters& parameters) {
  Trial trial;
  trial.trial_id = result_.trials.size() + 1;
  trial.parameters = parameters;
  trial.measurement = robot_->trial(parameters, trial.trial_id);
  result_.robot_time += trial.measurement.duration;
  trial.new_best = better(trial.measurement.performance, result_.best_measured);
  if (trial.new_best || result_.trials.empty()) {
    result_.best = parameters;
    result_.best_trial = trial.trial_id;
    if (trial.new_best) result_.best_measured = trial.measurement.performance;
  }
  result_.trials.push_back(std::move(trial));
  if (observer_) observer_->on_trial(result_.trials.back());
  return result_.trials.back();
}

Result TrialRecorder::finish() && {
  return std::move(result_);
}

Result try_controllers(adaptation::Robot& robot,
                       const std::vector<adaptation::Parameters>& controllers, Observer* observer) {
  if (controllers.empty()) throw std::invalid_argument("try_controllers: no controller to try");
  TrialRecorder recorder(robot, observer);
  for (const adaptation::Parameters& controller : controllers) recorder.run(controller);
  return std::move(recorder).finish();
}

}  // namespace tres::baselines
