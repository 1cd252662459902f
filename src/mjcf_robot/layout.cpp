// Naming things in the model: the Layout of a description, its parts' geoms, damage targets, legs.
#include "mjcf_robot/physics.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "core/error.hpp"
#include "mjcf_robot/model_query.hpp"
#include "mjcf_robot/tracking.hpp"

namespace tres::mjcf_robot {

namespace detail {

bool in_subtree(const mjModel& m, int body, int root) {
  for (; body > 0; body = m.body_parentid[body])
    if (body == root) return true;
  return false;
}

}  // namespace detail

namespace {

using core::InputError;
using detail::in_subtree;

std::vector<std::string> names_of(const mjModel& m, mjtObj type, int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i)
    if (const char* name = mj_id2name(&m, type, i)) names.emplace_back(name);
  return names;
}

std::string listed(const std::vector<std::string>& names) {
  return names.empty() ? "(none named)" : fmt::format("{}", fmt::join(names, ", "));
}

int find_id(const mjModel& m, mjtObj type, const std::string& name, const std::string& field,
            const char* kind, int count) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0)
    throw InputError(fmt::format("field '{}': the model has no {} '{}'; its {}s are: {}", field,
                                 kind, name, kind, listed(names_of(m, type, count))));
  return id;
}

// The actuator that moves `joint` (transmission: the joint), or -1.
int actuator_of(const mjModel& m, int joint) {
  for (int a = 0; a < m.nu; ++a)
    if (m.actuator_trntype[a] == mjTRN_JOINT && m.actuator_trnid[2 * a] == joint) return a;
  return -1;
}

void check_servo(const Description& robot, const mjModel& m, const ServoJoint& j,
                 const std::string& field) {
  if (j.actuator < 0)
    throw InputError(
        fmt::format("robot description '{}': field '{}': joint '{}' has no servo: the model has no "
                    "actuator on it (add "
                    "<motor joint=\"{}\"/> for the velocity servo, <position joint=\"{}\"/> for "
                    "\"actuators\")",
                    robot.file.string(), field, j.name, j.name, j.name));
  const bool motor = m.actuator_gaintype[j.actuator] == mjGAIN_FIXED &&
                     m.actuator_biastype[j.actuator] == mjBIAS_NONE;
  if (robot.servo.kind == ServoKind::velocity && !motor)
    throw InputError(
        fmt::format("robot description '{}': field '{}': joint '{}' has an actuator that is not a "
                    "<motor>; the velocity servo "
                    "needs a motor (torque = ctrl x gear), or set servo.type to \"actuators\"",
                    robot.file.string(), field, j.name));
  if (robot.servo.kind == ServoKind::actuators && motor)
    throw InputError(
        fmt::format("robot description '{}': field '{}': joint '{}' has a <motor>, which takes "
                    "torque, not a target angle; "
                    "\"actuators\" needs position actuators, or set servo.type to \"velocity\"",
                    robot.file.string(), field, j.name));
  if (robot.servo.kind == ServoKind::velocity && m.actuator_ctrllimited[j.actuator]) {
    // MuJoCo clips ctrl to its range: a larger bound would be clipped without a word.
    const double* range = m.actuator_ctrlrange + 2 * j.actuator;
    const double gear = std::abs(m.actuator_gear[6 * j.actuator]);
    const double most = std::min(std::abs(range[0]), std::abs(range[1])) * gear;
    for (const auto& [name, torque] :
         {std::pair{"servo.max_torque", robot.servo.max_torque},
          std::pair{"servo.blocked_torque", robot.servo.blocked_torque}})
      if (torque > most)
        throw InputError(fmt::format(
            "robot description '{}': field '{}' is {} N.m, more than joint '{}''s motor can give: "
            "ctrlrange [{}, {}] x "
            "gear {} = {} N.m; lower '{}' to at most {} or widen the motor's ctrlrange",
            robot.file.string(), name, torque, j.name, range[0], range[1], gear, most, name, most));
  }
}

