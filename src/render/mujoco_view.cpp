#include "render/mujoco_view.hpp"

#include <cstring>

#include <fmt/format.h>

#include "render/offscreen_context.hpp"

namespace tres::render {
namespace {

constexpr int kMaxGeoms = 2000;

}  // namespace

MujocoView::MujocoView(mjModel* model, int frame_width, int frame_height, double camera_distance)
    : model_(model), width_(frame_width), height_(frame_height) {
  model->vis.global.offwidth = frame_width;
  model->vis.global.offheight = frame_height;
  // Software OpenGL (Mesa's llvmpipe) is the common case here: a 1024 shadow map instead of
  // MuJoCo's 4096 and no multisampling make a frame about 5 times cheaper (measured: 0.5 s to
  // 0.07 s of CPU per 640x480 frame), at the price of some aliasing far away.
  model->vis.quality.shadowsize = 1024;
  model->vis.quality.offsamples = 0;
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model, &scene_, kMaxGeoms);
  mjr_makeContext(model, &context_, frame_height >= 400 ? mjFONTSCALE_150 : mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < frame_width ||
      context_.offHeight < frame_height) {
    free();
    throw OffscreenUnavailable(
        fmt::format("the OpenGL context has no {}x{} offscreen buffer", width_, height_));
  }
  camera_.type = mjCAMERA_FREE;
  camera_.distance = camera_distance;
  camera_.azimuth = 60;  // from behind the robot's right side: it walks to the right
  camera_.elevation = -25;
}

MujocoView::~MujocoView() {
  free();
}

void MujocoView::free() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void MujocoView::update(mjData* data, double x, double y, double look_height) {
  camera_.lookat[0] = x;
  camera_.lookat[1] = y;
  camera_.lookat[2] = look_height;
  mjv_updateScene(model_, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
}

mjvGeom* MujocoView::new_geom() {
  if (scene_.ngeom >= scene_.maxgeom) return nullptr;
  return &scene_.geoms[scene_.ngeom++];
}

void MujocoView::render(mjrRect viewport) {
  mjr_render(viewport, &scene_, &context_);
}

void MujocoView::overlay_panel(mjrRect viewport, const std::string& title, double time,
                               double distance) {
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport,
              fmt::format("{}\ntime\ndistance", title).c_str(),
              fmt::format(" \n{:.2f} s\n{:+.3f} m", time, distance).c_str(), &context_);
}

void MujocoView::overlay_bottom(mjrRect viewport, const std::vector<std::string>& lines) {
  if (lines.empty()) return;
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport,
              fmt::format("{}", fmt::join(lines, "\n")).c_str(), nullptr, &context_);
}

Image MujocoView::capture() {
  Image image(width_, height_);
  std::vector<std::uint8_t> bottom_up(image.rgb.size());
  mjr_readPixels(bottom_up.data(), nullptr, {0, 0, width_, height_}, &context_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y)
    std::memcpy(image.row(y), bottom_up.data() + (height_ - 1 - y) * row, row);
  return image;
}

}  // namespace tres::render
