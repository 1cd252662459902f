#pragma once
// Drawing a described robot's trials (src/render's offscreen context, view and ffmpeg): the chosen
// controller next to the reference controller on the same damaged robot, as the hexapod's
// `tres adapt --render` draws them, with a camera that follows each robot.
#include <filesystem>
#include <span>
#include <vector>

#include "mjcf_robot/description.hpp"
#include "mjcf_robot/physics.hpp"

namespace tres::mjcf_robot {

// `directory`/render.mp4 (the two trials side by side, 1280x480 at 30 fps) and render.png
// (6 frames of each, one row per trial); returns the files written. Throws
// render::OffscreenUnavailable without offscreen OpenGL, std::runtime_error when a trial
// diverged or ffmpeg failed.
// The radius of the sphere around the root body that holds the robot's geoms at rest [m]: the
// camera stands a few of them away, so that a robot 1 m across is framed as whole as a small one.
double robot_radius(const Machine& machine);

std::vector<std::filesystem::path> render_comparison(const std::filesystem::path& directory,
                                                     const Description& robot,
                                                     const Machine& machine,
                                                     std::span<const double> chosen,
                                                     std::span<const double> reference);

}  // namespace tres::mjcf_robot
