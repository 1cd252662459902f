#include "mjcf_robot/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <variant>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "render/ffmpeg.hpp"
#include "render/offscreen_context.hpp"

namespace tres::mjcf_robot {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 640, kHeight = 480, kStripFrames = 6;
constexpr double kFps = 30;
// The camera's distance and the height it looks at, in robot radii (the quadruped's 0.29 m
// gives the 1 m and 5 cm its pictures were first drawn with).
constexpr double kDistanceRadii = 3.5, kLookAtRadii = 0.17;

struct Panel {
  std::string title;
  std::vector<std::vector<double>> frames;
};

// MuJoCo's renderer on a copy of the robot's model, bound to the current offscreen context.
class Painter {
 public:
  explicit Painter(const Machine& machine) : model_(mj_copyModel(nullptr, machine.model.get())) {
    mjModel* m = model_.get();
    m->vis.global.offwidth = kWidth;
    m->vis.global.offheight = kHeight;
    m->vis.quality.shadowsize = 1024;  // software OpenGL: about 5 times cheaper (src/render)
    m->vis.quality.offsamples = 0;
    data_ = mj_makeData(m);
    mjv_defaultScene(&scene_);
    mjv_defaultCamera(&camera_);
    mjv_defaultOption(&option_);
    mjr_defaultContext(&context_);
    mjv_makeScene(m, &scene_, 2000);
    mjr_makeContext(m, &context_, mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < kWidth ||
        context_.offHeight < kHeight) {
      free();
      throw render::OffscreenUnavailable(
          fmt::format("the OpenGL context has no {}x{} offscreen buffer", kWidth, kHeight));
    }
    camera_.type = mjCAMERA_FREE;
    radius_ = robot_radius(machine);
    camera_.distance = kDistanceRadii * radius_;
    camera_.azimuth = 60;
    camera_.elevation = -25;
    root_ = machine.layout.root_body;
  }
  ~Painter() { free(); }
  Painter(const Painter&) = delete;
  Painter& operator=(const Painter&) = delete;

  render::Image draw(const Panel& panel, std::size_t k, const Description& robot) {
    const std::vector<double>& q = panel.frames.at(std::min(k, panel.frames.size() - 1));
    std::copy(q.begin(), q.end(), data_->qpos);
    mj_forward(model_.get(), data_);
    const mjtNum* p = data_->xpos + 3 * root_;
    if (k == 0) std::copy(p, p + 3, start_);
    camera_.lookat[0] = p[0];
    camera_.lookat[1] = p[1];
    camera_.lookat[2] = kLookAtRadii * radius_;
    mjv_updateScene(model_.get(), data_, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    const mjrRect viewport{0, 0, kWidth, kHeight};
    mjr_render(viewport, &scene_, &context_);
    const int a = robot.forward_axis;
    const double distance = robot.forward_sign * (p[a] - start_[a]);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport,
                fmt::format("{}\ntime\ndistance", panel.title).c_str(),
                fmt::format(" \n{:.2f} s\n{:+.3f} m", k / kFps, distance).c_str(), &context_);
    render::Image image(kWidth, kHeight);
    std::vector<std::uint8_t> bottom_up(image.rgb.size());
    mjr_readPixels(bottom_up.data(), nullptr, viewport, &context_);
    const std::size_t row = static_cast<std::size_t>(kWidth) * 3;
    for (int y = 0; y < kHeight; ++y)
      std::memcpy(image.row(y), bottom_up.data() + (kHeight - 1 - y) * row, row);
    return image;
  }

 private:
  void free() {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    if (data_) mj_deleteData(data_);
    data_ = nullptr;
  }
  ModelPtr model_;
  mjData* data_ = nullptr;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  int root_ = 0;
  double radius_ = 0;
  mjtNum start_[3] = {0, 0, 0};
};

// `image` at (x, y) of `into`, every `step`-th pixel (step 2: half size).
void paste(const render::Image& image, render::Image& into, int x, int y, int step) {
  for (int r = 0; r * step < image.height; ++r)
    for (int c = 0; c * step < image.width; ++c)
      std::memcpy(into.row(y + r) + 3 * (x + c), image.row(r * step) + 3 * c * step, 3);
}

Panel panel_of(const std::string& title, const Machine& machine, const Description& robot,
               std::span<const double> parameters) {
  Outcome outcome = run_trial(machine, robot, parameters, kFps);
  if (const auto* d = std::get_if<Divergence>(&outcome))
    throw std::runtime_error(fmt::format("the {} diverged at t = {:.2f} s ({}): nothing to draw",
                                         title, d->time, d->reason));
  return {title, std::move(std::get<Trial>(outcome).frames)};
}

}  // namespace

double robot_radius(const Machine& machine) {
  const mjModel* m = machine.model.get();
  mjData* d = mj_makeData(m);
  if (!d) throw std::runtime_error("MuJoCo: cannot allocate simulation data");
  mj_forward(m, d);
  const int root = machine.layout.root_body;
  const mjtNum* centre = d->xpos + 3 * root;
  double radius = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    while (b > 0 && b != root) b = m->body_parentid[b];
    if (b != root || m->geom_rgba[4 * g + 3] == 0) continue;  // not the robot's, or invisible
    double distance = 0;
    for (int k = 0; k < 3; ++k)
      distance += (d->geom_xpos[3 * g + k] - centre[k]) * (d->geom_xpos[3 * g + k] - centre[k]);
    radius = std::max(radius, std::sqrt(distance) + m->geom_rbound[g]);
  }
  mj_deleteData(d);
  return radius;
}

std::vector<fs::path> render_comparison(const fs::path& directory, const Description& robot,
                                        const Machine& machine, std::span<const double> chosen,
                                        std::span<const double> reference) {
  const Panel panels[] = {panel_of("chosen controller", machine, robot, chosen),
                          panel_of("reference controller", machine, robot, reference)};
  const render::OffscreenContext gl;
  Painter painter(machine);
  const fs::path video = directory / "render.mp4", strip = directory / "render.png";
  render::FfmpegWriter mp4(video, 2 * kWidth, kHeight, kFps);
  render::Image frame(2 * kWidth, kHeight);
  render::Image strip_image(kStripFrames * kWidth / 2, 2 * kHeight / 2);
  const std::size_t frames = panels[0].frames.size();
  for (std::size_t k = 0; k < frames; ++k) {
    const bool in_strip = (k * (kStripFrames - 1)) % (frames - 1) < kStripFrames - 1;
    for (int p = 0; p < 2; ++p) {
      const render::Image image = painter.draw(panels[p], k, robot);
      paste(image, frame, p * kWidth, 0, 1);
      if (in_strip)
        paste(image, strip_image,
              static_cast<int>(k * (kStripFrames - 1) / (frames - 1)) * kWidth / 2, p * kHeight / 2,
              2);
    }
    mp4.write(frame);
  }
  mp4.finish();
  render::FfmpegWriter png(strip, strip_image.width, strip_image.height, kFps);
  png.write(strip_image);
  png.finish();
  return {video, strip};
}

}  // namespace tres::mjcf_robot
