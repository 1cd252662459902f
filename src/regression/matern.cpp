#include "regression/matern.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::regression {

double distance(std::span<const double> a, std::span<const double> b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

double matern52(double r, double length, double signal) {
  const double s = std::sqrt(5.0) * r / length;
  return signal * (1 + s + s * s / 3) * std::exp(-s);
}

double base_length_scale(const std::vector<Row>& rows) {
  std::vector<double> distances;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = i + 1; j < rows.size(); ++j)
      if (const double d = distance(rows[i], rows[j]); d > 0) distances.push_back(d);
  if (distances.empty()) return 0.5 * std::sqrt(static_cast<double>(rows.at(0).size()));
  const auto middle = distances.begin() + distances.size() / 2;
  std::nth_element(distances.begin(), middle, distances.end());
  return *middle;
}

std::vector<double> length_scales(const std::optional<double>& fixed,
                                  const std::vector<double>& factors,
                                  const std::vector<Row>& rows) {
  if (fixed) return {*fixed};
  const double base = base_length_scale(rows);
  std::vector<double> lengths;
  for (double f : factors) lengths.push_back(f * base);
  return lengths;
}

void check_rows(const std::vector<Row>& rows, const char* who) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != rows[0].size() || rows[i].empty())
      throw core::InputError(
          fmt::format("{}: row {} has {} values, row 1 has {}; all must have the same, at least 1",
                      who, i + 1, rows[i].size(), rows[0].size()));
    for (double v : rows[i])
      if (!std::isfinite(v))
        throw core::InputError(
            fmt::format("{}: row {} has a value that is not finite", who, i + 1));
  }
}

}  // namespace tres::regression
