#pragma once
// Exact hypervolume of a set of points in two dimensions, for MAXIMIZED objectives (like the
// rest of this optimizer): the area of the region that some point dominates and that dominates
// the reference point. To measure a minimization front against a reference point r, negate
// both the points and r.
#include <array>
#include <vector>

namespace tres::optimizer {

using Point2 = std::array<double, 2>;

// Points that do not strictly exceed the reference on both objectives add nothing; dominated
// and duplicate points are allowed and add nothing either. O(n log n).
double hypervolume_2d(std::vector<Point2> points, Point2 reference);

}  // namespace tres::optimizer
