#include "hexapod/render/trial_video.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "core/error.hpp"
#include "hexapod/render/replay.hpp"
#include "render/mujoco_view.hpp"
#include "render/offscreen_context.hpp"

namespace tres::render {
namespace {

using hexapod::RobotPose;

constexpr double kGridStep = 0.1;       // ground grid spacing [m]
constexpr double kGridReach = 1.5;      // grid drawn this far around the body [m]
constexpr double kPathRadius = 0.004;   // body path on the floor [m]
constexpr double kPathSpacing = 0.005;  // a path point every this many metres at least
const float kGridColour[4] = {0.55f, 0.55f, 0.58f, 1};
const float kStartColour[4] = {0.10f, 0.60f, 0.20f, 1};
const float kPathColour[4] = {0.15f, 0.35f, 0.90f, 1};

// The hexapod's scene on the generic view: the damaged robot replayed, with the ground grid,
// the start line and the body's path drawn as decorations.
class SceneRenderer {
 public:
  SceneRenderer(const hexapod::MujocoHexapod& robot, int frame_width, int frame_height)
      : replay_(robot), view_(lit(replay_.model()), frame_width, frame_height, 1.0) {}

  const PoseReplay& replay() const { return replay_; }

  // Draws frame `k` of `panel` into the viewport (pixels from the bottom left).
  void draw(const TrialPanel& panel, std::size_t k, mjrRect viewport,
            const std::vector<std::string>& bottom_lines) {
    const RobotPose& pose = panel.poses.at(k);
    replay_.show(pose);
    const auto body = replay_.body_position();
    view_.update(replay_.data(), body[0], body[1], 0.05);
    add_grid(body[0], body[1]);
    add_start_line(panel.start_x, body[1]);
    add_path(panel.poses, k);
    view_.render(viewport);
    view_.overlay_panel(viewport, panel.title, pose.time, pose.position[0] - panel.start_x);
    view_.overlay_bottom(viewport, bottom_lines);
  }

  Image capture() { return view_.capture(); }

 private:
  // A brighter headlight than MuJoCo's default, set before the view is made.
  static mjModel* lit(mjModel* m) {
    m->vis.headlight.ambient[0] = m->vis.headlight.ambient[1] = m->vis.headlight.ambient[2] = 0.3f;
    m->vis.headlight.diffuse[0] = m->vis.headlight.diffuse[1] = m->vis.headlight.diffuse[2] = 0.6f;
    return m;
  }

  void add_box(double x, double y, double half_x, double half_y, const float colour[4]) {
    mjvGeom* g = view_.new_geom();  // none: the scene is full, drop decorations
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
    view_.scene().geoms[view_.scene().ngeom - 1].pos[2] = 0.0008;
  }

  // The body's path on the floor, from the start to frame k.
  void add_path(const std::vector<RobotPose>& poses, std::size_t k) {
    const RobotPose* from = &poses.front();
    for (std::size_t i = 1; i <= k; ++i) {
      const RobotPose& to = poses[i];
      const double dx = to.position[0] - from->position[0], dy = to.position[1] - from->position[1];
      if (std::hypot(dx, dy) < kPathSpacing && i != k) continue;
      if (std::hypot(dx, dy) < 1e-9) continue;
      mjvGeom* g = view_.new_geom();  // none: the scene is full, drop decorations
      if (!g) return;
      mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, kPathColour);
      mjv_makeConnector(g, mjGEOM_CAPSULE, kPathRadius, from->position[0], from->position[1], 0.001,
                        to.position[0], to.position[1], 0.001);
      g->category = mjCAT_DECOR;
      from = &to;
    }
  }

  PoseReplay replay_;
  MujocoView view_;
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
