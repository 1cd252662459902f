#include "app/commands.hpp"
namespace tres::app {
void add_predefined_command(CLI::App&) {}
}  // namespace tres::app
