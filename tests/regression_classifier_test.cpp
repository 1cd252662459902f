// The Gaussian-process classifier against a case computed by hand, on separable data, and its
// refusals.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "regression/gp_classifier.hpp"

namespace tres::regression {
namespace {

// One row, seen tracked, s2 = 1: the Laplace mode f solves f = s2 (1 - sigma(f)), i.e.
// f + sigma(f) = 1, whose root is 0.4010581375 (bisection by hand). There W = sigma(f)
// (1 - sigma(f)) = 0.2402, the latent variance is s2 - s2^2 / (s2 + 1 / W) = 1 / (1 + W) =
// 0.8063147, and the probit approximation gives sigma(f / sqrt(1 + pi 0.8063147 / 8)) =
// 0.5865016. Far from the row the prior remains: probability 1/2.
TEST(GpClassifier, OneRowByHand) {
  GpClassifierParams p;
  p.signal_variance = 1;
  p.length_scale = 1;
  GpClassifier c(p);
  c.fit({{0.0, 0.0}}, {true});
  EXPECT_NEAR(c.latent_mean(std::vector<double>{0.0, 0.0}), 0.4010581375, 1e-8);
  EXPECT_NEAR(c.latent_variance(std::vector<double>{0.0, 0.0}), 0.8063147294, 1e-8);
  EXPECT_NEAR(c.probability(std::vector<double>{0.0, 0.0}), 0.5865015529, 1e-8);
  EXPECT_NEAR(c.probability(std::vector<double>{100.0, 0.0}), 0.5, 1e-12);
  // Seen lost instead: the mirror image.
  c.fit({{0.0, 0.0}}, {false});
  EXPECT_NEAR(c.probability(std::vector<double>{0.0, 0.0}), 1 - 0.5865015529, 1e-8);
}

TEST(GpClassifier, SeparatesTwoClusters) {
  GpClassifier c;
  std::vector<Row> rows;
  std::vector<bool> outcomes;
  for (int i = 0; i < 6; ++i) {
    rows.push_back({0.1 * i, 0.0, 1.0});  // tracked near the first corner
    outcomes.push_back(true);
    rows.push_back({1.0, 1.0 - 0.1 * i, 0.0});  // lost near the other
    outcomes.push_back(false);
  }
  c.fit(rows, outcomes);
  EXPECT_GT(c.probability(std::vector<double>{0.2, 0.0, 1.0}), 0.75);
  EXPECT_LT(c.probability(std::vector<double>{1.0, 0.8, 0.0}), 0.25);
  const double middle = c.probability(std::vector<double>{0.5, 0.5, 0.5});
  EXPECT_GT(middle, 0.25);
  EXPECT_LT(middle, 0.75);
}

TEST(GpClassifier, RefusesBadInput) {
  GpClassifier c;
  EXPECT_THROW(c.probability(std::vector<double>{1.0}), std::logic_error);
  EXPECT_THROW(c.fit({}, {}), core::InputError);
  EXPECT_THROW(c.fit({{1.0}, {1.0, 2.0}}, {true, false}), core::InputError);
  EXPECT_THROW(c.fit({{1.0}}, {true, false}), core::InputError);
  EXPECT_THROW(c.fit({{NAN}}, {true}), core::InputError);
  c.fit({{1.0}}, {true});
  EXPECT_THROW(c.probability(std::vector<double>{1.0, 2.0}), core::InputError);
  GpClassifierParams bad;
  bad.signal_variance = 0;
  EXPECT_THROW(GpClassifier{bad}, core::InputError);
}

}  // namespace
}  // namespace tres::regression
