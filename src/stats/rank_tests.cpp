#include "stats/rank_tests.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace tres::stats {
namespace {

void require_finite(std::span<const double> xs, const char* what) {
  for (double x : xs)
    if (!std::isfinite(x))
      throw std::invalid_argument(std::string(what) + ": every value must be a finite number");
}

struct Ranking {
  std::vector<double> ranks;  // 1-based, ties get the mean of their ranks
  double tie_term = 0;        // sum over groups of tied values of t^3 - t
  bool has_ties() const { return tie_term > 0; }
};

Ranking rank(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  Ranking r;
  r.ranks.resize(values.size());
  for (std::size_t first = 0; first < order.size();) {
    std::size_t last = first + 1;
    while (last < order.size() && values[order[last]] == values[order[first]]) ++last;
    const double mean_rank = (first + 1 + last) / 2.0;
    for (std::size_t k = first; k < last; ++k) r.ranks[order[k]] = mean_rank;
    const double t = static_cast<double>(last - first);
    r.tie_term += t * t * t - t;
    first = last;
  }
  return r;
}

double normal_upper_tail(double z) {
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

// counts[u] = number of ways n1 of the ranks 1..n1+n2 give U = u (no ties).
std::vector<double> rank_sum_counts(std::size_t n1, std::size_t n2) {
  // ways[i][u]: subsets of size i among the ranks seen so far with statistic u; adding rank
  // k+1 to a subset of size i raises U by k - i (the ranks it beats that are not in the set).
  const std::size_t max_u = n1 * n2;
  std::vector<std::vector<double>> ways(n1 + 1, std::vector<double>(max_u + 1, 0.0));
  ways[0][0] = 1;
  for (std::size_t k = 0; k < n1 + n2; ++k)
    for (std::size_t i = std::min(k + 1, n1); i >= 1; --i) {
      const std::size_t shift = k - (i - 1);
      if (shift > n2) continue;
      for (std::size_t u = max_u; u + 1 > shift; --u) ways[i][u] += ways[i - 1][u - shift];
    }
  return ways[n1];
}

// counts[w] = number of sign patterns of the ranks 1..n whose positive ranks sum to w.
std::vector<double> signed_rank_counts(std::size_t n) {
  const std::size_t max_w = n * (n + 1) / 2;
  std::vector<double> counts(max_w + 1, 0.0);
  counts[0] = 1;
  for (std::size_t k = 1; k <= n; ++k)
    for (std::size_t w = max_w; w >= k; --w) counts[w] += counts[w - k];
  return counts;
}

// Two-sided p-value of an observed value of a discrete statistic: twice the smaller tail.
double two_sided_p(const std::vector<double>& counts, std::size_t observed) {
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  double lower = 0, upper = 0;
  for (std::size_t v = 0; v < counts.size(); ++v) {
    if (v <= observed) lower += counts[v];
    if (v >= observed) upper += counts[v];
  }
  return std::min(1.0, 2 * std::min(lower, upper) / total);
}

}  // namespace

RankTestResult rank_sum_test(std::span<const double> xs, std::span<const double> ys) {
  if (xs.empty() || ys.empty())
    throw std::invalid_argument("rank-sum test: both samples need at least one value");
  require_finite(xs, "rank-sum test");
  require_finite(ys, "rank-sum test");
  std::vector<double> pooled(xs.begin(), xs.end());
  pooled.insert(pooled.end(), ys.begin(), ys.end());
  const Ranking r = rank(pooled);
  const double n1 = static_cast<double>(xs.size()), n2 = static_cast<double>(ys.size());
  const double rank_sum_x = std::accumulate(r.ranks.begin(), r.ranks.begin() + xs.size(), 0.0);
  RankTestResult result;
  result.statistic = rank_sum_x - n1 * (n1 + 1) / 2;
  const double larger_u = std::max(result.statistic, n1 * n2 - result.statistic);
  result.exact = (xs.size() <= 8 || ys.size() <= 8) && !r.has_ties();
  if (result.exact) {
    result.p_value = two_sided_p(rank_sum_counts(xs.size(), ys.size()),
                                 static_cast<std::size_t>(std::lround(result.statistic)));
    return result;
  }
  const double n = n1 + n2;
  const double sd = std::sqrt(n1 * n2 / 12 * ((n + 1) - r.tie_term / (n * (n - 1))));
  if (!(sd > 0)) return result;  // every value equal: no evidence either way, p = 1
  const double z = (larger_u - n1 * n2 / 2 - 0.5) / sd;
  result.p_value = std::min(1.0, 2 * normal_upper_tail(z));
  return result;
}

RankTestResult signed_rank_test(std::span<const double> differences) {
  require_finite(differences, "signed-rank test");
  std::vector<double> nonzero;
  for (double d : differences)
    if (d != 0) nonzero.push_back(d);
  if (nonzero.empty())
    throw std::invalid_argument("signed-rank test: every difference is zero, nothing to test");
  std::vector<double> magnitudes(nonzero.size());
  std::transform(nonzero.begin(), nonzero.end(), magnitudes.begin(),
                 [](double d) { return std::abs(d); });
  const Ranking r = rank(magnitudes);
  double w_plus = 0, w_minus = 0;
  for (std::size_t i = 0; i < nonzero.size(); ++i)
    (nonzero[i] > 0 ? w_plus : w_minus) += r.ranks[i];
  RankTestResult result;
  result.statistic = std::min(w_plus, w_minus);
  const std::size_t n = nonzero.size();
  result.exact = n <= 50 && n == differences.size() && !r.has_ties();
  if (result.exact) {
    result.p_value =
        two_sided_p(signed_rank_counts(n), static_cast<std::size_t>(std::lround(w_plus)));
    return result;
  }
  const double count = static_cast<double>(n);
  const double mean = count * (count + 1) / 4;
  const double sd = std::sqrt((count * (count + 1) * (2 * count + 1) - 0.5 * r.tie_term) / 24);
  result.p_value = std::min(1.0, 2 * normal_upper_tail(std::abs(result.statistic - mean) / sd));
  return result;
}

}  // namespace tres::stats
