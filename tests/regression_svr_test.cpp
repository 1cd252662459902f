// Linear nu-SVR: the folded model equals libsvm's own prediction, is thread-safe, and learns a
// linear trend.
#include <cmath>
#include <span>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "regression/linear_nu_svr.hpp"

namespace tres::regression {
namespace {

// y = 2 x0 - x1 + 0.5 x2 + 0 x3 + 0.3 + noise, inputs uniform in [-1, 1].
struct Sample {
  std::vector<Row> rows;
  std::vector<double> targets;
};

double trend(const Row& x) {
  return 2.0 * x[0] - x[1] + 0.5 * x[2] + 0.3;
}

Sample noisy_linear(std::size_t n, std::uint64_t seed, double noise_sd) {
  core::Rng rng(seed);
  Sample sample;
  for (std::size_t i = 0; i < n; ++i) {
    Row x(4);
    for (double& v : x) v = rng.uniform(-1.0, 1.0);
    if (i % 7 == 0) x[3] = 0.0;  // some zeros, which libsvm's sparse rows leave out
    sample.targets.push_back(trend(x) + rng.normal(0.0, noise_sd));
    sample.rows.push_back(std::move(x));
  }
  return sample;
}

TEST(LinearNuSvr, FoldedPredictionEqualsLibsvm) {
  const Sample train = noisy_linear(60, 1, 0.1);
  LinearNuSvr model;
  model.fit(train.rows, train.targets);
  ASSERT_GT(model.support_vector_count(), 0u);
  const Sample test = noisy_linear(200, 2, 0.0);
  for (const Row& x : test.rows) EXPECT_NEAR(model.predict(x), model.predict_with_libsvm(x), 1e-9);
}

TEST(LinearNuSvr, RecoversAKnownLinearTrendOnHeldOutPoints) {
  const Sample train = noisy_linear(80, 3, 0.1);
  LinearNuSvr model;
  model.fit(train.rows, train.targets);
  const Sample test = noisy_linear(500, 4, 0.0);
  double squared_error = 0, squared_spread = 0, mean = 0;
  for (double y : test.targets) mean += y / test.targets.size();
  for (std::size_t i = 0; i < test.rows.size(); ++i) {
    squared_error += std::pow(model.predict(test.rows[i]) - test.targets[i], 2);
    squared_spread += std::pow(test.targets[i] - mean, 2);
  }
  // The targets spread by about 1.3; predicting their mean would leave all of it.
  const double rmse = std::sqrt(squared_error / test.rows.size());
  const double r_squared = 1.0 - squared_error / squared_spread;
  EXPECT_LT(rmse, 0.08);
  EXPECT_GT(r_squared, 0.98);
  EXPECT_NEAR(model.weights()[0], 2.0, 0.1);
  EXPECT_NEAR(model.weights()[1], -1.0, 0.1);
  EXPECT_NEAR(model.weights()[2], 0.5, 0.1);
  EXPECT_NEAR(model.weights()[3], 0.0, 0.1);
  EXPECT_NEAR(model.bias(), 0.3, 0.1);
}

TEST(LinearNuSvr, PredictionsFromTwoThreadsEqualSingleThreadOnes) {
  const Sample train = noisy_linear(40, 5, 0.1);
  LinearNuSvr model;
  model.fit(train.rows, train.targets);
  const Sample queries = noisy_linear(2000, 6, 0.0);
  std::vector<double> single, folded_a, folded_b, libsvm_a, libsvm_b;
  for (const Row& x : queries.rows) single.push_back(model.predict(x));
  auto predict_all = [&](std::vector<double>& folded, std::vector<double>& libsvm) {
    for (const Row& x : queries.rows) {
      folded.push_back(model.predict(x));
      libsvm.push_back(model.predict_with_libsvm(x));
    }
  };
  std::thread a(predict_all, std::ref(folded_a), std::ref(libsvm_a));
  std::thread b(predict_all, std::ref(folded_b), std::ref(libsvm_b));
  a.join();
  b.join();
  EXPECT_EQ(folded_a, single);
  EXPECT_EQ(folded_b, single);
  EXPECT_EQ(libsvm_a, libsvm_b);
}

TEST(LinearNuSvr, PredictBeforeFitThrowsAndZeroRowsAreRejected) {
  LinearNuSvr model;
  EXPECT_FALSE(model.fitted());
  EXPECT_THROW(model.predict(Row{1.0}), std::logic_error);
  EXPECT_THROW(model.fit({}, {}), core::InputError);
  EXPECT_FALSE(model.fitted());
  const Sample train = noisy_linear(10, 7, 0.1);
  model.fit(train.rows, train.targets);
  EXPECT_TRUE(model.fitted());
  EXPECT_THROW(model.fit({}, {}), core::InputError);
  EXPECT_TRUE(model.fitted());  // a rejected fit keeps the earlier model
  EXPECT_THROW(model.predict(Row{1.0, 2.0}), core::InputError);  // wrong size
}

TEST(LinearNuSvr, RejectsMalformedTrainingData) {
  LinearNuSvr model;
  EXPECT_THROW(model.fit({{1.0, 2.0}, {1.0}}, std::vector<double>{1, 2}), core::InputError);
  EXPECT_THROW(model.fit({{1.0}, {2.0}}, std::vector<double>{1}), core::InputError);
  EXPECT_THROW(model.fit({{1.0}, {NAN}}, std::vector<double>{1, 2}), core::InputError);
  EXPECT_THROW(LinearNuSvr({.nu = 1.5}).fit({{1.0}}, std::vector<double>{1}), core::InputError);
}

TEST(LinearNuSvr, OneRowAndAllZeroFeaturesGiveFiniteModels) {
  LinearNuSvr model;
  model.fit({{1.0, 0.0}}, std::vector<double>{2.0});
  EXPECT_TRUE(std::isfinite(model.predict(Row{1.0, 0.0})));
  EXPECT_NEAR(model.predict(Row{1.0, 0.0}), model.predict_with_libsvm(Row{1.0, 0.0}), 1e-9);
  model.fit({{0.0, 0.0}, {0.0, 0.0}}, std::vector<double>{1.0, 3.0});
  EXPECT_NEAR(model.predict(Row{5.0, 5.0}), model.bias(), 1e-12);  // w = 0
}

TEST(LinearNuSvr, CopiesPredictTheSame) {
  const Sample train = noisy_linear(20, 8, 0.1);
  LinearNuSvr model;
  model.fit(train.rows, train.targets);
  const LinearNuSvr copy = model;
  model.fit(noisy_linear(20, 9, 0.1).rows, train.targets);  // refitting the original...
  const Row x = {0.1, 0.2, 0.3, 0.4};
  EXPECT_NEAR(copy.predict(x), copy.predict_with_libsvm(x), 1e-9);  // ...leaves the copy intact
}

}  // namespace
}  // namespace tres::regression
