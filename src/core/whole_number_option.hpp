#pragma once
// A whole number on the command line, checked as the text it is before CLI11 converts it:
// CLI11 clamps a number beyond its type (18446744073709551616 became 2^64 - 1, silently), and
// every size has a maximum that --help and the refusal state.
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "core/parse.hpp"

namespace tres::core {

template <std::integral T>
CLI::Validator whole_number(T minimum, T maximum) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::optional<T> value = parse_integer<T>(text);
        if (value && *value >= minimum && *value <= maximum) return {};
        return fmt::format("'{}' is not allowed: give a whole number from {} to {}", text, minimum,
                           maximum);
      },
      fmt::format("{}..{}", minimum, maximum));
}

// A seed: any 64-bit whole number, and nothing beyond.
inline CLI::Validator seed_number() {
  return whole_number<std::uint64_t>(0, std::numeric_limits<std::uint64_t>::max());
}

}  // namespace tres::core
