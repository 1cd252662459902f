// Chosen transfers: the acquisition picks the analytically best candidate of a toy population.
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "resilience/acquisition.hpp"
#include "resilience/variants.hpp"

namespace tres::resilience {
namespace {

TEST(Acquisition, PicksTheLargestUpperConfidenceBound) {
  // Bounds with kappa = 1: 0.50 - 0.30 + 0.1 = 0.30;  0.40 - 0.05 + 0.05 = 0.40;
  // 0.45 - 0.20 + 0.3 = 0.55 (largest);  0.60 - 0.35 + 0.2 = 0.45.
  const std::vector<TransferCandidate> population = {
      {0.50, regression::Posterior{0.30, 0.01}, false},
      {0.40, regression::Posterior{0.05, 0.0025}, false},
      {0.45, regression::Posterior{0.20, 0.09}, false},
      {0.60, regression::Posterior{0.35, 0.04}, false}};
  EXPECT_EQ(best_transfer(population, 1.0), 2u);
  EXPECT_NEAR(upper_confidence_bound(population[2], 1.0), 0.55, 1e-12);
  // Without the doubt bonus the expected robot performance decides: 0.35 (index 1).
  EXPECT_EQ(best_transfer(population, 0.0), 1u);
  // A tried candidate is skipped; all tried: none.
  std::vector<TransferCandidate> tried = population;
  tried[2].tried = true;
  EXPECT_EQ(best_transfer(tried, 1.0), 3u);
  for (auto& c : tried) c.tried = true;
  EXPECT_FALSE(best_transfer(tried, 1.0));
}

TEST(Acquisition, BeforeAnyMeasurementTheBestSelfPerformanceGoesFirst) {
  const std::vector<TransferCandidate> population = {
      {0.2, std::nullopt, false}, {0.7, std::nullopt, false}, {0.7, std::nullopt, false}};
  EXPECT_EQ(best_transfer(population, 1.0), 1u);  // ties: the lowest index
}

TEST(Acquisition, VariantSettingsAreValidated) {
  Variant v;
  v.kappa = -1;
  EXPECT_THROW(validate(v), core::InputError);
  v = {};
  v.stop_fraction = 0;
  EXPECT_THROW(validate(v), core::InputError);
}

}  // namespace
}  // namespace tres::resilience
