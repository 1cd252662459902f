// The surrogate of T-Resilience-sized problems: fit a linear nu-SVR on 25 rows of 600 binary
// inputs, then predict one point by the folded dot product and by libsvm's svm_predict.
#include <cstddef>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/rng.hpp"
#include "regression/linear_nu_svr.hpp"

namespace {

constexpr std::size_t kRows = 25;
constexpr std::size_t kInputs = 600;

struct Data {
  std::vector<tres::regression::Row> rows;
  std::vector<double> targets;
  tres::regression::Row query;
};

tres::regression::Row binary_row(tres::core::Rng& rng) {
  tres::regression::Row row(kInputs);
  for (double& v : row) v = rng.chance(0.5) ? 1.0 : 0.0;
  return row;
}

// Targets follow a random linear function of the inputs, plus noise.
Data make_data() {
  tres::core::Rng rng(2013);
  std::vector<double> trend(kInputs);
  for (double& t : trend) t = rng.normal(0.0, 0.05);
  Data data;
  for (std::size_t i = 0; i < kRows; ++i) {
    data.rows.push_back(binary_row(rng));
    double y = rng.normal(0.0, 0.1);
    for (std::size_t k = 0; k < kInputs; ++k) y += trend[k] * data.rows.back()[k];
    data.targets.push_back(y);
  }
  data.query = binary_row(rng);
  return data;
}

void BM_LinearNuSvrFit(benchmark::State& state) {
  const Data data = make_data();
  for (auto _ : state) {
    tres::regression::LinearNuSvr model;
    model.fit(data.rows, data.targets);
    benchmark::DoNotOptimize(model.bias());
  }
}
BENCHMARK(BM_LinearNuSvrFit)->Unit(benchmark::kMicrosecond);

void BM_LinearNuSvrPredictFolded(benchmark::State& state) {
  const Data data = make_data();
  tres::regression::LinearNuSvr model;
  model.fit(data.rows, data.targets);
  for (auto _ : state) benchmark::DoNotOptimize(model.predict(data.query));
}
BENCHMARK(BM_LinearNuSvrPredictFolded)->Unit(benchmark::kNanosecond);

// Includes turning the row into libsvm's sparse nodes, as a caller would have to.
void BM_LinearNuSvrPredictLibsvm(benchmark::State& state) {
  const Data data = make_data();
  tres::regression::LinearNuSvr model;
  model.fit(data.rows, data.targets);
  state.counters["support_vectors"] = static_cast<double>(model.support_vector_count());
  for (auto _ : state) benchmark::DoNotOptimize(model.predict_with_libsvm(data.query));
}
BENCHMARK(BM_LinearNuSvrPredictLibsvm)->Unit(benchmark::kNanosecond);

}  // namespace
