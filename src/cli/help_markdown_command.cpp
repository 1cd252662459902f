// tres help-markdown COMMAND [SUBCOMMAND]: a command's options as a Markdown table, read from
// the same CLI11 declarations as its --help, so the tables in docs/ cannot drift from it
// (scripts/update-option-tables.py writes them there; a test compares).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "core/error.hpp"

namespace tres::cli {

namespace {

// A cell of a Markdown table: one line, its pipes escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string option_names(const CLI::Option& option) {
  if (option.get_positional()) return fmt::format("`{}` (positional)", option.get_name(true));
  std::vector<std::string> names;
  for (const std::string& name : option.get_snames()) names.push_back("`-" + name + "`");
  for (const std::string& name : option.get_lnames()) names.push_back("`--" + name + "`");
  return fmt::format("{}", fmt::join(names, ", "));
}

// Its type and range as --help prints them; "flag" for a flag without a value.
std::string value_of(const CLI::Option& option) {
  if (option.get_expected_min() == 0 && !option.get_positional()) return "flag";
  std::string value = "`" + option.get_type_name() + "`";
  if (option.get_items_expected_max() > 1) value += " ...";
  if (option.get_required()) value += ", required";
  return value;
}

// Its description; a default CLI11 knows is added as the hand-written ones read: "[default]".
std::string meaning_of(const CLI::Option& option) {
  const std::string& given = option.get_default_str();
  return option.get_description() + (given.empty() ? "" : " [" + given + "]");
}

const CLI::App& find_command(const CLI::App& root, const std::vector<std::string>& path) {
  const CLI::App* command = &root;
  std::string so_far = "tres";
  for (const std::string& name : path) {
    const std::vector<const CLI::App*> found =
        command->get_subcommands([&](const CLI::App* sub) { return sub->get_name() == name; });
    if (found.empty())
      throw core::InputError(
          fmt::format("'{}' is no command of {}: see {} --help", name, so_far, so_far));
    command = found.front();
    so_far += " " + name;
  }
  return *command;
}

std::string options_table(const CLI::App& command) {
  std::string table = "| option | value | meaning |\n|---|---|---|\n";
  for (const CLI::Option* option : command.get_options()) {
    if (option == command.get_help_ptr()) continue;
    table += fmt::format("| {} | {} | {} |\n", option_names(*option), cell(value_of(*option)),
                         cell(meaning_of(*option)));
  }
  return table;
}

}  // namespace

void add_help_markdown_command(CLI::App& app) {
  auto path = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd =
      app.add_subcommand("help-markdown",
                         "Print a command's options as a Markdown table (the tables of docs/, "
                         "scripts/update-option-tables.py)");
  cmd->add_option("command", *path,
                  "The command, and its subcommand if it has one (validate "
                  "timestep)")
      ->required();
  const CLI::App* root = &app;
  cmd->callback([root, path] { fmt::print("{}", options_table(find_command(*root, *path))); });
}

}  // namespace tres::cli
