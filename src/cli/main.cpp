#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "hexapod/tools/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tres: T-Resilience, fast damage recovery for legged robots (Koos et al. 2013)"};
  app.require_subcommand(1);
  tres::cli::add_adapt_command(app);
  tres::cli::add_campaign_command(app);
  tres::cli::add_experiment_command(app);
  tres::cli::add_robot_server_command(app);
  tres::cli::add_report_command(app);
  tres::cli::add_predefined_command(app);
  tres::cli::add_ite_map_command(app);
  tres::cli::add_summarize_command(app);
  tres::cli::add_model_command(app);
  tres::cli::add_help_markdown_command(app);
  tres::hexapod::tools::add_commands(app);  // the hexapod's own: eval, render, ...
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a bad command line is bad input, like InputError.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const tres::core::InputError& e) {
    fmt::print(stderr, "tres: error: {}\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the places that check paths did not foresee: said without the library's words.
    fmt::print(stderr, "tres: error: cannot use '{}': {}\n", e.path1().string(),
               e.code().message());
    return 2;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "tres: error: not enough memory for this command: give smaller sizes (tres "
               "COMMAND --help states each one's maximum)\n");
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "tres: failed: {}\n", e.what());
    return 1;
  }
  return 0;
}
