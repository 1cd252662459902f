// Pose recording in the shared trial schedule, the replay of recorded poses in MuJoCo, and
// the files the renderer writes (decoded back with ffmpeg).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <variant>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/ode_robot.hpp"
#include "hexapod/platform/render_trial.hpp"
#include "hexapod/render/replay.hpp"
#include "hexapod/render/trial_video.hpp"
#include "render/ffmpeg.hpp"
#include "render/offscreen_context.hpp"

namespace tres::render {
namespace {

namespace fs = std::filesystem;
using namespace tres::hexapod;

const Rollout& rollout(const RolloutOutcome& outcome) {
  if (const auto* d = std::get_if<Divergence>(&outcome))
    throw std::runtime_error("unexpected divergence: " + d->reason);
  return std::get<Rollout>(outcome);
}

TrialSchedule recording(double fps) {
  TrialSchedule schedule;
  schedule.pose_frame_rate = fps;
  return schedule;
}

TEST(PoseRecording, IsOffByDefaultAndChangesNothingWhenOn) {
  const OdeHexapod robot(paper_hexapod(), parse_damage("C"));
  const Rollout plain = rollout(robot.simulate(reference_gait()));
  const Rollout recorded = rollout(robot.simulate(reference_gait(), recording(30)));
  EXPECT_TRUE(plain.poses.empty());
  ASSERT_EQ(recorded.poses.size(), 91u);  // t = 0, 1/30, ..., 3 s
  for (int k = 0; k < kControlSteps; ++k) {
    EXPECT_EQ(plain.trajectory[k].x, recorded.trajectory[k].x);
    EXPECT_EQ(plain.trajectory[k].y, recorded.trajectory[k].y);
    EXPECT_EQ(plain.trajectory[k].yaw, recorded.trajectory[k].yaw);
  }
  EXPECT_EQ(plain.contacts, recorded.contacts);
  const double half_step = OdeSettings{}.timestep / 2;
  for (std::size_t k = 0; k < recorded.poses.size(); ++k)  // nearest step to k / 30 s
    EXPECT_NEAR(recorded.poses[k].time, k / 30.0, half_step + 1e-12);
}

TEST(PoseRecording, FramesFallOnTheNearestStepOfEachEngine) {
  const MujocoHexapod self_model(paper_hexapod());
  const Rollout r = rollout(self_model.simulate(random_controller(3), recording(50)));
  ASSERT_EQ(r.poses.size(), 151u);
  for (std::size_t k = 0; k < r.poses.size(); ++k)
    EXPECT_NEAR(r.poses[k].time, k / 50.0, MujocoSettings{}.timestep / 2 + 1e-12);
  EXPECT_DOUBLE_EQ(r.poses.back().time, 3.0);
  EXPECT_THROW(self_model.simulate(reference_gait(), recording(0)), core::InputError);
}

// The replay must show what the robot did: frames taken at every control step put the body
// where the rollout's trajectory says, and the feet the robot reported on the floor on it.
void expect_replay_matches(const MujocoHexapod& scene, const Rollout& r) {
  ASSERT_EQ(r.poses.size(), static_cast<std::size_t>(kControlSteps) + 1);
  PoseReplay replay(scene);
  int touching = 0, lifted = 0;
  for (int k = 0; k < kControlSteps; ++k) {
    const RobotPose& pose = r.poses[k + 1];
    EXPECT_NEAR(pose.time, (k + 1) * kControlPeriod, 1e-9);
    replay.show(pose);
    const auto body = replay.body_position();
    EXPECT_NEAR(body[0] - r.start.x, r.trajectory[k].x, 1e-9);
    EXPECT_NEAR(body[1] - r.start.y, r.trajectory[k].y, 1e-9);
    for (int leg = 0; leg < kLegs; ++leg) {
      const std::optional<double> foot = replay.foot_bottom(leg);
      ASSERT_EQ(foot.has_value(), scene.plan().legs[leg].present);
      if (!foot) continue;
      EXPECT_GT(*foot, -0.01) << "leg " << leg << " below the floor at step " << k;
      if (r.contacts[leg][k]) {
        ++touching;
        EXPECT_LT(*foot, 0.005) << "leg " << leg << " reported touching at step " << k;
      } else if (*foot > 0.01) {
        ++lifted;
      }
    }
  }
  EXPECT_GT(touching, 100);
  EXPECT_GT(lifted, 20);  // the swing phase shows: legs really go up in the replay
}

TEST(PoseReplay, RobotReplayMatchesTheRecordedTrajectoryAndContacts) {
  const Damage damage = parse_damage("C+lose:2");
  const OdeHexapod robot(paper_hexapod(), damage);
  const Rollout r = rollout(robot.simulate(reference_gait(), recording(1 / kControlPeriod)));
  expect_replay_matches(MujocoHexapod(paper_hexapod(), damage), r);
}

TEST(PoseReplay, SelfModelReplayMatchesTheRecordedTrajectoryAndContacts) {
  const MujocoHexapod self_model(paper_hexapod());
  // Frames at 30 ms fall exactly on control steps, whatever the step.
  const Rollout r = rollout(self_model.simulate(reference_gait(), recording(1 / kControlPeriod)));
  expect_replay_matches(self_model, r);
}

TEST(PoseReplay, DamagedPartsAreMarked) {
  const PoseReplay replay(MujocoHexapod(paper_hexapod(), parse_damage("C+unpower:3.j1+block:4")));
  EXPECT_EQ(replay.legend(),
            (std::vector<std::string>{"red: shortened segment", "orange: unpowered joint",
                                      "purple: blocked joint"}));
  EXPECT_TRUE(PoseReplay(MujocoHexapod(paper_hexapod())).legend().empty());
}

TEST(Ffmpeg, OutputFormatComesFromTheExtension) {
  EXPECT_EQ(output_format("a/b.MP4"), OutputFormat::mp4);
  EXPECT_EQ(output_format("b.gif"), OutputFormat::gif);
  EXPECT_EQ(output_format("-x.png"), OutputFormat::png);
  EXPECT_THROW(output_format("b.avi"), core::InputError);
  EXPECT_THROW(output_format("mp4"), core::InputError);
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    try {
      const OffscreenContext probe;
    } catch (const OffscreenUnavailable& e) {
      GTEST_SKIP() << "no offscreen OpenGL context on this machine: " << e.what();
    }
    root_ = fs::temp_directory_path() /
            fmt::format("tres-render-{}-{}",
                        ::testing::UnitTest::GetInstance()->current_test_info()->name(), getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_);
  }

