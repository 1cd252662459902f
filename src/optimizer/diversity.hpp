#pragma once
// Diversity of each member of a population, for use as a population objective.
#include <vector>

namespace tres::optimizer {

// For every point, its mean Euclidean distance to the other points (0 for a lone point). All
// points must have the same dimension.
std::vector<double> mean_distance_to_others(const std::vector<std::vector<double>>& points);

}  // namespace tres::optimizer
