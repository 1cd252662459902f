#pragma once
// Each subcommand of the `tres` program registers itself on the top-level CLI11 app.
#include <CLI/CLI.hpp>

namespace tres::cli {

void add_adapt_command(CLI::App& app);
void add_campaign_command(CLI::App& app);
void add_experiment_command(CLI::App& app);
void add_ite_map_command(CLI::App& app);
void add_model_command(CLI::App& app);
void add_robot_server_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_predefined_command(CLI::App& app);
void add_summarize_command(CLI::App& app);
// Reads the other commands at run time: any place among them.
void add_help_markdown_command(CLI::App& app);

}  // namespace tres::cli