// Each driven joint's neutral target, which the controller names and the joint's range holds.
void check_neutral(const Description& robot, const mjModel& m, Layout& l) {
  const std::string file = robot.file.string();
  for (const auto& [joint, angle] : robot.controller.neutral) {
    const auto found = std::find_if(l.joints.begin(), l.joints.end(),
                                    [&](const ServoJoint& s) { return s.name == joint; });
    if (found == l.joints.end()) {
      std::vector<std::string> driven;
      for (const ServoJoint& s : l.joints) driven.push_back(s.name);
      throw InputError(fmt::format(
          "robot description '{}': field 'controller.neutral.{}': '{}' is not a driven joint; "
          "the driven joints are: {}",
          file, joint, joint, listed(driven)));
    }
    found->neutral = angle;
  }
  for (const ServoJoint& s : l.joints) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, s.name.c_str());
    const double* range = m.jnt_range + 2 * j;
    if (m.jnt_limited[j] && !(s.neutral >= range[0] && s.neutral <= range[1]))
      throw InputError(fmt::format(
          "robot description '{}': joint '{}' has the range [{}, {}], which excludes its neutral "
          "target {}: give field 'controller.neutral.{}', an angle in the range (the pose its "
          "oscillators swing around)",
          file, s.name, range[0], range[1], s.neutral, s.name));
  }
}

}  // namespace

Layout Layout::of(const Description& robot, const mjModel_& model) {
  const mjModel& m = model;
  const std::string file = robot.file.string();
  auto in_file = [&](auto&& f) {
    try {
      return f();
    } catch (const InputError& e) {
      throw InputError(fmt::format("robot description '{}': {}", file, e.what()));
    }
  };
  Layout l;
  l.root_body = in_file(
      [&] { return find_id(m, mjOBJ_BODY, robot.root_body, "root_body", "body", m.nbody); });
  const int free = m.body_jntadr[l.root_body];
  if (m.body_jntnum[l.root_body] < 1 || m.jnt_type[free] != mjJNT_FREE)
    throw InputError(fmt::format(
        "robot description '{}': field 'root_body': body '{}' has no free joint; the root body "
        "must be the one with <freejoint/> (the robot moves freely on the floor)",
        file, robot.root_body));
  l.root_qpos = m.jnt_qposadr[free];
  l.root_dof = m.jnt_dofadr[free];
  l.floor_geom = in_file(
      [&] { return find_id(m, mjOBJ_GEOM, robot.floor_geom, "floor_geom", "geom", m.ngeom); });
  if (const auto& pose = robot.trial.start_pose)
    l.start_key = in_file(
        [&] { return find_id(m, mjOBJ_KEY, *pose, "trial.start_pose", "keyframe", m.nkey); });
  for (std::size_t f = 0; f < robot.feet.size(); ++f)
    l.feet.push_back(in_file(
        [&] { return part_geoms(m, robot.feet[f], l.root_body, fmt::format("feet[{}]", f)); }));
  const std::vector<Part>& watched = robot.trial.sensors.lost_when.floor_contact;
  for (std::size_t i = 0; i < watched.size(); ++i)
    in_file([&] {
      return part_geoms(m, watched[i], l.root_body,
                        fmt::format("trial.sensors.lost_when.floor_contact[{}]", i));
    });
  for (std::size_t o = 0; o < robot.controller.oscillators.size(); ++o) {
    std::vector<std::pair<std::size_t, double>> drives;
    const Oscillator& osc = robot.controller.oscillators[o];
    for (std::size_t k = 0; k < osc.drives.size(); ++k) {
      const Drive& d = osc.drives[k];
      const std::string field = fmt::format("controller.oscillators[{}].drives[{}].joint", o, k);
      const int j =
          in_file([&] { return find_id(m, mjOBJ_JOINT, d.joint, field, "joint", m.njnt); });
      if (m.jnt_type[j] != mjJNT_HINGE && m.jnt_type[j] != mjJNT_SLIDE)
        throw InputError(fmt::format(
            "robot description '{}': field '{}': joint '{}' is not a hinge or slide joint", file,
            field, d.joint));
      const auto found = std::find_if(l.joints.begin(), l.joints.end(),
                                      [&](const ServoJoint& s) { return s.name == d.joint; });
      std::size_t index = found - l.joints.begin();
      if (found == l.joints.end()) {
        ServoJoint s{d.joint, m.jnt_qposadr[j], m.jnt_dofadr[j], actuator_of(m, j), 1};
        check_servo(robot, m, s, field);
        s.gear = m.actuator_gear[6 * s.actuator];
        l.joints.push_back(s);
      }
      drives.push_back({index, d.sign * d.scale});
    }
    l.drives.push_back(std::move(drives));
  }
  check_neutral(robot, m, l);
  return l;
}

