#pragma once
// Non-parametric tests the paper reports (appendix G, section 5.2): the Wilcoxon rank-sum
// test between two samples and the one-sample Wilcoxon signed-rank test. Both are two-sided.
// The rules for choosing the exact or the normal distribution, and the corrections, follow
// SciPy (scipy.stats.mannwhitneyu and scipy.stats.wilcoxon, method "auto"), so that a reader
// can check any p-value of a report there.
#include <span>

namespace tres::stats {

struct RankTestResult {
  double statistic = 0;  // rank-sum: U of the first sample; signed-rank: min(W+, W-)
  double p_value = 1;    // two-sided
  bool exact = false;    // exact null distribution, or normal approximation
};

// Wilcoxon rank-sum (Mann-Whitney U). Exact when one sample has at most 8 values and no value
// occurs twice in the pooled sample; otherwise the normal approximation with the tie correction of
// the variance and a continuity correction of 0.5. Throws std::invalid_argument on an empty sample
// or a non-finite value.
RankTestResult rank_sum_test(std::span<const double> xs, std::span<const double> ys);

// One-sample Wilcoxon signed-rank test of "the median of `differences` is 0". Zeros are
// dropped (Wilcoxon's rule). Exact when at most 50 non-zero values remain and their absolute
// values have no ties; otherwise the normal approximation with the tie correction and no
// continuity correction. (With ties, SciPy 1.10's "auto" keeps its exact table and truncates
// the half ranks; the approximation is the sounder choice there.) Throws std::invalid_argument when
// nothing but zeros remains, or on a non-finite value.
RankTestResult signed_rank_test(std::span<const double> differences);

}  // namespace tres::stats
