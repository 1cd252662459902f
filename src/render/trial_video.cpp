#include "render/trial_video.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "core/error.hpp"
#include "render/offscreen_context.hpp"
#include "render/replay.hpp"

namespace tres::render {
namespace {

using hexapod::RobotPose;

constexpr int kMaxGeoms = 2000;
constexpr double kGridStep = 0.1;       // ground grid spacing [m]
constexpr double kGridReach = 1.5;      // grid drawn this far around the body [m]
constexpr double kPathRadius = 0.004;   // body path on the floor [m]
constexpr double kPathSpacing = 0.005;  // a path point every this many metres at least
const float kGridColour[4] = {0.55f, 0.55f, 0.58f, 1};
const float kStartColour[4] = {0.10f, 0.60f, 0.20f, 1};
const float kPathColour[4] = {0.15f, 0.35f, 0.90f, 1};

// The model's renderer objects, bound to the offscreen context current in this thread.
class SceneRenderer {
 public:
  SceneRenderer(const hexapod::MujocoHexapod& robot, int frame_width, int frame_height)
      : replay_(robot), width_(frame_width), height_(frame_height) {
    mjModel* m = replay_.model();
    m->vis.global.offwidth = frame_width;
    m->vis.global.offheight = frame_height;
    // Software OpenGL (Mesa's llvmpipe) is the common case here: a 1024 shadow map instead
    // of MuJoCo's 4096 and no multisampling make a frame about 5 times cheaper (measured:
    // 0.5 s to 0.07 s of CPU per 640x480 frame), at the price of some aliasing far away.
    m->vis.quality.shadowsize = 1024;
    m->vis.quality.offsamples = 0;
    m->vis.headlight.ambient[0] = m->vis.headlight.ambient[1] = m->vis.headlight.ambient[2] = 0.3f;
    m->vis.headlight.diffuse[0] = m->vis.headlight.diffuse[1] = m->vis.headlight.diffuse[2] = 0.6f;
    mjv_defaultScene(&scene_);
    mjv_defaultCamera(&camera_);
    mjv_defaultOption(&option_);
    mjr_defaultContext(&context_);
    mjv_makeScene(m, &scene_, kMaxGeoms);
    mjr_makeContext(m, &context_, frame_height >= 400 ? mjFONTSCALE_150 : mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < frame_width ||
        context_.offHeight < frame_height) {
      free();
      throw OffscreenUnavailable(
          fmt::format("the OpenGL context has no {}x{} offscreen buffer", width_, height_));
    }
    camera_.type = mjCAMERA_FREE;
    camera_.distance = 1.0;
    camera_.azimuth = 60;  // from behind the robot's right side: it walks to the right
    camera_.elevation = -25;
  }
  ~SceneRenderer() { free(); }
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  const PoseReplay& replay() const { return replay_; }

  // Draws frame `k` of `panel` into the viewport (pixels from the bottom left).
  void draw(const TrialPanel& panel, std::size_t k, mjrRect viewport,
            const std::vector<std::string>& bottom_lines) {
    const RobotPose& pose = panel.poses.at(k);
    replay_.show(pose);
    const auto body = replay_.body_position();
    camera_.lookat[0] = body[0];
    camera_.lookat[1] = body[1];
    camera_.lookat[2] = 0.05;
    mjv_updateScene(replay_.model(), replay_.data(), &option_, nullptr, &camera_, mjCAT_ALL,
                    &scene_);
    add_grid(body[0], body[1]);
    add_start_line(panel.start_x, body[1]);
    add_path(panel.poses, k);
    mjr_render(viewport, &scene_, &context_);
    const double distance = pose.position[0] - panel.start_x;
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport,
                fmt::format("{}\ntime\ndistance", panel.title).c_str(),
                fmt::format(" \n{:.2f} s\n{:+.3f} m", pose.time, distance).c_str(), &context_);
    if (!bottom_lines.empty())
      mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport,
                  fmt::format("{}", fmt::join(bottom_lines, "\n")).c_str(), nullptr, &context_);
  }

  // The whole offscreen frame, top row first.
  Image capture() {
    Image image(width_, height_);
    std::vector<std::uint8_t> bottom_up(image.rgb.size());
    mjr_readPixels(bottom_up.data(), nullptr, {0, 0, width_, height_}, &context_);
    const std::size_t row = static_cast<std::size_t>(width_) * 3;
    for (int y = 0; y < height_; ++y)
      std::memcpy(image.row(y), bottom_up.data() + (height_ - 1 - y) * row, row);
    return image;
  }

 private:
  void free() {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }

  mjvGeom* new_geom() {
    if (scene_.ngeom >= scene_.maxgeom) return nullptr;  // scene full: drop decorations
    return &scene_.geoms[scene_.ngeom++];
  }

  void add_box(double x, double y, double half_x, double half_y, const float colour[4]) {
    mjvGeom* g = new_geom();
    if (!g) return;
    const mjtNum size[3] = {half_x, half_y, 0.0005};
    const mjtNum pos[3] = {x, y, 0.0005};
    mjv_initGeom(g, mjGEOM_BOX, size, pos, nullptr, colour);
    g->category = mjCAT_DECOR;
  }

  // Lines at multiples of kGridStep, fixed to the floor, around the body.
  void add_grid(double x, double y) {
    const double x0 = std::floor((x - kGridReach) / kGridStep) * kGridStep;
    const double y0 = std::floor((y - kGridReach) / kGridStep) * kGridStep;
    const int lines = static_cast<int>(2 * kGridReach / kGridStep) + 2;
    for (int i = 0; i < lines; ++i) {
      add_box(x0 + i * kGridStep, y, 0.0012, kGridReach, kGridColour);
      add_box(x, y0 + i * kGridStep, kGridReach, 0.0012, kGridColour);
    }
  }

