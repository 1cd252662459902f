#pragma once
// The hexapod in MuJoCo: the robot's self-model (undamaged), and the MJCF of any damaged
// robot for MuJoCo's own viewer.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <fmt/args.h>

#include "hexapod/body_plan.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/one_leg_action.hpp"
#include "hexapod/rollout.hpp"
#include "hexapod/trial_runner.hpp"

struct mjModel_;

namespace tres::hexapod {

// The self-model's physics, chosen by measurement (docs/self-model.md, `tres validate
// timestep` and `tres validate reality-gap`): among random controllers that stay upright,
// 10 ms with armature 0.005 agrees 0.990 with a 0.5 ms step and 0.906 with the robot, as
// closely as the 6 ms and 0.003 every result was measured with before (0.998, 0.898), for
// 0.6 of the cost.
struct MujocoSettings {
  double timestep = 0.010;
  // Servo velocity loop: torque = gain (v_target - qdot), bounded by the servo's torque.
  // Explicit in time, so gain * timestep / armature must stay well below 2.
  double servo_velocity_gain = 0.5;  // [N.m.s/rad]
  // Rotor inertia x gear ratio^2 on each servo joint [kg.m^2]: not known for the paper's
  // servos, so a self-model choice (the robot, ODE, has none); it keeps the loop stable.
  double armature = 0.005;
};

// Scratch memory of one mjData, in numbers: MuJoCo's automatic size is 1.4 million (11 MB,
// zeroed on every mj_makeData and copied by mj_copyData) while a hexapod step uses at most
// about 3,600 (measured over T-Resilience and self-modeling runs). Its size changes no result.
inline constexpr int kMujocoStackNumbers = 100000;
// Room for contacts and constraint rows in one mjData. MuJoCo's defaults (100 and 500) make
// mj_makeData zero about 3 MB per trial, 8% of a self-model trial's instructions. The hexapod
// needs far less: its body's box touches the floor at 4 points at most (MuJoCo keeps the lowest
// 4 corners), each foot's capsule at 2; a contact is 4 rows (pyramidal, condim 3) and each joint
// limit 1. Room for twice that; overflowing it would fail the trial (MujocoPhysics::failure),
// never change it silently. Self-modeling's candidate models (candidate_model.cpp) use the same
// room with femurs touching too: 28 contacts and 130 rows at most (27 and 109 measured). Their
// size changes no result.
inline constexpr int kMujocoMaxContacts = 2 * (4 + 2 * kLegs);
inline constexpr int kMujocoMaxConstraintRows = 4 * kMujocoMaxContacts + kJoints;

// The named values every MJCF template of the hexapod fills in (hexapod_mjcf here,
// candidate_mjcf in candidate_model.cpp): timestep, stack, friction, joint range, armature,
// standing height, body size and mass, and the generated legs, actuators and contact pairs.
fmt::dynamic_format_arg_store<fmt::format_context> mjcf_arguments(const BodyPlan& plan,
                                                                  const MujocoSettings& settings,
                                                                  std::string legs,
                                                                  std::string actuators,
                                                                  std::string pairs);

// What a hexapod MJCF document shows beyond its physics: the self-model's is drawn (colours,
// a light, a comment on the servo loop), a candidate model's is only compiled; their numbers
// have the precision each was written with.
struct MjcfLook {
  std::string model;                             // <mujoco model=...>
  std::string comment;                           // whole lines after <mujoco>, or empty
  std::string light;                             // a whole <light> line in the world body, or empty
  std::string geom_rgba, floor_rgba, body_rgba;  // ' rgba="..."' attributes, or empty
  int digits = 17;  // significant digits of the body's position, size and mass
};

// The hexapod's one MJCF template, filled with `args` (mjcf_arguments) and `look`.
std::string hexapod_document(const MjcfLook& look,
                             fmt::dynamic_format_arg_store<fmt::format_context> args);

// MJCF text of the robot described by `plan` (joints named legL_jJ, feet legL_foot).
std::string hexapod_mjcf(const BodyPlan& plan, const MujocoSettings& settings);

class MujocoHexapod {
 public:
  explicit MujocoHexapod(const RobotDescription& robot, const Damage& damage = {},
                         MujocoSettings settings = {});
  ~MujocoHexapod();
  MujocoHexapod(const MujocoHexapod&) = delete;
  MujocoHexapod& operator=(const MujocoHexapod&) = delete;

  // One 3 s trial from rest. Thread-safe: the compiled model is shared read-only, each call
  // has its own simulation state; the same controller gives the same bits in any thread.
  RolloutOutcome simulate(const Controller& controller, const TrialSchedule& schedule = {}) const;

  const std::string& mjcf() const { return mjcf_; }
  const BodyPlan& plan() const { return plan_; }
  const MujocoSettings& settings() const { return settings_; }
  // The compiled model, read-only (MuJoCo's renderer copies it to draw this robot).
  const mjModel_* model() const { return model_; }

 private:
  BodyPlan plan_;
  MujocoSettings settings_;
  std::string mjcf_;
  mjModel_* model_ = nullptr;
};

// For models compiled or edited elsewhere (the self-modeling candidates,
// candidate_model.hpp), named as hexapod_mjcf names them; joints the model lacks are skipped.
// Thread-safe for a shared read-only model.
RolloutOutcome simulate_on(const mjModel_& model, const BodyPlan& plan,
                           const MujocoSettings& settings, const Controller& controller,
                           const TrialSchedule& schedule = {});
// The robot settles once at rest, then each action starts from that settled state; an entry
// is empty when its simulation failed (all are when settling failed).
std::vector<std::optional<AccelerometerTrace>> one_leg_actions_on(const mjModel_& model,
                                                                  const BodyPlan& plan,
                                                                  const MujocoSettings& settings,
                                                                  std::span<const int> actions,
                                                                  const ActionSchedule& schedule);

}  // namespace tres::hexapod
