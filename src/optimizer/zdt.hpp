#pragma once
// Zitzler, Deb & Thiele's (2000) two-objective test problems ZDT1, ZDT2, ZDT3: n variables in
// [0, 1] (30 in the literature), both objectives MINIMIZED. Negate them for the maximizing
// optimizer. Known Pareto fronts (g = 1, x_2..x_n = 0), for f1 in [0, 1]:
//   ZDT1: f2 = 1 - sqrt(f1)                    (convex)
//   ZDT2: f2 = 1 - f1^2                        (concave)
//   ZDT3: f2 = 1 - sqrt(f1) - f1 sin(10 pi f1)  (five disconnected pieces)
#include <array>
#include <cstddef>
#include <span>

namespace tres::optimizer {

inline constexpr std::size_t kZdtVariables = 30;

// Each throws std::invalid_argument on fewer than two variables.
std::array<double, 2> zdt1(std::span<const double> x);
std::array<double, 2> zdt2(std::span<const double> x);
std::array<double, 2> zdt3(std::span<const double> x);

}  // namespace tres::optimizer
