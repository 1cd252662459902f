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
#include "render/mujoco_view.hpp"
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

// A copy of the robot's model posed from a panel's frames on the generic view, the camera
// following the root body at a distance made for the robot's size.
class Painter {
 public:
  explicit Painter(const Machine& machine)
      : model_(mj_copyModel(nullptr, machine.model.get())),
        radius_(robot_radius(machine)),
        view_(model_.get(), kWidth, kHeight, kDistanceRadii * radius_),
        data_(mj_makeData(model_.get())),
        root_(machine.layout.root_body) {
    if (!data_) throw std::runtime_error("MuJoCo: cannot allocate data for the robot's model");
  }
  ~Painter() { mj_deleteData(data_); }
  Painter(const Painter&) = delete;
  Painter& operator=(const Painter&) = delete;

  render::Image draw(const Panel& panel, std::size_t k, const Description& robot) {
    const std::vector<double>& q = panel.frames.at(std::min(k, panel.frames.size() - 1));
    std::copy(q.begin(), q.end(), data_->qpos);
    mj_forward(model_.get(), data_);
    const mjtNum* p = data_->xpos + 3 * root_;
    if (k == 0) std::copy(p, p + 3, start_);
    view_.update(data_, p[0], p[1], kLookAtRadii * radius_);
    const mjrRect viewport{0, 0, kWidth, kHeight};
    view_.render(viewport);
    const int a = robot.forward_axis;
    view_.overlay_panel(viewport, panel.title, k / kFps, robot.forward_sign * (p[a] - start_[a]));
    return view_.capture();
  }

 private:
  ModelPtr model_;
  double radius_;
  render::MujocoView view_;
  mjData* data_;
  int root_;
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
