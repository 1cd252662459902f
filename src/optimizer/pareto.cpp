#include "optimizer/pareto.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace tres::optimizer {

bool dominates(const ObjectiveVector& a, const ObjectiveVector& b) {
  bool strictly_better = false;
  for (std::size_t m = 0; m < a.size(); ++m) {
    if (a[m] < b[m]) return false;
    if (a[m] > b[m]) strictly_better = true;
  }
  return strictly_better;
}

std::vector<std::vector<std::size_t>> non_dominated_fronts(
    const std::vector<ObjectiveVector>& points) {
  const std::size_t n = points.size();
  std::vector<std::vector<std::size_t>> dominated_by(n);  // dominated_by[p]: points p dominates
  std::vector<std::size_t> domination_count(n, 0);        // how many points dominate p
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t q = p + 1; q < n; ++q) {
      if (dominates(points[p], points[q])) {
        dominated_by[p].push_back(q);
        ++domination_count[q];
      } else if (dominates(points[q], points[p])) {
        dominated_by[q].push_back(p);
        ++domination_count[p];
      }
    }
  }
  std::vector<std::vector<std::size_t>> fronts;
  std::vector<std::size_t> current;
  for (std::size_t p = 0; p < n; ++p)
    if (domination_count[p] == 0) current.push_back(p);
  while (!current.empty()) {
    std::vector<std::size_t> next;
    for (std::size_t p : current)
      for (std::size_t q : dominated_by[p])
        if (--domination_count[q] == 0) next.push_back(q);
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(current));
    current = std::move(next);
  }
  return fronts;
}

std::vector<double> crowding_distances(const std::vector<ObjectiveVector>& front) {
  const std::size_t n = front.size();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  if (n <= 2) return std::vector<double>(n, kInfinity);
  std::vector<double> distance(n, 0.0);
  std::vector<std::size_t> order(n);
  for (std::size_t m = 0; m < front[0].size(); ++m) {
    std::iota(order.begin(), order.end(), 0);
    // Stable, so that ties are broken by position and the result never depends on the library.
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return front[a][m] < front[b][m]; });
    distance[order.front()] = kInfinity;
    distance[order.back()] = kInfinity;
    const double range = front[order.back()][m] - front[order.front()][m];
    if (range <= 0) continue;
    for (std::size_t i = 1; i + 1 < n; ++i)
      distance[order[i]] += (front[order[i + 1]][m] - front[order[i - 1]][m]) / range;
  }
  return distance;
}

Ranking rank_population(const std::vector<ObjectiveVector>& points,
                        const std::vector<bool>& valid) {
  if (points.size() != valid.size())
    throw std::invalid_argument("rank_population: points and valid flags differ in size");
  std::vector<std::size_t> valid_index, invalid_index;
  std::vector<ObjectiveVector> valid_points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (valid[i]) {
      valid_index.push_back(i);
      valid_points.push_back(points[i]);
    } else {
      invalid_index.push_back(i);
    }
  }
  Ranking ranking;
  ranking.rank.assign(points.size(), 0);
  ranking.crowding.assign(points.size(), 0.0);
  for (const auto& local_front : non_dominated_fronts(valid_points)) {
    std::vector<ObjectiveVector> front_points;
    std::vector<std::size_t> front;
    for (std::size_t k : local_front) {
      front.push_back(valid_index[k]);
      front_points.push_back(valid_points[k]);
    }
    const std::vector<double> crowding = crowding_distances(front_points);
    for (std::size_t k = 0; k < front.size(); ++k) {
      ranking.rank[front[k]] = ranking.fronts.size();
      ranking.crowding[front[k]] = crowding[k];
    }
    ranking.fronts.push_back(std::move(front));
  }
  if (!invalid_index.empty()) {
    for (std::size_t i : invalid_index) ranking.rank[i] = ranking.fronts.size();
    ranking.fronts.push_back(std::move(invalid_index));
  }
  return ranking;
}

}  // namespace tres::optimizer
