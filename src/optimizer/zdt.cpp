#include "optimizer/zdt.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tres::optimizer {

namespace {

// g(x) = 1 + 9 * mean(x_2..x_n): 1 on the Pareto front.
double zdt_g(std::span<const double> x) {
  if (x.size() < 2) throw std::invalid_argument("ZDT problems need at least two variables");
  double sum = 0;
  for (std::size_t i = 1; i < x.size(); ++i) sum += x[i];
  return 1.0 + 9.0 * sum / static_cast<double>(x.size() - 1);
}

}  // namespace

std::array<double, 2> zdt1(std::span<const double> x) {
  const double g = zdt_g(x), f1 = x[0];
  return {f1, g * (1.0 - std::sqrt(f1 / g))};
}

std::array<double, 2> zdt2(std::span<const double> x) {
  const double g = zdt_g(x), f1 = x[0];
  return {f1, g * (1.0 - (f1 / g) * (f1 / g))};
}

std::array<double, 2> zdt3(std::span<const double> x) {
  const double g = zdt_g(x), f1 = x[0];
  return {f1, g * (1.0 - std::sqrt(f1 / g) - (f1 / g) * std::sin(10.0 * std::numbers::pi * f1))};
}

}  // namespace tres::optimizer
