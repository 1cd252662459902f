#pragma once
// Pareto ranking for NSGA-II (Deb et al. 2002). Every objective is MAXIMIZED.
#include <cstddef>
#include <vector>

namespace tres::optimizer {

using ObjectiveVector = std::vector<double>;

// True when `a` is at least as good as `b` on every objective and strictly better on one
// (maximization). Both must have the same size.
bool dominates(const ObjectiveVector& a, const ObjectiveVector& b);

// Fast non-dominated sorting: fronts[0] holds the indices of the non-dominated points, fronts[1]
// those dominated only by points of fronts[0], and so on. Indices ascend within a front.
std::vector<std::vector<std::size_t>> non_dominated_fronts(
    const std::vector<ObjectiveVector>& points);

// Crowding distance of each point of one front (same order as `front`): for every objective the
// two extreme points get +infinity and the others add the gap between their neighbours divided
// by the objective's range on the front; an objective with zero range adds nothing.
std::vector<double> crowding_distances(const std::vector<ObjectiveVector>& front);

// Fronts, rank and crowding of a population in which some points may be invalid (their
// evaluation failed): an invalid point is dominated by every valid one, and invalid points do
// not dominate each other, so they all form one last front with crowding 0.
struct Ranking {
  std::vector<std::vector<std::size_t>> fronts;  // fronts[r]: indices of the points of rank r
  std::vector<std::size_t> rank;                 // per point; 0 = non-dominated
  std::vector<double> crowding;                  // per point, within its own front
};
Ranking rank_population(const std::vector<ObjectiveVector>& points, const std::vector<bool>& valid);

}  // namespace tres::optimizer
