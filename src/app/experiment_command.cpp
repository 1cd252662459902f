#include "app/commands.hpp"
namespace tres::app {
void add_experiment_command(CLI::App&) {}
}  // namespace tres::app
