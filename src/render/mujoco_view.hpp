#pragma once
// MuJoCo's renderer on the offscreen context current in this thread, as every platform's
// drawing uses it: the scene of one model, a free camera that follows the robot, the
// overlay of a panel's title, time and distance, and the frame read back top row first.
// It knows no robot: the platform poses its model and says where the robot is.
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "render/ffmpeg.hpp"

namespace tres::render {

class MujocoView {
 public:
  // Sets `model`'s offscreen size to the frame's and its shadow and multisampling to what
  // software OpenGL draws quickly; `model` must outlive the view. Throws OffscreenUnavailable
  // when the context has no such offscreen buffer.
  MujocoView(mjModel* model, int frame_width, int frame_height, double camera_distance);
  ~MujocoView();
  MujocoView(const MujocoView&) = delete;
  MujocoView& operator=(const MujocoView&) = delete;

  // The scene of `data` (posed by the caller), the camera looking at (x, y, look_height).
  void update(mjData* data, double x, double y, double look_height);
  // Room for decorations after update(), or nullptr when the scene is full.
  mjvGeom* new_geom();
  mjvScene& scene() { return scene_; }

  void render(mjrRect viewport);
  // "title / time / distance" at the viewport's top left.
  void overlay_panel(mjrRect viewport, const std::string& title, double time, double distance);
  // Lines at the viewport's bottom left.
  void overlay_bottom(mjrRect viewport, const std::vector<std::string>& lines);

  // The whole offscreen frame, top row first.
  Image capture();

 private:
  void free();

  mjModel* model_;
  int width_, height_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
};

}  // namespace tres::render
