#pragma once
// Descriptive statistics on samples of doubles.
#include <span>

namespace tres::stats {

double mean(std::span<const double> xs);
// Pearson's correlation coefficient; throws std::invalid_argument on unequal sizes, fewer than
// two points, or a constant sample (the coefficient is undefined there, not zero).
double pearson(std::span<const double> xs, std::span<const double> ys);
// Median (the mean of the two middle values for an even count); throws on an empty sample.
double median(std::span<const double> xs);
// Quantile q in [0, 1] with linear interpolation between order statistics (R's type 7; q = 0.5
// is the median); throws on an empty sample or q outside [0, 1].
double quantile(std::span<const double> xs, double q);

}  // namespace tres::stats
