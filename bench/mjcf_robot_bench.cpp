// Cost of one 3 s trial of the robots described by files (robots/), next to the hexapod's
// (hexapod_bench.cpp): the self-model and the simulated robot, through the platform interface.
#include <benchmark/benchmark.h>

#include "harness/platform_tools.hpp"
#include "platforms/platforms.hpp"

namespace tres {
namespace {

void self_model_trial(benchmark::State& state, const char* name) {
  const platforms::Choice p = platforms::choose(name);
  const auto model = p->self_model(p->self_model_settings());
  std::uint64_t seed = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        model->predict(harness::random_parameters(p->parameter_count(), p->levels(), seed++)));
  state.SetItemsProcessed(state.iterations());
}

void robot_trial(benchmark::State& state, const char* name) {
  const platforms::Choice p = platforms::choose(name);
  const platform::RobotSpec spec{p->parse_damage("none"), 1, p->robot_settings()};
  const auto robot = p->simulated_robot(spec);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const adaptation::Parameters parameters =
        harness::random_parameters(p->parameter_count(), p->levels(), seed);
    benchmark::DoNotOptimize(robot.robot->trial(parameters, seed));
    ++seed;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_QuadrupedSelfModelTrial(benchmark::State& state) {
  self_model_trial(state, "quadruped");
}
void BM_QuadrupedRobotTrial(benchmark::State& state) {
  robot_trial(state, "quadruped");
}
// The hexapod's MJCF through the file platform: its overhead against BM_SelfModelTrial.
void BM_HexapodFileSelfModelTrial(benchmark::State& state) {
  self_model_trial(state, "hexapod-mjcf");
}

BENCHMARK(BM_QuadrupedSelfModelTrial)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadrupedRobotTrial)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HexapodFileSelfModelTrial)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tres
