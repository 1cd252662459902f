#pragma once
// --platform, as every command that runs a robot takes it.
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "platforms/platforms.hpp"

namespace tres::cli {

inline CLI::Option* add_platform_option(CLI::App& cmd, std::string& platform) {
  return cmd.add_option(
      "--platform", platform,
      fmt::format("The kind of robot: {} [{}]", platforms::names(), platforms::kDefaultPlatform));
}

}  // namespace tres::cli
