#include "optimizer/hypervolume.hpp"

#include <algorithm>
#include <cstddef>
#include <iterator>

namespace tres::optimizer {

double hypervolume_2d(std::vector<Point2> points, Point2 reference) {
  std::erase_if(points,
                [&](const Point2& p) { return p[0] <= reference[0] || p[1] <= reference[1]; });
  // Sweep from the largest first objective down: each point that raises the best second
  // objective seen so far adds the strip between the old and the new best.
  std::sort(points.begin(), points.end(), [](const Point2& a, const Point2& b) {
    return a[0] != b[0] ? a[0] > b[0] : a[1] > b[1];
  });
  double area = 0;
  double best_second = reference[1];
  for (const Point2& p : points) {
    if (p[1] <= best_second) continue;
    area += (p[0] - reference[0]) * (p[1] - best_second);
    best_second = p[1];
  }
  return area;
}

}  // namespace tres::optimizer
