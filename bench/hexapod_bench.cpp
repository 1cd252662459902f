// Cost of one 3 s trial in each engine (ms per trial is the "Time" column).
#include <benchmark/benchmark.h>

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

void BM_SelfModelTrial(benchmark::State& state) {
  trial(state, MujocoHexapod(paper_hexapod()));
}
void BM_RobotTrial(benchmark::State& state) {
  trial(state, OdeHexapod(paper_hexapod(), {}));
}

BENCHMARK(BM_SelfModelTrial)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotTrial)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tres::hexapod
