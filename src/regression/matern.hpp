#pragma once
// The Matern 5/2 kernel and the length-scale rule shared by the Gaussian-process regressor and
// classifier of this room.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "regression/regressor.hpp"

namespace tres::regression {

double distance(std::span<const double> a, std::span<const double> b);
// s2 (1 + sqrt(5) r / l + 5 r^2 / (3 l^2)) exp(-sqrt(5) r / l)
double matern52(double r, double length, double signal);
// The median of the distances between distinct rows, or (all rows equal) half the diagonal of
// the unit cube of the rows' dimension: the base every length-scale factor multiplies.
double base_length_scale(const std::vector<Row>& rows);
// The length scales a fit chooses among: `fixed` alone, or each factor times
// base_length_scale(rows).
std::vector<double> length_scales(const std::optional<double>& fixed,
                                  const std::vector<double>& factors, const std::vector<Row>& rows);
// core::InputError (prefixed with `who`) unless the rows are non-empty, of one size and finite.
void check_rows(const std::vector<Row>& rows, const char* who);

}  // namespace tres::regression
