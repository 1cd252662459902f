#pragma once
// A legged platform's controller is a list of numbers in [0, 1] (amplitudes and phases of its
// oscillators, each platform reads them its own way); this is the rule every platform checks.
#include <cstddef>
#include <span>
#include <string>

namespace tres::legged {

// core::InputError naming the first parameter that is not a finite number in [0, 1].
void check_unit_parameters(std::span<const double> parameters);

// The same, after core::InputError unless there are `count` of them ("a `robot` controller
// has 24 parameters, not 23").
void check_controller_parameters(std::span<const double> parameters, std::size_t count,
                                 const std::string& robot);

}  // namespace tres::legged
