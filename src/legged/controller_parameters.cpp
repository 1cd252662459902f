#include "legged/controller_parameters.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::legged {

void check_unit_parameters(std::span<const double> parameters) {
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const double p = parameters[i];
    if (!std::isfinite(p) || p < 0.0 || p > 1.0)
      throw core::InputError(fmt::format(
          "controller parameter {} is {}; every parameter must be a number in [0, 1]", i, p));
  }
}

void check_controller_parameters(std::span<const double> parameters, std::size_t count,
                                 const std::string& robot) {
  if (parameters.size() != count)
    throw core::InputError(
        fmt::format("a {} controller has {} parameters, not {}", robot, count, parameters.size()));
  check_unit_parameters(parameters);
}

}  // namespace tres::legged
