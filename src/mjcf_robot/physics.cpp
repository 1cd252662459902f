// The simulation of a machine and one trial on it: settle, then the oscillators.
#include "mjcf_robot/physics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "legged/attitude.hpp"

namespace tres::mjcf_robot {
namespace {

struct BodyState {
  double p[3];
  double up_z, speed;
};

// One trial's simulation state and its readings (the hexapod's MujocoPhysics, generalized).
class Simulation {
 public:
  Simulation(const Machine& machine)
      : m_(machine.model.get()), d_(mj_makeData(m_)), machine_(machine) {
    if (!d_) throw std::runtime_error("MuJoCo: cannot allocate simulation data");
    foot_contact_.assign(machine.layout.feet.size(), 0);
    floor_contact_.assign(m_->ngeom, 0);
    if (machine.layout.start_key) mj_resetDataKeyframe(m_, d_, *machine.layout.start_key);
    mj_forward(m_, d_);
  }
  ~Simulation() { mj_deleteData(d_); }
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  double angle(const ServoJoint& j) const { return d_->qpos[j.qpos]; }
  void torque(const ServoJoint& j, double velocity, double max_torque) {
    const double t = machine_.velocity_gain * (velocity - d_->qvel[j.dof]);
    d_->ctrl[j.actuator] = std::clamp(t, -max_torque, max_torque) / j.gear;
  }
  void target(const ServoJoint& j, double angle) { d_->ctrl[j.actuator] = angle; }
  void idle(const ServoJoint& j) { d_->ctrl[j.actuator] = 0; }
  // From now on the trial's model (Machine::trial_model), of the same structure as the
  // settle's.
  void start_trial() { m_ = machine_.trial_model.get(); }
  void step() {
    mj_step(m_, d_);
    const Layout& l = machine_.layout;
    std::fill(foot_contact_.begin(), foot_contact_.end(), 0);
    std::fill(floor_contact_.begin(), floor_contact_.end(), 0);
    for (int c = 0; c < d_->ncon; ++c) {
      const mjContact& contact = d_->contact[c];
      if (contact.geom1 != l.floor_geom && contact.geom2 != l.floor_geom) continue;
      const int other = contact.geom1 == l.floor_geom ? contact.geom2 : contact.geom1;
      floor_contact_[other] = 1;
      for (std::size_t f = 0; f < l.feet.size(); ++f)
        if (std::ranges::find(l.feet[f], other) != l.feet[f].end()) foot_contact_[f] = 1;
    }
  }
  BodyState body() const {
    const int b = machine_.layout.root_body;
    const mjtNum* p = d_->xpos + 3 * b;
    const mjtNum* v = d_->qvel + machine_.layout.root_dof;  // free joint: linear velocity first
    return {{p[0], p[1], p[2]},
            d_->xmat[9 * b + 8],
            std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])};
  }
  // The body's forward axis's heading in the (forward, left) frame of the world.
  double yaw(const Description& robot) const {
    const mjtNum* r = d_->xmat + 9 * machine_.layout.root_body;  // column k: the body's axis k
    const int a = robot.forward_axis;
    const double s = robot.forward_sign;
    const double fx = s * r[a], fy = s * r[3 + a];  // the body's forward axis in the world
    return a == 0 ? std::atan2(s * fy, s * fx) : std::atan2(-s * fx, s * fy);
  }
  std::vector<double> qpos() const { return {d_->qpos, d_->qpos + m_->nq}; }
  const std::vector<std::uint8_t>& feet() const { return foot_contact_; }
  const std::vector<std::uint8_t>& floor_contacts() const { return floor_contact_; }  // [geom]
  // The body's orientation (a unit quaternion).
  std::array<double, 4> orientation() const {
    const mjtNum* q = d_->xquat + 4 * machine_.layout.root_body;
    return {q[0], q[1], q[2], q[3]};
  }
  double timestep() const { return m_->opt.timestep; }
  const char* failure() const {
    if (d_->warning[mjWARN_BADQACC].number) return "MuJoCo: unstable acceleration";
    if (d_->warning[mjWARN_BADQPOS].number) return "MuJoCo: bad position";
    if (d_->warning[mjWARN_BADQVEL].number) return "MuJoCo: bad velocity";
    return nullptr;
  }

 private:
  const mjModel* m_;
  mjData* d_;
  const Machine& machine_;
  std::vector<std::uint8_t> foot_contact_;
  std::vector<std::uint8_t> floor_contact_;
};

// The angle between two orientations [rad].
double turn_between(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  return 2 * std::acos(std::min(1.0, std::abs(dot)));
}

double gamma(double t, double period, double amplitude, double phase) {
  return amplitude * std::tanh(4.0 * std::sin(2.0 * std::numbers::pi * (t / period + phase)));
}

}  // namespace

std::vector<double> joint_targets(const Description& robot, const Layout& layout,
                                  std::span<const double> parameters, double t) {
  std::vector<double> targets;
  for (const ServoJoint& j : layout.joints) targets.push_back(j.neutral);
  for (std::size_t o = 0; o < layout.drives.size(); ++o) {
    const double g = gamma(t, robot.controller.period, parameters[2 * o], parameters[2 * o + 1]);
    for (const auto& [joint, gain] : layout.drives[o]) targets[joint] += gain * g;
  }
  return targets;
}

