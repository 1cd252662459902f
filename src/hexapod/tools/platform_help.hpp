#pragma once
// --help of the commands that take --platform: the options a platform reads its own way
// (--controller, --damage, the named cases) are described as the chosen platform reads them,
// the hexapod's without --platform. CLI11 runs an option's callback before it prints help,
// so `tres eval --help --platform quadruped` describes the quadruped in either order.
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "harness/platform_tools.hpp"
#include "hexapod/platform/hexapod_platform.hpp"

namespace tres::hexapod::tools {

struct PlatformOptions {
  CLI::Option* controller = nullptr;
  CLI::Option* damage = nullptr;
  CLI::Option* table = nullptr;  // --table, where the command has it
};

inline std::string controller_help(const harness::PlatformHelp& help) {
  return "Controller: " + help.controller;
}

// `platform`'s callback rewrites the descriptions of `options` for the platform given.
inline void describe_chosen_platform(CLI::Option* platform, const PlatformOptions& options) {
  platform->each([options](const std::string& name) {
    if (name == kPlatformName) return;
    const harness::PlatformHelp help = harness::platform_help(name);
    options.controller->description(controller_help(help));
    options.damage->description(harness::damage_option_help(help));
    if (options.table)
      options.table->description(fmt::format(
          "Reference gait on the robot undamaged and in each named case ({}), ground truth and "
          "estimate",
          help.cases.empty() ? "none" : help.cases));
  });
}

// The hexapod's, the descriptions without --platform.
inline harness::PlatformHelp hexapod_help() {
  return {harness::controller_syntax(hexapod_platform()), hexapod_platform().damage_syntax(), ""};
}

}  // namespace tres::hexapod::tools
