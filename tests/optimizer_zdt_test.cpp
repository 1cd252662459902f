// Validates NSGA-II with SBX and polynomial mutation on ZDT1-3 against pagmo2's NSGA-II, which
// reaches mean hypervolumes 120.65, 120.29 and 128.76 in the same setting (population 100,
// 250 generations, 30 variables, reference point (11, 11) for the minimized objectives).
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "optimizer/hypervolume.hpp"
#include "optimizer/nsga2.hpp"
#include "optimizer/zdt.hpp"

namespace tres::optimizer {
namespace {

using ZdtFunction = std::array<double, 2> (*)(std::span<const double>);

// Hypervolume of the final non-dominated front of one run.
double final_hypervolume(ZdtFunction zdt, std::uint64_t seed) {
  const SbxPolynomialVariation variation(std::vector<double>(kZdtVariables, 0.0),
                                         std::vector<double>(kZdtVariables, 1.0));
  Problem<RealGenome> problem;
  problem.evaluate = [zdt](const RealGenome& x) -> std::optional<ObjectiveVector> {
    const auto f = zdt(x);
    return ObjectiveVector{-f[0], -f[1]};  // the optimizer maximizes
  };
  Nsga2<RealGenome, SbxPolynomialVariation> optimizer({.population_size = 100}, variation, problem,
                                                      seed);
  optimizer.initialize([&](core::Rng& rng) { return variation.random(rng); });
  optimizer.run(250);
  std::vector<Point2> front;
  for (const auto& individual : optimizer.pareto_front())
    front.push_back({individual.objectives[0], individual.objectives[1]});
  return hypervolume_2d(front, {-11.0, -11.0});
}

struct ZdtCase {
  std::string name;
  ZdtFunction function;
  double minimum_mean_hypervolume;
};

class ZdtHypervolume : public testing::TestWithParam<ZdtCase> {};

TEST_P(ZdtHypervolume, MeanOverFiveSeedsReachesPagmoLevel) {
  const ZdtCase& zdt = GetParam();
  double sum = 0;
  std::string per_seed;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const double hv = final_hypervolume(zdt.function, seed);
    per_seed += ' ';
    per_seed += std::to_string(hv);
    sum += hv;
  }
  const double mean = sum / 5;
  std::printf("%s hypervolume: mean %.4f, per seed%s\n", zdt.name.c_str(), mean, per_seed.c_str());
  EXPECT_GE(mean, zdt.minimum_mean_hypervolume) << "per seed:" << per_seed;
}

INSTANTIATE_TEST_SUITE_P(Zdt, ZdtHypervolume,
                         testing::Values(ZdtCase{"ZDT1", &zdt1, 120.60},
                                         ZdtCase{"ZDT2", &zdt2, 120.20},
                                         ZdtCase{"ZDT3", &zdt3, 128.70}),
                         [](const auto& info) { return info.param.name; });

// The known optimal fronts give the problems' hypervolume ceilings: a check of the ZDT code and
// of hypervolume_2d together.
TEST(Zdt, OptimalFrontsHaveTheKnownHypervolume) {
  auto sampled_front = [](ZdtFunction zdt, int samples) {
    std::vector<Point2> front;
    std::vector<double> x(kZdtVariables, 0.0);  // g = 1: on the optimal front
    for (int i = 0; i <= samples; ++i) {
      x[0] = static_cast<double>(i) / samples;
      const auto f = zdt(x);
      front.push_back({-f[0], -f[1]});
    }
    return hypervolume_2d(front, {-11.0, -11.0});
  };
  // 121 minus the area between the front and the axes: 1/3 for ZDT1, 2/3 for ZDT2.
  EXPECT_NEAR(sampled_front(&zdt1, 100000), 121.0 - 1.0 / 3.0, 1e-3);
  EXPECT_NEAR(sampled_front(&zdt2, 100000), 121.0 - 2.0 / 3.0, 1e-3);
  // ZDT3's disconnected front (only its non-dominated pieces count): about 128.7781.
  EXPECT_NEAR(sampled_front(&zdt3, 100000), 128.778, 2e-3);
}

}  // namespace
}  // namespace tres::optimizer
