#pragma once
// tres eval and tres validate reality-gap for any platform, through the platform interface
// (the hexapod keeps its own, richer ones in src/hexapod/tools, which call these for
// --platform other than the hexapod).
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "adaptation/robot.hpp"
#include "platform/platform.hpp"

namespace tres::harness {

// A controller as the command line gives it: reference, random:SEED, FILE.json ([N numbers]
// or {"controller": [...]}) or "c0,...,cN-1"; core::InputError saying what is allowed.
adaptation::Parameters platform_controller(const platform::Platform& platform,
                                           const std::string& text);
// Those forms for --help: reference | random:SEED | FILE.json | "c0,...,c23" (24 numbers ...).
std::string controller_syntax(const platform::Platform& platform);

// What --help says of the options a platform reads its own way, for --platform NAME: its
// controller's forms, its damage's, and its named cases ("A, B, C"). core::InputError for a
// platform that is none.
struct PlatformHelp {
  std::string controller, damage, cases;
};
PlatformHelp platform_help(const std::string& platform);
// The description of --damage in a command that takes --platform.
inline std::string damage_option_help(const PlatformHelp& help) {
  return "Damage of the robot: " + help.damage;
}
// `parameter_count` values, each one of `levels` evenly spaced in [0, 1], drawn from `seed`.
adaptation::Parameters random_parameters(std::size_t parameter_count, int levels,
                                         std::uint64_t seed);

struct PlatformEvalOptions {
  std::string platform;  // as --platform
  std::string controller = "reference";
  std::string damage = "none";
  std::string on = "self-model";  // or "robot"
  std::uint64_t seed = 1;         // the run seed whose sensor noise to use
  bool json = false;
  bool table = false;  // the reference controller in every named case, self-model and robot
};
void eval_on_platform(const PlatformEvalOptions& o, std::FILE* out = stdout);
// The "mean attitude" line of `tres eval`'s text, every platform's; nothing when there is none.
void print_attitude(const std::optional<adaptation::Attitude>& attitude, std::FILE* out = stdout);

// `tres render --platform`: the controller next to the reference controller on the damaged
// simulated robot, drawn by the platform into `directory` (render.mp4, render.png).
void render_on_platform(const PlatformEvalOptions& o, const std::string& directory,
                        std::FILE* out = stdout);

struct RealityGapOptions {
  std::string platform;
  int controllers = 100;
  std::uint64_t seed = 1;
  int threads = 0;
};
// The self-model against the undamaged simulated robot (ground truth) on random controllers:
// the correlation of their displacements, over all trials and over those upright in both.
void reality_gap_on_platform(const RealityGapOptions& o, std::FILE* out = stdout);

}  // namespace tres::harness