  void add_start_line(double x, double y) {
    add_box(x, y, 0.004, kGridReach, kStartColour);
    // Raised a little above the grid so that it shows over it.
    scene_.geoms[scene_.ngeom - 1].pos[2] = 0.0008;
  }

  // The body's path on the floor, from the start to frame k.
  void add_path(const std::vector<RobotPose>& poses, std::size_t k) {
    const RobotPose* from = &poses.front();
    for (std::size_t i = 1; i <= k; ++i) {
      const RobotPose& to = poses[i];
      const double dx = to.position[0] - from->position[0], dy = to.position[1] - from->position[1];
      if (std::hypot(dx, dy) < kPathSpacing && i != k) continue;
      if (std::hypot(dx, dy) < 1e-9) continue;
      mjvGeom* g = new_geom();
      if (!g) return;
      mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, kPathColour);
      mjv_makeConnector(g, mjGEOM_CAPSULE, kPathRadius, from->position[0], from->position[1], 0.001,
                        to.position[0], to.position[1], 0.001);
      g->category = mjCAT_DECOR;
      from = &to;
    }
  }

  PoseReplay replay_;
  int width_, height_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
};

std::size_t frame_count(std::span<const TrialPanel> panels) {
  if (panels.empty()) throw std::logic_error("render_trials: no panel");
  const std::size_t frames = panels.front().poses.size();
  for (const TrialPanel& p : panels)
    if (p.poses.size() != frames || frames == 0)
      throw std::logic_error("render_trials: panels need the same, non-zero number of frames");
  return frames;
}

std::vector<std::string> bottom_lines(const std::string& caption, const PoseReplay& replay) {
  std::vector<std::string> lines;
  if (!caption.empty()) lines.push_back(caption);
  for (std::string& l : replay.legend()) lines.push_back(std::move(l));
  return lines;
}

void write_video(const hexapod::MujocoHexapod& robot, std::span<const TrialPanel> panels,
                 const VideoSettings& s, const std::string& caption,
                 const std::filesystem::path& out) {
  const std::size_t frames = frame_count(panels);
  const int width = s.width * static_cast<int>(panels.size());
  const OffscreenContext gl;
  FfmpegWriter writer(out, width, s.height, s.fps);
  SceneRenderer renderer(robot, width, s.height);
  const auto lines = bottom_lines(caption, renderer.replay());
  for (std::size_t k = 0; k < frames; ++k) {
    for (std::size_t p = 0; p < panels.size(); ++p)
      renderer.draw(panels[p], k, {static_cast<int>(p) * s.width, 0, s.width, s.height}, lines);
    writer.write(renderer.capture());
  }
  writer.finish();
}

// Frames evenly spaced from the first to the last, left to right; one row per panel.
void write_strip(const hexapod::MujocoHexapod& robot, std::span<const TrialPanel> panels,
                 const VideoSettings& s, const std::string& caption,
                 const std::filesystem::path& out) {
  const std::size_t frames = frame_count(panels);
  const int columns = static_cast<int>(std::min<std::size_t>(s.strip_frames, frames));
  const int rows = static_cast<int>(panels.size());
  Image strip(columns * s.width, rows * s.height);
  const OffscreenContext gl;
  FfmpegWriter writer(out, strip.width, strip.height, s.fps);
  SceneRenderer renderer(robot, s.width, rows * s.height);
  const auto lines = bottom_lines(caption, renderer.replay());
  for (int c = 0; c < columns; ++c) {
    const std::size_t k = columns == 1 ? 0 : c * (frames - 1) / (columns - 1);
    for (int r = 0; r < rows; ++r)  // OpenGL counts rows from the bottom
      renderer.draw(panels[r], k, {0, (rows - 1 - r) * s.height, s.width, s.height}, lines);
    const Image frame = renderer.capture();
    const std::size_t row_bytes = static_cast<std::size_t>(s.width) * 3;
    for (int y = 0; y < frame.height; ++y)
      std::memcpy(strip.row(y) + c * row_bytes, frame.row(y), row_bytes);
  }
  writer.write(strip);
  writer.finish();
}

}  // namespace

void check_video_settings(const VideoSettings& s) {
  if (s.width < 16 || s.height < 16 || s.width > 4096 || s.height > 4096 || s.width % 2 ||
      s.height % 2)
    throw core::InputError(fmt::format(
        "picture size {}x{} is not allowed: width and height must be even, from 16 to 4096",
        s.width, s.height));
  if (!(s.fps >= 1 && s.fps <= 200))
    throw core::InputError(
        fmt::format("frame rate {} is not allowed: it must be from 1 to 200 per second", s.fps));
  if (s.strip_frames < 1 || s.strip_frames > 50)
    throw core::InputError(
        fmt::format("a strip of {} frames is not allowed: from 1 to 50", s.strip_frames));
}

hexapod::TrialSchedule recording_schedule(const VideoSettings& settings) {
  hexapod::TrialSchedule schedule;
  schedule.pose_frame_rate = settings.fps;
  return schedule;
}

void render_trials(const hexapod::MujocoHexapod& robot, std::span<const TrialPanel> panels,
                   const VideoSettings& settings, const std::string& caption,
                   const std::filesystem::path& out) {
  check_video_settings(settings);
  if (output_format(out) == OutputFormat::png)
    write_strip(robot, panels, settings, caption, out);
  else
    write_video(robot, panels, settings, caption, out);
}

}  // namespace tres::render
