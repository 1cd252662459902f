// tres model: the MJCF of the (damaged) robot, to open in MuJoCo's own viewer.
#include <fstream>

#include <fmt/format.h>

#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/tools/commands.hpp"

namespace tres::hexapod::tools {

void add_model_command(CLI::App& app) {
  auto damage = std::make_shared<std::string>("none");
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "model", "Write the MuJoCo model (MJCF) of the robot with a damage, for MuJoCo's viewer");
  cmd->add_option("--damage", *damage, "Damage (same syntax as tres eval)")->capture_default_str();
  cmd->add_option("--out", *out, "File to write (default: standard output)");
  cmd->callback([damage, out] {
    // Compiling the model checks that MuJoCo accepts what we write.
    const hexapod::MujocoHexapod model(hexapod::paper_hexapod(), hexapod::parse_damage(*damage));
    if (out->empty()) {
      fmt::print("{}", model.mjcf());
      return;
    }
    std::ofstream file(*out);
    if (!(file << model.mjcf())) throw std::runtime_error(fmt::format("cannot write '{}'", *out));
    fmt::print(stderr, "wrote {} (open it with MuJoCo's 'simulate' viewer)\n", *out);
  });
}

}  // namespace tres::hexapod::tools
