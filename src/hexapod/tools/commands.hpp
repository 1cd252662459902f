#pragma once
// The hexapod's own commands: tools of its physics and its simulated robot that no other
// platform has (yet): tres eval, render, validate, self-modeling and identify. The command
// line registers them beside the generic commands of src/cli.
#include <CLI/CLI.hpp>

namespace tres::hexapod::tools {

void add_eval_command(CLI::App& app);
void add_identify_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_self_modeling_command(CLI::App& app);
void add_validate_command(CLI::App& app);

// All of the above.
inline void add_commands(CLI::App& app) {
  add_eval_command(app);
  add_self_modeling_command(app);
  add_render_command(app);
  add_validate_command(app);
  add_identify_command(app);
}

}  // namespace tres::hexapod::tools
