// Gaussian-process regression: the posterior of a two-point case computed by hand, the prior
// mean, the length scale chosen by marginal likelihood, and typed refusals of bad input.
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "regression/gaussian_process.hpp"

namespace tres::regression {
namespace {

// Hand computation (plain Python, 2x2 inverse written out): Matern 5/2, l = 1, s2 = 1,
// n2 = 0.01; X = {0, 1}, y = {1, 2}, query x = 0.5.
//   k(0, 1) = (1 + sqrt5 + 5/3) e^-sqrt5 = 0.5239941088,  k(0.5, 0) = k(0.5, 1) = 0.8286491424
//   K = [[1.01, 0.524], [0.524, 1.01]];  alpha = K^-1 (y - m(X))
//   zero prior mean:  mean = k*^T alpha = 1.6205716912,  variance = 1 - k*^T K^-1 k* = 0.1047431052
//   prior mean m(x) = x:  mean = 0.5 + k*^T K^-1 (1, 1) = 1.5803811275, same variance
//   log marginal likelihood: -3.6722035061 (zero mean), -2.3429402169 (m(x) = x)
GpParams hand_case() {
  GpParams p;
  p.length_scale = 1.0;
  p.signal_variance = 1.0;
  p.noise_variance = 0.01;
  return p;
}
const std::vector<Row> kRows = {{0.0}, {1.0}};
const std::vector<double> kTargets = {1.0, 2.0};

TEST(GaussianProcess, PosteriorEqualsTheHandComputedOne) {
  GaussianProcess gp(hand_case());
  EXPECT_FALSE(gp.fitted());
  gp.fit(kRows, kTargets);
  const std::vector<double> query = {0.5};
  const Posterior p = gp.posterior(query);
  EXPECT_NEAR(p.mean, 1.6205716912090982, 1e-12);
  EXPECT_NEAR(p.variance, 0.1047431052349932, 1e-12);
  EXPECT_DOUBLE_EQ(gp.predict(query), p.mean);
  EXPECT_NEAR(gp.log_marginal_likelihood(), -3.6722035061005895, 1e-12);
}

TEST(GaussianProcess, PriorMeanShiftsThePosteriorAsByHand) {
  GpParams params = hand_case();
  params.prior_mean = [](std::span<const double> x) { return x[0]; };
  GaussianProcess gp(params);
  gp.fit(kRows, kTargets);
  const std::vector<double> query = {0.5};
  EXPECT_NEAR(gp.posterior(query).mean, 1.580381127472732, 1e-12);
  EXPECT_NEAR(gp.posterior(query).variance, 0.1047431052349932, 1e-12);
  EXPECT_NEAR(gp.log_marginal_likelihood(), -2.342940216901491, 1e-12);
  // Far from the data the posterior returns to the prior mean, with the prior's doubt.
  const std::vector<double> far = {40.0};
  EXPECT_NEAR(gp.posterior(far).mean, 40.0, 1e-9);
  EXPECT_NEAR(gp.posterior(far).variance, 1.0, 1e-9);
}

TEST(GaussianProcess, ChoosesTheLengthScaleOfLargestMarginalLikelihood) {
  // A slow sine on 8 points: a long length scale explains it far better than a short one.
  std::vector<Row> rows;
  std::vector<double> targets;
  for (int i = 0; i < 8; ++i) {
    rows.push_back({i * 0.5});
    targets.push_back(std::sin(i * 0.5 / 3));
  }
  GpParams chosen;
  chosen.noise_variance = 1e-4;
  GaussianProcess gp(chosen);
  gp.fit(rows, targets);
  for (double factor : chosen.length_scale_factors) {
    GpParams fixed = chosen;
    fixed.length_scale = factor * 1.5;  // 1.5: the median of the 28 distances between rows
    GaussianProcess other(fixed);
    other.fit(rows, targets);
    EXPECT_GE(gp.log_marginal_likelihood(), other.log_marginal_likelihood()) << factor;
  }
  EXPECT_GT(gp.length_scale(), 1.0);
}

TEST(GaussianProcess, RefusesBadInputWithTypedErrors) {
  GpParams bad = hand_case();
  bad.noise_variance = 0;
  EXPECT_THROW(GaussianProcess{bad}, core::InputError);
  bad = hand_case();
  bad.length_scale = -1;
  EXPECT_THROW(GaussianProcess{bad}, core::InputError);

  GaussianProcess gp(hand_case());
  const std::vector<double> query = {0.5};
  EXPECT_THROW(gp.predict(query), std::logic_error);
  EXPECT_THROW(gp.fit({}, std::vector<double>{}), core::InputError);
  EXPECT_THROW(gp.fit(kRows, std::vector<double>{1.0}), core::InputError);
  EXPECT_THROW(gp.fit({{0.0}, {1.0, 2.0}}, kTargets), core::InputError);
  EXPECT_THROW(gp.fit(kRows, std::vector<double>{1.0, NAN}), core::InputError);
  EXPECT_FALSE(gp.fitted());  // a refused fit keeps the (absent) earlier one
  gp.fit(kRows, kTargets);
  const std::vector<double> wide = {0.5, 0.5};
  EXPECT_THROW(gp.predict(wide), core::InputError);
}

}  // namespace
}  // namespace tres::regression
