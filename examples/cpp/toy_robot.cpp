// T-Resilience on a toy robot of its own: a self-model and a damaged "real" robot of four
// parameters, through tres's generic interfaces (adaptation::SelfModel, adaptation::Robot).
// The self-model thinks every parameter helps; on the damaged robot a high first parameter
// makes it fall. T-Resilience learns which behaviours do not transfer and avoids them.
#include <cstdio>
#include <numeric>

#include "adaptation/robot.hpp"
#include "regression/linear_nu_svr.hpp"
#include "resilience/t_resilience.hpp"

namespace {

double self_model_walk(std::span<const double> p) {
  return std::accumulate(p.begin(), p.end(), 0.0);
}

class ToySelfModel final : public tres::adaptation::SelfModel {
 public:
  std::size_t parameter_count() const override { return 4; }
  std::optional<tres::adaptation::Prediction> predict(std::span<const double> p) const override {
    // The behaviour descriptor: what the robot does, here simply its parameters.
    return tres::adaptation::Prediction{self_model_walk(p), {p.begin(), p.end()}};
  }
};

class DamagedToyRobot final : public tres::adaptation::Robot {
 public:
  tres::adaptation::Measurement trial(std::span<const double> p, std::uint64_t) override {
    const double walked = p[0] > 0.5 ? -1.0 : self_model_walk(p);  // falls on its broken leg
    return {walked, "", 1.0};
  }
};

}  // namespace

int main() {
  tres::resilience::Params params;
  params.population = 20;
  params.generations = 40;
  params.transfer_every = 4;
  ToySelfModel self_model;
  DamagedToyRobot robot;
  tres::regression::LinearNuSvr regression;
  const tres::resilience::Result result =
      tres::resilience::run(params, self_model, robot, regression, /*seed=*/1);

  const std::vector<double> self_model_best(4, 1.0);
  const double naive = *robot.trial(self_model_best, 0).performance;
  std::printf(
      "T-Resilience: %zu trials, best %.2f on the damaged robot (trial %llu); the "
      "self-model's best gait walks %.2f on it\n",
      result.transfers.size(), result.best_measured.value_or(-1),
      static_cast<unsigned long long>(result.best_trial), naive);
  return result.best_measured.value_or(-1) > naive ? 0 : 1;
}