  // A short, small render: 160x120 at 5 frames per second, 16 frames.
  static VideoSettings small() {
    VideoSettings s;
    s.width = 160;
    s.height = 120;
    s.fps = 5;
    s.strip_frames = 4;
    return s;
  }

  fs::path root_;
};

double pixel_spread(const Image& image) {
  double sum = 0, squares = 0;
  for (std::uint8_t v : image.rgb) {
    sum += v;
    squares += static_cast<double>(v) * v;
  }
  const double n = static_cast<double>(image.rgb.size()), mean = sum / n;
  return std::sqrt(std::max(0.0, squares / n - mean * mean));
}

double mean_difference(const Image& a, const Image& b) {
  double total = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) total += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return total / static_cast<double>(a.rgb.size());
}

TEST_F(RenderTest, VideoHasTheExpectedSizeAndFramesThatAreNotBlankAndDiffer) {
  const Damage damage = parse_damage("C");
  const VideoSettings s = small();
  const TrialPanel trial =
      hexapod::record_trial(hexapod::Engine::robot, reference_gait(), damage, s);
  ASSERT_EQ(trial.poses.size(), 16u);
  const MujocoHexapod scene(paper_hexapod(), damage);
  for (const char* name : {"trial.mp4", "trial.gif"}) {
    const fs::path file = root_ / name;
    render_trials(scene, {&trial, 1}, s, "damage C", file);
    const std::vector<Image> frames = decode_frames(file);
    ASSERT_EQ(frames.size(), 16u) << name;
    EXPECT_EQ(frames[0].width, 160);
    EXPECT_EQ(frames[0].height, 120);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      EXPECT_GT(pixel_spread(frames[k]), 10.0) << name << " frame " << k << " is blank";
      if (k > 0) {
        EXPECT_GT(mean_difference(frames[k - 1], frames[k]), 0.5)
            << name << " frames " << k - 1 << " and " << k << " are the same";
      }
    }
    EXPECT_FALSE(fs::exists(root_ / fmt::format(".{}.partial", name)));
  }
}

TEST_F(RenderTest, PngIsAStripOfFrames) {
  const VideoSettings s = small();
  const TrialPanel trial =
      hexapod::record_trial(hexapod::Engine::self_model, reference_gait(), {}, s);
  const fs::path file = root_ / "strip.png";
  render_trials(MujocoHexapod(paper_hexapod()), {&trial, 1}, s, "", file);
  const std::vector<Image> frames = decode_frames(file);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].width, 4 * 160);
  EXPECT_EQ(frames[0].height, 120);
  EXPECT_GT(pixel_spread(frames[0]), 10.0);
}

TEST_F(RenderTest, ComparisonIsTwoPanelsSideBySideAndTwoRowsInTheStrip) {
  const Damage damage = parse_damage("D");
  const auto files = hexapod::render_comparison(root_, damage, {}, random_controller(5), small());
  ASSERT_EQ(files.size(), 2u);
  const VideoInfo video = probe_video(root_ / "render.mp4");
  EXPECT_EQ(video.width, 2 * 160);
  EXPECT_EQ(video.height, 120);
  const VideoInfo strip = probe_video(root_ / "render.png");
  EXPECT_EQ(strip.width, 4 * 160);
  EXPECT_EQ(strip.height, 2 * 120);
}

TEST_F(RenderTest, AFailedEncodingLeavesNoFile) {
  const VideoSettings s = small();
  const TrialPanel trial =
      hexapod::record_trial(hexapod::Engine::self_model, reference_gait(), {}, s);
  const fs::path file = root_ / "missing-folder" / "trial.mp4";
  EXPECT_THROW(render_trials(MujocoHexapod(paper_hexapod()), {&trial, 1}, s, "", file),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(root_ / "missing-folder"));
  EXPECT_THROW(check_video_settings(VideoSettings{.width = 161}), core::InputError);
}

}  // namespace
}  // namespace tres::render
