// --help of tres eval and tres render describes the chosen platform's controller and damage,
// and tres adapt's its damage, whichever side of --help --platform stands.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "hexapod/tools/commands.hpp"

namespace tres::hexapod::tools {
namespace {

// The descriptions of `command`'s options after parsing `arguments` up to the call for help.
std::string option_help(const std::string& command, std::vector<std::string> arguments,
                        const std::string& option) {
  CLI::App app;
  add_commands(app);
  cli::add_adapt_command(app);
  std::reverse(arguments.begin(), arguments.end());  // CLI11 takes them last first
  try {
    app.parse(arguments);
  } catch (const CLI::CallForHelp&) {
  }
  return app.get_subcommand(command)->get_option(option)->get_description();
}

TEST(PlatformHelp, EvalRenderAndAdaptDescribeTheChosenPlatformsDamage) {
  for (const std::string command : {"eval", "render"}) {
    const std::string hexapod = option_help(command, {command, "--help"}, "--damage");
    EXPECT_NE(hexapod.find("A..G"), std::string::npos) << hexapod;
    for (const auto& arguments :
         {std::vector<std::string>{command, "--platform", "quadruped", "--help"},
          std::vector<std::string>{command, "--help", "--platform", "quadruped"}}) {
      const std::string damage = option_help(command, arguments, "--damage");
      EXPECT_NE(damage.find("lost-leg"), std::string::npos) << damage;
      EXPECT_EQ(damage.find("A..G"), std::string::npos) << damage;
      EXPECT_NE(option_help(command, arguments, "--controller").find("numbers in [0, 1]"),
                std::string::npos);
    }
  }
  const std::string adapt = option_help("adapt", {"adapt", "--help"}, "--damage");
  EXPECT_NE(adapt.find("A..G"), std::string::npos) << adapt;
  for (const auto& arguments :
       {std::vector<std::string>{"adapt", "--platform", "quadruped", "--help"},
        std::vector<std::string>{"adapt", "--help", "--platform", "quadruped"}}) {
    const std::string damage = option_help("adapt", arguments, "--damage");
    EXPECT_NE(damage.find("lost-leg"), std::string::npos) << damage;
    EXPECT_EQ(damage.find("A..G"), std::string::npos) << damage;
  }
  const std::string table =
      option_help("eval", {"eval", "--platform", "quadruped", "--help"}, "--table");
  EXPECT_NE(table.find("short-shin"), std::string::npos) << table;
  EXPECT_EQ(table.find("A-G"), std::string::npos) << table;
}

}  // namespace
}  // namespace tres::hexapod::tools
