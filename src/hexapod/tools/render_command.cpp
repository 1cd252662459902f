// tres render: one 3 s trial drawn to a video (MP4, GIF) or a strip of frames (PNG).
#include <algorithm>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/whole_number_option.hpp"
#include "harness/platform_tools.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "hexapod/platform/render_trial.hpp"
#include "hexapod/tools/commands.hpp"
#include "hexapod/tools/platform_help.hpp"
#include "render/ffmpeg.hpp"

namespace tres::hexapod::tools {

namespace {

using namespace tres::hexapod;

struct RenderOptions {
  std::string controller = "reference";
  std::string damage = "none";
  std::string on = "self-model";
  std::string out;
  render::VideoSettings video;
  std::string platform = kPlatformName;
};

// The controller as the user named it, short enough for a panel's title.
std::string controller_title(const std::string& given) {
  constexpr std::size_t kMax = 32;
  return given.size() <= kMax ? given : fmt::format("{}...", given.substr(0, kMax - 3));
}

void run_render(const RenderOptions& o) {
  if (o.platform != kPlatformName)
    return harness::render_on_platform(
        {o.platform, o.controller, o.damage, "robot", 1, false, false}, o.out);
  const Controller controller =
      to_controller(harness::platform_controller(hexapod_platform(), o.controller));
  const Damage damage = parse_damage(o.damage);
  const Engine engine = o.on == "robot" ? Engine::robot : Engine::self_model;
  if (engine == Engine::self_model && !damage.none())
    throw core::InputError(
        "--damage applies to the robot only: the self-model is always the undamaged robot (use "
        "--on robot)");
  render::check_video_settings(o.video);
  render::output_format(o.out);  // refuses a bad extension before anything runs

  render::TrialPanel panel = record_trial(engine, controller, damage, o.video);
  panel.title = fmt::format("{}: {}", engine == Engine::robot ? "robot" : "self-model",
                            controller_title(o.controller));
  const std::string caption =
      engine == Engine::robot ? fmt::format("damage {}", to_string(damage)) : "undamaged";
  const MujocoHexapod scene(paper_hexapod(), damage);
  render::render_trials(scene, {&panel, 1}, o.video, caption, o.out);
  const double distance = panel.poses.back().position[0] - panel.start_x;
  const std::size_t frames = panel.poses.size();
  const std::string what =
      render::output_format(o.out) == render::OutputFormat::png
          ? fmt::format("a strip of {} frames", std::min<std::size_t>(o.video.strip_frames, frames))
          : fmt::format("{} frames at {} fps", frames, o.video.fps);
  fmt::print("wrote {} ({} of {}x{}; distance {:+.3f} m)\n", o.out, what, o.video.width,
             o.video.height, distance);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw one 3 s trial offscreen to an MP4 or GIF video, or a PNG strip of frames");
  PlatformOptions described;
  described.controller =
      cmd->add_option("--controller", o->controller, controller_help(hexapod_help()))
          ->capture_default_str();
  described.damage =
      cmd->add_option("--damage", o->damage, harness::damage_option_help(hexapod_help()))
          ->capture_default_str();
  cmd->add_option("--on", o->on, "Whose trial to draw")
      ->check(CLI::IsMember({"self-model", "robot"}))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output file: .mp4, .gif, or .png (a strip of frames)")
      ->required();
  // At most an 8K picture, 240 frames a second, 100 frames in a strip: beyond, the frames
  // would not fit in memory.
  cmd->add_option("--width", o->video.width, "Picture width [pixels], even")
      ->check(core::whole_number(16, 7680))
      ->capture_default_str();
  cmd->add_option("--height", o->video.height, "Picture height [pixels], even")
      ->check(core::whole_number(16, 4320))
      ->capture_default_str();
  cmd->add_option("--fps", o->video.fps, "Frames per second of trial time")
      ->check(CLI::Range(1.0, 240.0))
      ->capture_default_str();
  cmd->add_option("--strip-frames", o->video.strip_frames, "Frames in a PNG strip")
      ->check(core::whole_number(1, 100))
      ->capture_default_str();
  auto* platform =
      cmd->add_option("--platform", o->platform,
                      "Another platform (a robot description: FILE.json or a shipped name): the "
                      "controller next to the reference controller on its damaged simulated robot: "
                      "--out FILE.mp4 (side by side), FILE.png (a strip of frames of each) or a "
                      "directory for both (render.mp4, render.png); the other options are the "
                      "hexapod's")
          ->capture_default_str();
  describe_chosen_platform(platform, described);
  cmd->callback([o] { run_render(*o); });
}

}  // namespace tres::hexapod::tools
