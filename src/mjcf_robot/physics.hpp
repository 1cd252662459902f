#pragma once
// A described robot in MuJoCo: its compiled model, the indices of what the description names,
// damage and the reality gap applied to a copy of the model, and one trial, the same schedule
// as the hexapod's (src/hexapod/trial_runner.hpp) over any feet and joints.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "legged/trial_schedule.hpp"
#include "mjcf_robot/damage.hpp"
#include "mjcf_robot/description.hpp"

struct mjModel_;

namespace tres::mjcf_robot {

struct ModelDeleter {
  void operator()(mjModel_* model) const;
};
using ModelPtr = std::unique_ptr<mjModel_, ModelDeleter>;

// MuJoCo's own parser on the file (includes and meshes relative to it); core::InputError with
// MuJoCo's message when it refuses the model.
ModelPtr load_model(const std::filesystem::path& mjcf);
double model_timestep(const mjModel_& model);
// The compiled model as MuJoCo's binary file (MJB), which its viewer opens like an MJCF.
std::string saved_model(const mjModel_& model);
// Physics steps per control step; core::InputError (starting with `what`) unless `timestep`
// divides `control_step`.
int physics_steps_per_control_step(double timestep, double control_step, const std::string& what);

// A joint the oscillators drive, in the model.
struct ServoJoint {
  std::string name;
  int qpos = -1, dof = -1, actuator = -1;
  double gear = 1;     // torque = ctrl * gear (velocity servo)
  double neutral = 0;  // the target when every oscillator is 0 [rad]
};

// What the description names, as indices of the compiled model (checked: core::InputError
// naming the field and the names the model has).
struct Layout {
  int root_body = -1, root_qpos = -1, root_dof = -1, floor_geom = -1;
  std::optional<int> start_key;        // the keyframe of trial.start_pose
  std::vector<std::vector<int>> feet;  // the geoms of each foot
  std::vector<ServoJoint> joints;      // every driven joint, once, in the order first driven
  // drives[o]: (index into `joints`, sign * scale) of oscillator o's joints.
  std::vector<std::vector<std::pair<std::size_t, double>>> drives;
  static Layout of(const Description& robot, const mjModel_& model);
};

// The geoms of `part` (one geom, or every geom of a body), which must be on the robot;
// core::InputError naming `field` and the names the model has.
std::vector<int> part_geoms(const mjModel_& model, const Part& part, int root_body,
                            const std::string& field);

DamageTargets damage_targets(const Description& robot, const mjModel_& model);
// The legs: for each foot in turn, the body below the root that carries it (named, once).
std::vector<std::string> leg_bodies(const Description& robot, const mjModel_& model);

enum class JointCondition { working, unpowered, blocked, lost };

// The physics a trial needs: its models, servo stiffness and joint conditions.
struct Machine {
  // The model the robot settles in, where every joint not lost is powered.
  std::shared_ptr<mjModel_> model;
  // The model once the trial has started: `model` itself, but for servo.type "actuators" with
  // a joint unpowered, a copy where that joint's actuators give no force (the velocity servo
  // unpowers a joint in its control law instead).
  std::shared_ptr<const mjModel_> trial_model;
  Layout layout;
  std::vector<JointCondition> conditions;  // per Layout::joints
  double velocity_gain = 0;                // velocity servo: torque = gain (v - qdot)
};

// The undamaged self-model at `timestep` and `velocity_gain`.
Machine self_model_machine(const Description& robot, const mjModel_& model, double timestep,
                           double velocity_gain);
// The robot's physics: the description's RealityGap as a run records it (config.json's
// "robot.physics"); the self-model of a damaged robot is the same with the model's own step
// and servo, friction 1 and no mass spread.
struct RobotPhysics {
  double timestep = 0, servo_velocity_gain = 0, friction_scale = 1, mass_spread = 0;
  std::uint64_t mass_seed = 1;
};
RobotPhysics robot_physics(const RealityGap& gap);
// `damage` applied to a copy of `model`: lose takes the subtree's mass and inertia to 0
// (armature keeps its joints' inertia positive) and its geoms out of every contact; shorten
// moves the far end of the geom in and gives its body the mass properties MuJoCo computes for
// the shorter geom; unpower and block are joint conditions, in effect once the trial has
// started. Then `physics`.
Machine damaged_machine(const Description& robot, const mjModel_& model, const Damage& damage,
                        const RobotPhysics& physics);

struct Pose {
  double x = 0, y = 0, yaw = 0;  // relative to where the trial started, forward axis first
};

struct Trial {
  std::vector<Pose> trajectory;                     // at the end of each control step
  std::vector<std::vector<std::uint8_t>> contacts;  // [foot][control step]: 1 when touching
  double displacement = 0;                          // along the forward axis [m]
  double max_tilt = 0;                              // of the body's up axis from vertical [rad]
  double max_turn_rate = 0;  // the body's largest turn over one control step, per second [rad/s]
  // World up in the body's axes (forward, left, up), averaged over the control steps
  // (legged/attitude.hpp).
  std::array<double, 3> mean_up{0, 0, 1};
  std::vector<std::uint8_t> touched_floor;  // [geom of the model]: 1 when it met the floor
  // The generalized coordinates at run_trial's frame rate from the trial's start, for drawing;
  // empty unless asked for.
  std::vector<std::vector<double>> frames;
};

using legged::Divergence;

using Outcome = std::variant<Trial, Divergence>;

// One trial from rest: settle, then the oscillators for the trial's duration. Thread-safe for
// a shared machine: each call has its own simulation state. With `frame_rate`, Trial::frames
// holds the pose at the physics step nearest to each frame.
Outcome run_trial(const Machine& machine, const Description& robot,
                  std::span<const double> parameters,
                  std::optional<double> frame_rate = std::nullopt);

// The joint targets at time t (one per Layout::joints).
std::vector<double> joint_targets(const Description& robot, const Layout& layout,
                                  std::span<const double> parameters, double t);

}  // namespace tres::mjcf_robot
