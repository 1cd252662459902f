#pragma once
// Reading user input: numbers in text, JSON files (core/json_input.hpp). Failures are
// core::InputError naming what was being read.
#include <charconv>
#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "core/error.hpp"
#include "core/json_input.hpp"

namespace tres::core {

namespace parse_detail {

// `text` without surrounding blanks.
inline std::string_view trimmed(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

}  // namespace parse_detail

// The whole of `text` (surrounding blanks allowed) as a decimal number, or nothing. Hex
// floats ("0x1p-1") are refused: nobody types them on purpose, and std::stod took them.
// "inf" and "nan" are read as such; callers that need a finite value check it.
inline std::optional<double> parse_number(const std::string& text) {
  const std::string_view digits = parse_detail::trimmed(text);
  const char* begin = digits.data();
  const char* end = digits.data() + digits.size();
  const bool plus = begin != end && *begin == '+';  // std::stod took a leading '+'
  if (plus) ++begin;
  if (begin == end || *begin == '+' || (plus && *begin == '-')) return std::nullopt;
  double value = 0;
  const auto [stop, error] = std::from_chars(begin, end, value, std::chars_format::general);
  if (error != std::errc{} || stop != end) return std::nullopt;
  return value;
}

// The whole of `text` (surrounding blanks allowed) as a whole number of type T, or nothing
// when it is not one or does not fit T: "-1" is no std::uint64_t (it does not wrap), and
// neither is "18446744073709551616".
template <std::integral T>
std::optional<T> parse_integer(const std::string& text) {
  const std::string_view digits = parse_detail::trimmed(text);
  if (digits.empty() || digits.front() == '+') return std::nullopt;
  T value{};
  const auto [stop, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc{} || stop != digits.data() + digits.size()) return std::nullopt;
  return value;
}

}  // namespace tres::core
