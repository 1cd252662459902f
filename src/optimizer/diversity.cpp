#include "optimizer/diversity.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace tres::optimizer {

namespace {

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(sum);
}

}  // namespace

std::vector<double> mean_distance_to_others(const std::vector<std::vector<double>>& points) {
  const std::size_t n = points.size();
  std::vector<double> total(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (points[i].size() != points[0].size())
      throw std::invalid_argument("mean_distance_to_others: points differ in dimension");
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = distance(points[i], points[j]);
      total[i] += d;
      total[j] += d;
    }
  }
  if (n > 1)
    for (double& t : total) t /= static_cast<double>(n - 1);
  return total;
}

}  // namespace tres::optimizer
