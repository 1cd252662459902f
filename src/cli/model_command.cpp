// tres model: the MuJoCo model of the (damaged) robot, to open in MuJoCo's own viewer.
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/platform_option.hpp"
#include "core/error.hpp"
#include "platforms/platforms.hpp"

namespace tres::cli {

namespace {

struct ModelOptions {
  std::string platform = platforms::kDefaultPlatform, damage = "none", out;
};

void write_model(const ModelOptions& o) {
  const platforms::Choice choice = platforms::choose(o.platform);
  const std::optional<platform::ModelFile> model =
      choice->mujoco_model(choice->parse_damage(o.damage));
  if (!model)
    throw core::InputError(
        fmt::format("the {} platform has no MuJoCo model to write", choice->name()));
  if (o.out.empty()) {
    if (model->extension != "xml")
      throw core::InputError(fmt::format(
          "the {} platform's model is a compiled MuJoCo model (binary): give --out FILE.{}",
          choice->name(), model->extension));
    fmt::print("{}", model->bytes);
  } else {
    if (std::filesystem::path(o.out).extension() != "." + model->extension)
      throw core::InputError(fmt::format("the {} platform writes a .{} file; --out is '{}'",
                                         choice->name(), model->extension, o.out));
    std::ofstream file(o.out, std::ios::binary);
    if (!(file << model->bytes)) throw std::runtime_error(fmt::format("cannot write '{}'", o.out));
    fmt::print(stderr, "wrote {} (open it with MuJoCo's 'simulate' viewer)\n", o.out);
  }
  if (!model->caveat.empty()) fmt::print(stderr, "note: {}\n", model->caveat);
}

}  // namespace

void add_model_command(CLI::App& app) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "model",
      "Write the MuJoCo model of the robot's self-model with a damage, for MuJoCo's viewer: MJCF "
      "for the hexapod, a compiled model (.mjb) for a robot description");
  add_platform_option(*cmd, o->platform)->capture_default_str();
  cmd->add_option("--damage", o->damage, "Damage (same syntax as tres eval)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "File to write (default: standard output, MJCF only)");
  cmd->callback([o] { write_model(*o); });
}

}  // namespace tres::cli