namespace {

// A trial of a described robot as legged::drive_trial runs it: each servo kind's law, the
// recording of tilt, turn rate, floor contacts, frames and the trajectory along the forward
// axis.
class FileTrial {
 public:
  FileTrial(const Machine& machine, const Description& robot, std::span<const double> parameters,
            std::optional<double> frame_rate)
      : sim_(machine),
        machine_(machine),
        robot_(robot),
        parameters_(parameters),
        frame_rate_(frame_rate),
        hold_(machine.layout.joints.size(), 0.0) {}

  double timestep() const { return sim_.timestep(); }
  std::vector<double> targets(double t) const {
    return joint_targets(robot_, machine_.layout, parameters_, t);
  }
  void drive(const std::vector<double>& targets, bool trial_started) {
    const Layout& l = machine_.layout;
    const ServoSpec& servo = robot_.servo;
    for (std::size_t i = 0; i < l.joints.size(); ++i) {
      const ServoJoint& j = l.joints[i];
      const JointCondition c = trial_started ? machine_.conditions[i]
                               : machine_.conditions[i] == JointCondition::lost
                                   ? JointCondition::lost
                                   : JointCondition::working;
      if (c == JointCondition::lost) {
        sim_.idle(j);
      } else if (servo.kind == ServoKind::actuators) {
        if (c == JointCondition::working)
          sim_.target(j, targets[i]);
        else if (c == JointCondition::blocked)
          sim_.target(j, hold_[i]);
        else
          sim_.idle(j);  // unpowered: the trial's model gives its actuators no force
      } else if (c == JointCondition::working) {
        sim_.torque(j, legged::servo_velocity(servo, targets[i], sim_.angle(j)), servo.max_torque);
      } else if (c == JointCondition::unpowered) {
        sim_.torque(j, 0.0, 0.0);
      } else {
        sim_.torque(j, legged::servo_velocity(servo, hold_[i], sim_.angle(j)),
                    servo.blocked_torque);
      }
    }
  }
  void step() { sim_.step(); }
  const char* diverged() const {
    if (const char* alarm = sim_.failure()) return alarm;
    const BodyState b = sim_.body();
    return legged::body_diverged(b.p[0], b.p[1], b.p[2], b.up_z, b.speed);
  }
  // Where the trial starts, where blocked joints stay, and the records made empty.
  void start() {
    const Layout& l = machine_.layout;
    sim_.start_trial();
    start_ = sim_.body();
    for (std::size_t i = 0; i < l.joints.size(); ++i) hold_[i] = sim_.angle(l.joints[i]);
    r_.contacts.assign(l.feet.size(), std::vector<std::uint8_t>(robot_.control_steps(), 0));
    r_.touched_floor.assign(sim_.floor_contacts().size(), 0);
    last_orientation_ = sim_.orientation();
    frames_ = frame_rate_ ? legged::frame_count(robot_.trial.duration, *frame_rate_) : 0;
    record(0);
  }
  void after_physics_step(int steps) {
    r_.max_tilt = std::max(r_.max_tilt, std::acos(std::clamp(sim_.body().up_z, -1.0, 1.0)));
    for (std::size_t g = 0; g < r_.touched_floor.size(); ++g)
      r_.touched_floor[g] |= sim_.floor_contacts()[g];
    record(steps);
  }
  void after_control_step(int step) {
    const double control_step = robot_.controller.control_step;
    const int a = robot_.forward_axis, side = 1 - a;
    const double s = robot_.forward_sign, side_sign = a == 0 ? s : -s;  // left = up x forward
    const BodyState b = sim_.body();
    r_.max_turn_rate = std::max(r_.max_turn_rate,
                                turn_between(last_orientation_, sim_.orientation()) / control_step);
    last_orientation_ = sim_.orientation();
    r_.trajectory.push_back(
        {s * (b.p[a] - start_.p[a]), side_sign * (b.p[side] - start_.p[side]), sim_.yaw(robot_)});
    for (std::size_t f = 0; f < machine_.layout.feet.size(); ++f)
      r_.contacts[f][step] = sim_.feet()[f];
    const std::array<double, 3> up = legged::up_in_body(sim_.orientation());
    attitude_.add(s * up[a], side_sign * up[side], up[2]);
  }

  Trial finish() {
    r_.displacement = r_.trajectory.back().x;
    r_.mean_up = attitude_.mean();
    return std::move(r_);
  }

 private:
  void record(int physics_steps) {
    const double t = physics_steps * sim_.timestep();
    while (static_cast<int>(r_.frames.size()) < frames_ &&
           t >= static_cast<double>(r_.frames.size()) / *frame_rate_ - sim_.timestep() / 2)
      r_.frames.push_back(sim_.qpos());
  }

  Simulation sim_;
  const Machine& machine_;
  const Description& robot_;
  std::span<const double> parameters_;
  std::optional<double> frame_rate_;
  std::vector<double> hold_;  // where blocked joints stay, read when the trial starts
  BodyState start_{};
  std::array<double, 4> last_orientation_{};
  int frames_ = 0;
  legged::MeanAttitude attitude_;
  Trial r_;
};

}  // namespace

Outcome run_trial(const Machine& machine, const Description& robot,
                  std::span<const double> parameters, std::optional<double> frame_rate) {
  FileTrial trial(machine, robot, parameters, frame_rate);
  const double control_step = robot.controller.control_step;
  const int substeps = physics_steps_per_control_step(trial.timestep(), control_step, "the trial");
  if (auto divergence = legged::drive_trial(
          trial, {legged::settle_steps(robot.trial.settle_time, trial.timestep()),
                  robot.control_steps(), substeps, control_step}))
    return std::move(*divergence);
  return trial.finish();
}

}  // namespace tres::mjcf_robot
