#pragma once
// A legged robot described by a file (docs/bring-your-own-robot.md): a JSON description next to
// an MJCF model, read once into the typed Description below. Every field is checked where it
// is read, and against the compiled model (names of bodies, geoms and joints), so that a bad
// description fails with the field and what is allowed, before any trial.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "legged/odometry.hpp"

namespace tres::mjcf_robot {

// One joint an oscillator drives: target += sign * scale * gamma(t).
struct Drive {
  std::string joint;
  double sign = 1;   // +1 or -1: the paper's "j2 = -j1" coupling
  double scale = 0;  // angle of gamma = 1 [rad]
};

// The paper's oscillator a tanh(4 sin(2 pi (t / period + p))): two parameters, amplitude a
// and phase p, each in [0, 1].
struct Oscillator {
  std::string name;
  std::vector<Drive> drives;
};

struct ControllerSpec {
  int levels = 5;              // each parameter is one of `levels` evenly spaced values in [0, 1]
  double period = 1.0;         // of the oscillators [s]
  double control_step = 0.03;  // targets are sent this often [s]
  std::vector<Oscillator> oscillators;
  // Driven joints' targets when every oscillator is 0 (the pose they swing around) [rad];
  // joints not named: 0.
  std::map<std::string, double> neutral;
};

// How the driven joints follow their targets.
enum class ServoKind {
  velocity,   // the paper's loop: v = position_gain (target - q), torque = velocity_gain (v - qdot)
  actuators,  // the model's own (position) actuators: ctrl = target
};

struct ServoSpec {
  ServoKind kind = ServoKind::velocity;
  double position_gain = 16.0;  // [1/s]
  double max_speed = 6.28;      // [rad/s]
  double max_torque = 1.5;      // [N.m]
  double velocity_gain = 0.5;   // [N.m.s/rad]
  double blocked_torque = 50;   // a blocked joint is held by a torque no servo could overcome
};

// A part of the robot named by the description: one geom, or every geom of one body (a model's
// geoms are often unnamed, its bodies rarely).
struct Part {
  enum class Kind { geom, body };
  Kind kind = Kind::geom;
  std::string name;
  bool operator==(const Part&) const = default;
};

// What makes the on-board odometry lose track during a trial (docs/bring-your-own-robot.md,
// "Tracking"). Each condition the description gives is checked; with none, only a simulation
// that diverged is lost.
struct TrackingLoss {
  std::optional<double> tilt_above;       // the body's up axis this far from vertical [rad]
  bool upside_down = false;               // the body's up axis below the horizon
  std::optional<double> turn_rate_above;  // the body turning this fast over a control step [rad/s]
  std::vector<Part> floor_contact;        // any of these touching the floor
  bool operator==(const TrackingLoss&) const = default;
};

struct SensorSpec {
  legged::OdometryNoise odometry;  // of the displacement estimate
  TrackingLoss lost_when;
};

struct TrialSpec {
  double duration = 3.0;     // [s], a whole number of control steps
  double settle_time = 0.5;  // joints go to their t = 0 targets, the robot comes to rest [s]
  double reset_time = 10.0;  // putting the robot back between trials [s]
  // The model's keyframe the robot is put in before the settle; without it, the model's
  // default pose (qpos0).
  std::optional<std::string> start_pose;
  SensorSpec sensors;
};

// The simulated robot's physics against the self-model's: the reality gap.
struct RealityGap {
  double timestep = 0;             // the robot's physics step [s]; divides the control step
  double servo_velocity_gain = 0;  // a stiffer servo [N.m.s/rad]
  double friction_scale = 1;       // every sliding friction coefficient times this
  double mass_spread = 0;          // each body's mass and inertia times U[1 - s, 1 + s]
  std::uint64_t mass_seed = 1;     // the draw of those factors: the robot's own
};

struct NamedDamage {
  std::string name, title, damage;  // damage in the text syntax (damage.hpp)
};

struct Description {
  std::filesystem::path file;   // the description, absolute
  std::filesystem::path model;  // the MJCF, absolute
  std::string name, title;
  std::string root_body, floor_geom;
  int forward_axis = 0;     // 0 x, 1 y: the world axis (and the root body's at rest)
  double forward_sign = 1;  // +1 or -1
  std::vector<Part> feet;   // whose floor contacts make the descriptor
  ControllerSpec controller;
  ServoSpec servo;
  TrialSpec trial;
  std::vector<double> reference_controller;
  std::vector<NamedDamage> damage_cases;
  RealityGap reality_gap;
  std::string fingerprint;  // of the description and the compiled model (a resume checks it)

  std::size_t parameter_count() const { return 2 * controller.oscillators.size(); }
  int control_steps() const;
};

// Reads and checks the description at `path` (JSON) and its model; core::InputError naming the
// file, the field and what is allowed.
Description read_description(const std::filesystem::path& path);

// FNV-1a, 64 bits, as 16 hex digits: stable across builds and machines.
std::string fingerprint_of(const std::string& bytes);

}  // namespace tres::mjcf_robot
