#include "hexapod/platform/controller_source.hpp"

#include <charconv>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace tres::hexapod {
namespace {

using core::InputError;

hexapod::Controller from_json_file(const std::string& path) {
  const nlohmann::json json = core::read_json_file(path, "controller file");
  const nlohmann::json& list =
      json.is_object() && json.contains("controller") ? json["controller"] : json;
  if (!list.is_array() || list.size() != hexapod::kControllerParameters)
    throw InputError(
        fmt::format("controller file '{}' must hold an array of {} numbers, or an "
                    "object with such an array under \"controller\"",
                    path, hexapod::kControllerParameters));
  hexapod::Controller c;
  for (int i = 0; i < hexapod::kControllerParameters; ++i) {
    if (!list[i].is_number())
      throw InputError(fmt::format("controller file '{}': entry {} is not a number", path, i));
    c.parameters[i] = list[i].get<double>();
  }
  hexapod::validate(c);
  return c;
}

}  // namespace

hexapod::Controller load_controller(const std::string& source) {
  if (source == "reference") return hexapod::reference_gait();
  if (source.starts_with("random:")) {
    const std::string digits = source.substr(7);
    std::uint64_t seed = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), seed);
    if (digits.empty() || error != std::errc{} || end != digits.data() + digits.size())
      throw InputError(
          fmt::format("controller '{}': the seed must be a non-negative integer", source));
    return hexapod::random_controller(seed);
  }
  if (source.ends_with(".json")) return from_json_file(source);
  if (source.find(',') != std::string::npos) return hexapod::parse_controller_list(source);
  throw InputError(fmt::format("unknown controller '{}'; allowed: {}", source, kControllerHelp));
}

}  // namespace tres::hexapod
