#pragma once
// Descriptive statistics on samples of doubles.
#include <span>

namespace tres::stats {

double mean(std::span<const double> xs);
// Pearson's correlation coefficient; throws std::invalid_argument on unequal sizes, fewer than
// two points, or a constant sample (the coefficient is undefined there, not zero).
double pearson(std::span<const double> xs, std::span<const double> ys);
// Quantile q in [0, 1] by linear interpolation between order statistics (R's type 7, NumPy's
// and matplotlib's default, so box plots drawn from our numbers agree); throws on an empty
// sample or q outside [0, 1].
double quantile(std::span<const double> xs, double q);
// Median (the mean of the two middle values for an even count); throws on an empty sample.
double median(std::span<const double> xs);

struct Quartiles {
  double lower = 0, median = 0, upper = 0;
};
Quartiles quartiles(std::span<const double> xs);

}  // namespace tres::stats
