#pragma once
// An algorithm's own option (harness::AlgorithmOption) on a command line, as its declaration
// says: a text or a whole number (within its minimum and maximum). tres adapt and tres campaign
// both register them so.
#include <functional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "core/whole_number_option.hpp"
#include "harness/adapt.hpp"
#include "harness/adapt_algorithms.hpp"

namespace tres::cli {

inline CLI::Option* add_algorithm_option(CLI::App& cmd, const harness::AlgorithmOption& option,
                                         const std::string& help,
                                         std::function<void(harness::OptionValue)> set) {
  if (option.text)
    return cmd.add_option_function<std::string>(
        option.flag, [set](const std::string& value) { set(value); }, help);
  return cmd
      .add_option_function<long long>(
          option.flag, [set](const long long& value) { set(value); }, help)
      ->check(core::whole_number<long long>(option.minimum, option.maximum));
}

// The range check of the whole-number algorithm option `flag` (its declaration's minimum and
// maximum), for another command that takes the same size.
inline CLI::Validator algorithm_option_range(const std::string& flag) {
  for (const harness::AlgorithmFlag& f : harness::algorithm_flags())
    if (f.option.flag == flag && !f.option.text)
      return core::whole_number<long long>(f.option.minimum, f.option.maximum);
  throw std::logic_error(flag + " is no whole-number algorithm option");
}

}  // namespace tres::cli
