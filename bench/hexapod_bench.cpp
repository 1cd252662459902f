// Cost of one 3 s trial in each engine (ms per trial is the "Time" column) and of the settings
// the defaults replaced, measured in the same run for a ratio that the machine's load does not
// distort much (run with --benchmark_enable_random_interleaving=true and repetitions); and of a
// candidate model's predictions, self-modeling's unit of work.
#include <benchmark/benchmark.h>

#include <numeric>
#include <vector>

#include "hexapod/candidate_model.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/ode_robot.hpp"

namespace tres::hexapod {
namespace {

template <class Engine>
void trial(benchmark::State& state, const Engine& engine) {
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(engine.simulate(random_controller(seed++)));
  state.SetItemsProcessed(state.iterations());
}

// The self-model and the robot every result was measured with before 2026-12-18 (6 ms step,
// armature 0.003; a 1 ms ODE step): the baselines of the ratios in docs/self-model.md.
constexpr MujocoSettings kEarlierSelfModel{
    .timestep = 0.006, .servo_velocity_gain = 0.5, .armature = 0.003};
constexpr double kEarlierRobotStep = 0.001;

void BM_SelfModelTrial(benchmark::State& state) {
  trial(state, MujocoHexapod(paper_hexapod()));
}
void BM_SelfModelTrialBefore(benchmark::State& state) {
  trial(state, MujocoHexapod(paper_hexapod(), {}, kEarlierSelfModel));
}
void BM_RobotTrial(benchmark::State& state) {
  trial(state, OdeHexapod(paper_hexapod(), {}));
}
void BM_RobotTrialBefore(benchmark::State& state) {
  OdeSettings before;
  before.timestep = kEarlierRobotStep;
  trial(state, OdeHexapod(paper_hexapod(), {}, before));
}

// Self-modeling's unit of work: a candidate model edited from the template, then its
// predictions of all 36 one-leg actions (one settling, then each action from it).
void BM_CandidatePredictions(benchmark::State& state) {
  const CandidateModels models(paper_hexapod());
  std::vector<int> actions(kActions);
  std::iota(actions.begin(), actions.end(), 0);
  for (auto _ : state) benchmark::DoNotOptimize(models.edit({}).predict(actions));
  state.SetItemsProcessed(state.iterations() * kActions);
}

BENCHMARK(BM_SelfModelTrial)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SelfModelTrialBefore)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotTrial)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotTrialBefore)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CandidatePredictions)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tres::hexapod
