#pragma once
// The hexapod's recorded trials drawn offscreen (src/render's view) and written by ffmpeg: an MP4
// or GIF of the whole trial, or a PNG strip of frames. One panel per trial, side by side in a video
// (stacked in a strip: one row per trial, time running left to right), each with a camera
// that follows its robot, the ground grid, the start line, the path of the body on the floor,
// and the damaged parts coloured (replay.hpp). Namespace render, as the generic drawing's.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/rollout.hpp"
#include "hexapod/trial_runner.hpp"
#include "render/ffmpeg.hpp"

namespace tres::render {

struct VideoSettings {
  int width = 640, height = 480;  // of one panel [pixels]
  double fps = 30;                // frames per second of trial time (video plays in real time)
  int strip_frames = 6;           // frames in a PNG strip, evenly spaced over the trial
};

// Throws core::InputError for a size or frame rate that cannot be rendered.
void check_video_settings(const VideoSettings& settings);

// The schedule that records a trial's poses at the video's frame rate.
hexapod::TrialSchedule recording_schedule(const VideoSettings& settings);

struct TrialPanel {
  std::string title;                      // written at the panel's top left
  std::vector<hexapod::RobotPose> poses;  // recorded at VideoSettings::fps (Rollout::poses)
  double start_x = 0;                     // where the start line is drawn (Rollout::start.x)
};

// Renders the panels (same number of frames each) on `robot`, the damaged robot they ran on,
// into `out` (.mp4, .gif or .png). `caption` goes at the bottom left of every panel, above
// the colour legend of the damage marks. Throws OffscreenUnavailable when there is no
// offscreen OpenGL, core::InputError for a bad file name, std::runtime_error when ffmpeg fails.
void render_trials(const hexapod::MujocoHexapod& robot, std::span<const TrialPanel> panels,
                   const VideoSettings& settings, const std::string& caption,
                   const std::filesystem::path& out);

}  // namespace tres::render
