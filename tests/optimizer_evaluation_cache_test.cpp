// The evaluation cache under two threads that evaluate overlapping sets of genomes.
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "optimizer/evaluation_cache.hpp"

namespace tres::optimizer {
namespace {

using Genome = std::vector<int>;

double slow_score(const Genome& g) {
  return 10.0 * g[0] + g[1];
}

TEST(EvaluationCache, TwoThreadsSeeConsistentValuesAndCountersAddUp) {
  EvaluationCache<int, double> cache;
  std::atomic<int> computations{0};
  constexpr int kKeys = 500;
  constexpr int kPasses = 3;  // each thread asks for every key three times
  auto worker = [&](bool reversed, std::vector<double>& seen) {
    for (int pass = 0; pass < kPasses; ++pass)
      for (int i = 0; i < kKeys; ++i) {
        const int k = reversed ? kKeys - 1 - i : i;
        seen[k] = cache.get_or_compute(Genome{k / 10, k % 10}, [&](const Genome& g) {
          computations.fetch_add(1);
          return slow_score(g);
        });
      }
  };
  std::vector<double> seen_forward(kKeys), seen_backward(kKeys);
  std::thread forward(worker, false, std::ref(seen_forward));
  std::thread backward(worker, true, std::ref(seen_backward));
  forward.join();
  backward.join();

  for (int k = 0; k < kKeys; ++k) {
    EXPECT_EQ(seen_forward[k], slow_score({k / 10, k % 10}));
    EXPECT_EQ(seen_backward[k], seen_forward[k]);
  }
  // Each key computed exactly once, even when both threads asked at the same moment.
  EXPECT_EQ(computations.load(), kKeys);
  EXPECT_EQ(cache.size(), static_cast<std::size_t>(kKeys));
  EXPECT_EQ(cache.misses(), static_cast<std::uint64_t>(kKeys));
  EXPECT_EQ(cache.hits() + cache.misses(), static_cast<std::uint64_t>(2 * kPasses * kKeys));
}

TEST(EvaluationCache, ConcurrentInsertsKeepTheFirstValueAndFindCounts) {
  EvaluationCache<double, int> cache;
  std::atomic<int> stored{0};
  auto writer = [&](int value) {
    for (int k = 0; k < 1000; ++k) stored += cache.insert({k * 0.5, -k * 0.25}, value);
  };
  std::thread a(writer, 1), b(writer, 2);
  a.join();
  b.join();
  EXPECT_EQ(stored.load(), 1000);  // one of the two inserts of each key won
  EXPECT_EQ(cache.size(), 1000u);
  for (int k = 0; k < 1000; ++k) {
    const auto value = cache.find({k * 0.5, -k * 0.25});
    ASSERT_TRUE(value.has_value());
    EXPECT_TRUE(*value == 1 || *value == 2);
  }
  EXPECT_FALSE(cache.find({0.1, 0.2}).has_value());
  EXPECT_EQ(cache.hits(), 1000u);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_TRUE(cache.find({0.0, -0.0}).has_value());  // -0.0 == 0.0: same key
}

TEST(EvaluationCache, AFailedComputationStoresNothing) {
  EvaluationCache<int, double> cache;
  EXPECT_THROW(
      cache.get_or_compute(
          {1, 2}, [](const Genome&) -> double { throw std::runtime_error("simulation failed"); }),
      std::runtime_error);
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.get_or_compute({1, 2}, [](const Genome&) { return 3.0; }), 3.0);
  EXPECT_EQ(cache.size(), 1u);
}

}  // namespace
}  // namespace tres::optimizer
