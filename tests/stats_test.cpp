// Descriptive statistics and the rank tests: small cases by hand, then SciPy's p-values on
// fixed samples (ties, zeros, small and large) computed by Debian's python3-scipy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stats/bootstrap.hpp"
#include "stats/descriptive.hpp"
#include "stats/rank_tests.hpp"

namespace tres::stats {
namespace {

using Sample = std::vector<double>;

// Resamples draw with replacement: each index equally often over many resamples, repeats
// within one (without replacement every resample would be a permutation), and a seed fixes them.
TEST(Bootstrap, ResamplesDrawEachIndexEquallyWithReplacement) {
  std::vector<std::size_t> counts(4, 0);
  std::size_t with_repeats = 0, resamples = 0;
  std::vector<std::vector<std::size_t>> first, again, other;
  for_each_resample(4, 2000, 7, [&](std::span<const std::size_t> r) {
    ASSERT_EQ(r.size(), 4u);
    std::vector<std::size_t> seen(4, 0);
    for (std::size_t i : r) {
      ASSERT_LT(i, 4u);
      ++counts[i];
      ++seen[i];
    }
    with_repeats += std::any_of(seen.begin(), seen.end(), [](std::size_t c) { return c > 1; });
    ++resamples;
    first.emplace_back(r.begin(), r.end());
  });
  EXPECT_EQ(resamples, 2000u);
  for (std::size_t c : counts) EXPECT_NEAR(static_cast<double>(c), 2000.0, 150.0);
  // 1 - 4!/4^4 = 0.906 of resamples of 4 repeat an index.
  EXPECT_NEAR(static_cast<double>(with_repeats) / 2000.0, 0.906, 0.03);
  for_each_resample(4, 2000, 7, [&](auto r) { again.emplace_back(r.begin(), r.end()); });
  for_each_resample(4, 2000, 8, [&](auto r) { other.emplace_back(r.begin(), r.end()); });
  EXPECT_EQ(first, again);
  EXPECT_NE(first, other);
  EXPECT_THROW(for_each_resample(0, 10, 7, [](auto) {}), std::invalid_argument);
  EXPECT_THROW(for_each_resample(3, 0, 7, [](auto) {}), std::invalid_argument);
}

TEST(Descriptive, QuantilesInterpolateLinearlyAsNumPy) {
  const Sample xs = {7, 1, 3, 5};  // sorted 1 3 5 7
  EXPECT_DOUBLE_EQ(quantile(xs, 0.0), 1);
  EXPECT_DOUBLE_EQ(quantile(xs, 0.25), 2.5);  // position 0.75 between 1 and 3
  EXPECT_DOUBLE_EQ(median(xs), 4);
  EXPECT_DOUBLE_EQ(quantile(xs, 0.75), 5.5);
  EXPECT_DOUBLE_EQ(quantile(xs, 1.0), 7);
  const Quartiles q = quartiles(Sample{2, 4, 6, 8, 10});
  EXPECT_DOUBLE_EQ(q.lower, 4);
  EXPECT_DOUBLE_EQ(q.median, 6);
  EXPECT_DOUBLE_EQ(q.upper, 8);
  EXPECT_THROW(quantile(Sample{}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile(xs, 1.5), std::invalid_argument);
}

TEST(RankSum, SeparatedSamplesByHand) {
  // {1,2,3} below {4,5,6}: U = 0, the most extreme of C(6,3) = 20 orderings, on either side.
  const RankTestResult r = rank_sum_test(Sample{1, 2, 3}, Sample{4, 5, 6});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.statistic, 0);
  EXPECT_DOUBLE_EQ(r.p_value, 2.0 / 20);
  EXPECT_DOUBLE_EQ(rank_sum_test(Sample{4, 5, 6}, Sample{1, 2, 3}).statistic, 9);
}

TEST(RankSum, RefusesEmptyAndNonFiniteSamples) {
  EXPECT_THROW(rank_sum_test(Sample{}, Sample{1}), std::invalid_argument);
  EXPECT_THROW(rank_sum_test(Sample{1, std::nan("")}, Sample{1}), std::invalid_argument);
}

TEST(SignedRank, FiveImprovementsOutOfFiveAsInSection5_2) {
  // The paper: T-Resilience beats the reference gait in all 5 damaged cases, p = 0.0625.
  const RankTestResult r = signed_rank_test(Sample{0.3, 0.12, 0.5, 0.2, 0.41});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.statistic, 0);
  EXPECT_DOUBLE_EQ(r.p_value, 0.0625);
  EXPECT_THROW(signed_rank_test(Sample{0, 0}), std::invalid_argument);
}

// The samples both sides test; each case names which of SciPy's methods applies to it.
struct Case {
  Sample x, y;
  const char* scipy_method;  // "exact" or "asymptotic"/"approx"
};

const std::vector<Case> kRankSumCases = {
    {{0.61, 0.53, 0.66, 0.57, 0.52}, {0.24, 0.12, 0.23, 0.27, 0.29}, "exact"},
    {{0.1, 0.4, 0.35, 0.8}, {0.2, 0.3, 0.5, 0.6, 0.7, 0.9, 1.0}, "exact"},
    {{1, 2, 2, 3, 3, 3}, {2, 3, 4, 4, 5}, "asymptotic"},  // ties
    {{0.05, 0.5, 0.51, 0.9, 0.1, 0.33, 0.72, 0.12, 0.45, 0.66},
     {0.2, 0.25, 0.8, 0.85, 0.95, 0.15, 0.6, 0.7, 0.3, 0.99, 0.4},
     "asymptotic"},  // both larger than 8
    {{0, 0, 0, 0.2, 0.3, 0.3, 0.3, 0.4, 0.5, 0.9},
     {0, 0, 0.3, 0.35, 0.6, 0.6, 0.7, 0.8, 0.8},
     "asymptotic"},
};

const std::vector<Sample> kSignedRankCases = {
    {0.3, -0.12, 0.5, 0.2, 0.41, -0.05, 0.33},            // exact
    {0.3, -0.3, 0.5, 0.2, 0.2, -0.05, 0.33, 0.1, 0.7},    // tied magnitudes: approx
    {0.3, 0.0, 0.5, -0.2, 0.25, 0.0, 0.33, 0.1, 0.6},     // zeros: approx
    {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, -4.5, -6.5},  // exact
};

std::string python_list(const Sample& xs) {
  std::ostringstream s;
  s.precision(17);
  s << '[';
  for (double x : xs) s << x << ',';
  s << ']';
  return s.str();
}

// SciPy's two-sided p-values for every case, as JSON [[rank-sum...], [signed-rank...]].
nlohmann::json scipy_p_values() {
  std::string script =
      "import json, warnings\nwarnings.simplefilter('ignore')\n"
      "from scipy.stats import mannwhitneyu, wilcoxon\nr = []\ns = []\n";
  for (const Case& c : kRankSumCases)
    script += "r.append(mannwhitneyu(" + python_list(c.x) + ", " + python_list(c.y) +
              ", alternative='two-sided', method='" + c.scipy_method + "').pvalue)\n";
  for (const Sample& d : kSignedRankCases) {
    const bool approx = d.size() == 9;  // the two cases with ties or zeros
    script += "s.append(wilcoxon(" + python_list(d) + ", method='" + (approx ? "approx" : "exact") +
              "').pvalue)\n";
  }
  script += "print(json.dumps([r, s]))\n";
  // Debian's interpreter, where python3-scipy is installed (not whatever python3 is on PATH).
  const std::string command = "/usr/bin/python3 -c \"" + script + "\"";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return nullptr;
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe.get())) output += buffer;
  return nlohmann::json::parse(output, nullptr, false);
}

TEST(RankTests, AgreeWithSciPy) {
  const nlohmann::json scipy = scipy_p_values();
  ASSERT_TRUE(scipy.is_array() && scipy.size() == 2)
      << "could not run /usr/bin/python3 with scipy (scripts/setup.sh installs python3-scipy)";
  for (std::size_t i = 0; i < kRankSumCases.size(); ++i) {
    const Case& c = kRankSumCases[i];
    const RankTestResult r = rank_sum_test(c.x, c.y);
    EXPECT_EQ(r.exact, std::string(c.scipy_method) == "exact") << "rank-sum case " << i;
    EXPECT_NEAR(r.p_value, scipy[0][i].get<double>(), 1e-12) << "rank-sum case " << i;
  }
  for (std::size_t i = 0; i < kSignedRankCases.size(); ++i) {
    const RankTestResult r = signed_rank_test(kSignedRankCases[i]);
    EXPECT_EQ(r.exact, kSignedRankCases[i].size() != 9) << "signed-rank case " << i;
    EXPECT_NEAR(r.p_value, scipy[1][i].get<double>(), 1e-12) << "signed-rank case " << i;
  }
}

}  // namespace
}  // namespace tres::stats