std::vector<int> part_geoms(const mjModel_& model, const Part& part, int root_body,
                            const std::string& field) {
  const mjModel& m = model;
  std::vector<int> geoms;
  if (part.kind == Part::Kind::geom) {
    geoms.push_back(find_id(m, mjOBJ_GEOM, part.name, field, "geom", m.ngeom));
  } else {
    const int b = find_id(m, mjOBJ_BODY, part.name, field, "body", m.nbody);
    for (int g = m.body_geomadr[b]; g >= 0 && g < m.body_geomadr[b] + m.body_geomnum[b]; ++g)
      geoms.push_back(g);
    if (geoms.empty())
      throw InputError(fmt::format("field '{}': body '{}' has no geoms", field, part.name));
  }
  if (!in_subtree(m, m.geom_bodyid[geoms.front()], root_body))
    throw InputError(fmt::format("field '{}': {} is not on the robot", field, part_text(part)));
  return geoms;
}

DamageTargets damage_targets(const Description& robot, const mjModel_& model) {
  const mjModel& m = model;
  const Layout l = Layout::of(robot, model);
  DamageTargets t;
  for (int b = 1; b < m.nbody; ++b)
    if (b != l.root_body && in_subtree(m, b, l.root_body))
      if (const char* name = mj_id2name(&m, mjOBJ_BODY, b)) t.bodies.emplace_back(name);
  for (int g = 0; g < m.ngeom; ++g) {
    const int b = m.geom_bodyid[g];
    const bool rod = m.geom_type[g] == mjGEOM_CAPSULE || m.geom_type[g] == mjGEOM_CYLINDER;
    if (rod && b != l.root_body && in_subtree(m, b, l.root_body) && m.body_geomnum[b] == 1)
      if (const char* name = mj_id2name(&m, mjOBJ_GEOM, g)) t.geoms.emplace_back(name);
  }
  for (const ServoJoint& j : l.joints) t.joints.push_back(j.name);
  for (int j = 0; j < m.njnt; ++j)
    if (m.jnt_bodyid[j] != l.root_body && in_subtree(m, m.jnt_bodyid[j], l.root_body))
      if (const char* name = mj_id2name(&m, mjOBJ_JOINT, j)) t.body_joints.emplace_back(name);
  for (int g = 0; g < m.ngeom; ++g)
    if (m.geom_bodyid[g] != l.root_body && in_subtree(m, m.geom_bodyid[g], l.root_body))
      if (const char* name = mj_id2name(&m, mjOBJ_GEOM, g)) t.body_geoms.emplace_back(name);
  return t;
}

std::vector<std::string> leg_bodies(const Description& robot, const mjModel_& model) {
  const mjModel& m = model;
  const Layout l = Layout::of(robot, model);
  std::vector<std::string> legs;
  for (const std::vector<int>& foot : l.feet) {
    int b = m.geom_bodyid[foot.front()];
    while (b > 0 && m.body_parentid[b] != l.root_body) b = m.body_parentid[b];
    const char* name = b > 0 ? mj_id2name(&m, mjOBJ_BODY, b) : nullptr;
    if (name && std::find(legs.begin(), legs.end(), name) == legs.end()) legs.emplace_back(name);
  }
  return legs;
}

}  // namespace tres::mjcf_robot
