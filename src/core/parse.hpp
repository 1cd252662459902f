#pragma once
// Reading user input: numbers in text, JSON files. Failures are core::InputError naming
// what was being read.
#include <fstream>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace tres::core {

// The whole of `text` (surrounding blanks allowed) as a number, or nothing.
inline std::optional<double> parse_number(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (text.find_first_not_of(" \t", used) != std::string::npos) return std::nullopt;
  return value;
}

// `what` names the file for the user, e.g. "damage file".
inline nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream file(path);
  if (!file) throw InputError(fmt::format("cannot open {} '{}'", what, path));
  try {
    return nlohmann::json::parse(file);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{} '{}' is not valid JSON: {}", what, path, e.what()));
  }
}

}  // namespace tres::core
