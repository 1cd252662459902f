// The damaged machines: damage and the reality gap applied to a copy of the model.
#include "mjcf_robot/physics.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "core/rng.hpp"
#include "mjcf_robot/model_query.hpp"

namespace tres::mjcf_robot {
namespace {

using detail::in_subtree;

// Each body of `root`'s subtree in turn.
template <class F>
void for_subtree(const mjModel& m, int root, F f) {
  for (int b = 1; b < m.nbody; ++b)
    if (in_subtree(m, b, root)) f(b);
}

void lose(mjModel& m, int root, std::vector<JointCondition>& conditions, const Layout& layout) {
  for_subtree(m, root, [&](int b) {
    m.body_mass[b] = 0;
    for (int k = 0; k < 3; ++k) m.body_inertia[3 * b + k] = 0;
    for (int g = m.body_geomadr[b]; g >= 0 && g < m.body_geomadr[b] + m.body_geomnum[b]; ++g) {
      m.geom_contype[g] = m.geom_conaffinity[g] = 0;
      m.geom_rgba[4 * g + 3] = 0;
      for (int p = 0; p < m.npair; ++p)  // explicit pairs ignore contype: never within margin
        if (m.pair_geom1[p] == g || m.pair_geom2[p] == g) m.pair_margin[p] = -mjMAXVAL;
    }
    for (int j = m.body_jntadr[b]; j >= 0 && j < m.body_jntadr[b] + m.body_jntnum[b]; ++j) {
      // Massless, a joint's only inertia is its armature: keep it positive.
      m.dof_armature[m.jnt_dofadr[j]] = std::max(m.dof_armature[m.jnt_dofadr[j]], 1e-3);
      for (std::size_t i = 0; i < layout.joints.size(); ++i)
        if (m.jnt_qposadr[j] == layout.joints[i].qpos) conditions[i] = JointCondition::lost;
    }
  });
}

// The mass properties MuJoCo's compiler gives a lone capsule or cylinder of this size and mass,
// along its own z axis: the inertia of a shortened geom as a fresh model would have it.
struct RodInertia {
  double inertia[3];
  double iquat[4];
};
RodInertia rod_inertia(int type, double radius, double half_length, double mass) {
  const std::string xml = fmt::format(
      "<mujoco><worldbody><body><freejoint/><geom type=\"{}\" size=\"{:.17g} {:.17g}\" "
      "mass=\"{:.17g}\"/></body></worldbody></mujoco>",
      type == mjGEOM_CAPSULE ? "capsule" : "cylinder", radius, half_length, mass);
  auto vfs = std::make_unique<mjVFS>();  // large: keep it off the stack
  mj_defaultVFS(vfs.get());
  const char* name = "rod.xml";
  mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size()));
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[500] = "";
  ModelPtr rod(mj_loadXML(name, vfs.get(), error, sizeof error));
  mj_deleteVFS(vfs.get());
  if (!rod) throw std::runtime_error(fmt::format("MuJoCo: the shortened geom: {}", error));
  RodInertia r;
  std::copy(rod->body_inertia + 3, rod->body_inertia + 6, r.inertia);
  std::copy(rod->body_iquat + 4, rod->body_iquat + 8, r.iquat);
  return r;
}

// A capsule or cylinder keeps the end nearer its body's origin (the joint) and loses the rest;
// the body (whose only geom it is) gets the mass properties of the shorter geom, as MuJoCo's
// compiler computes them.
void shorten(mjModel& m, int g, double factor) {
  const int b = m.geom_bodyid[g];
  mjtNum axis[3], z[3] = {0, 0, 1};
  mju_rotVecQuat(axis, z, m.geom_quat + 4 * g);
  mjtNum* c = m.geom_pos + 3 * g;
  const double h = m.geom_size[3 * g + 1];
  const double toward = mju_dot3(c, axis) >= 0 ? 1 : -1;  // from the near end to the far one
  mjtNum near_end[3];
  for (int k = 0; k < 3; ++k) near_end[k] = c[k] - toward * h * axis[k];
  for (int k = 0; k < 3; ++k) c[k] = near_end[k] + toward * factor * h * axis[k];
  m.geom_size[3 * g + 1] = factor * h;
  m.geom_rbound[g] -= (1 - factor) * h;
  m.body_mass[b] *= factor;
  const RodInertia rod =
      rod_inertia(m.geom_type[g], m.geom_size[3 * g], factor * h, m.body_mass[b]);
  for (int k = 0; k < 3; ++k) m.body_ipos[3 * b + k] = c[k];
  for (int k = 0; k < 3; ++k) m.body_inertia[3 * b + k] = rod.inertia[k];
  mju_mulQuat(m.body_iquat + 4 * b, m.geom_quat + 4 * g, rod.iquat);
}

void apply_physics(mjModel& m, const RobotPhysics& p) {
  m.opt.timestep = p.timestep;
  for (int g = 0; g < m.ngeom; ++g) m.geom_friction[3 * g] *= p.friction_scale;
  for (int k = 0; k < m.npair; ++k) {
    m.pair_friction[5 * k] *= p.friction_scale;
    m.pair_friction[5 * k + 1] *= p.friction_scale;
  }
  core::Rng rng(p.mass_seed);
  for (int b = 1; b < m.nbody; ++b) {
    const double f = rng.uniform(1 - p.mass_spread, 1 + p.mass_spread);
    m.body_mass[b] *= f;
    for (int k = 0; k < 3; ++k) m.body_inertia[3 * b + k] *= f;
  }
}

// Constants MuJoCo derives from masses (subtree masses, inverse weights) after an edit.
void refresh_constants(mjModel& m) {
  mjData* d = mj_makeData(&m);
  if (!d) throw std::runtime_error("MuJoCo: cannot allocate simulation data");
  mj_setConst(&m, d);
  mj_deleteData(d);
}

ModelPtr copy_of(const mjModel& model) {
  ModelPtr copy(mj_copyModel(nullptr, &model));
  if (!copy) throw std::runtime_error("MuJoCo: cannot copy the model");
  return copy;
}

// Machine::trial_model. For servo.type "actuators", unpowered joints' actuators must give no
// force once the trial has started, and only then: the robot settles on all its joints, as with
// the velocity servo. A second model rather than a control that cancels the actuator's force,
// which is exact only with the Euler integrator, no activation dynamics and within ctrlrange:
// an actuator of gain 0, no bias and no force limit gives force 0 whatever its dynamics, its
// control and the integrator. Built once per machine, not per trial, and copied only when a
// joint is unpowered: a model with meshes is megabytes.
std::shared_ptr<const mjModel> trial_model(const Description& robot, const Machine& machine) {
  const mjModel& m = *machine.model;
  std::vector<int> unpowered;  // joints of the model
  for (std::size_t i = 0; i < machine.layout.joints.size(); ++i)
    if (robot.servo.kind == ServoKind::actuators &&
        machine.conditions[i] == JointCondition::unpowered)
      unpowered.push_back(mj_name2id(&m, mjOBJ_JOINT, machine.layout.joints[i].name.c_str()));
  if (unpowered.empty()) return machine.model;
  ModelPtr copy = copy_of(m);
  for (int a = 0; a < copy->nu; ++a) {
    const int type = copy->actuator_trntype[a];
    if ((type != mjTRN_JOINT && type != mjTRN_JOINTINPARENT) ||
        std::ranges::find(unpowered, copy->actuator_trnid[2 * a]) == unpowered.end())
      continue;
    copy->actuator_gaintype[a] = mjGAIN_FIXED;
    copy->actuator_biastype[a] = mjBIAS_NONE;
    std::fill_n(copy->actuator_gainprm + mjNGAIN * a, mjNGAIN, 0.0);
    std::fill_n(copy->actuator_biasprm + mjNBIAS * a, mjNBIAS, 0.0);
    copy->actuator_forcelimited[a] = 0;  // a force range need not hold 0
  }
  return copy;
}

}  // namespace

Machine self_model_machine(const Description& robot, const mjModel_& model, double timestep,
                           double velocity_gain) {
  physics_steps_per_control_step(timestep, robot.controller.control_step, "the self-model");
  Machine machine{copy_of(model), {}, Layout::of(robot, model), {}, velocity_gain};
  machine.model->opt.timestep = timestep;
  machine.trial_model = machine.model;
  machine.conditions.assign(machine.layout.joints.size(), JointCondition::working);
  return machine;
}

RobotPhysics robot_physics(const RealityGap& gap) {
  return {gap.timestep, gap.servo_velocity_gain, gap.friction_scale, gap.mass_spread,
          gap.mass_seed};
}

Machine damaged_machine(const Description& robot, const mjModel_& model, const Damage& damage,
                        const RobotPhysics& physics) {
  physics_steps_per_control_step(physics.timestep, robot.controller.control_step,
                                 "the robot's physics");
  Machine machine{copy_of(model), {}, Layout::of(robot, model), {}, physics.servo_velocity_gain};
  machine.conditions.assign(machine.layout.joints.size(), JointCondition::working);
  mjModel& m = *machine.model;
  for (const DamageItem& item : damage.items) {
    if (item.type == DamageType::lose) {
      const int body = item.by == LoseBy::body ? mj_name2id(&m, mjOBJ_BODY, item.name.c_str())
                       : item.by == LoseBy::joint
                           ? m.jnt_bodyid[mj_name2id(&m, mjOBJ_JOINT, item.name.c_str())]
                           : m.geom_bodyid[mj_name2id(&m, mjOBJ_GEOM, item.name.c_str())];
      lose(m, body, machine.conditions, machine.layout);
    } else if (item.type == DamageType::shorten) {
      shorten(m, mj_name2id(&m, mjOBJ_GEOM, item.name.c_str()), item.factor);
    } else {
      const auto j = std::find_if(machine.layout.joints.begin(), machine.layout.joints.end(),
                                  [&](const ServoJoint& s) { return s.name == item.name; });
      JointCondition& c = machine.conditions[j - machine.layout.joints.begin()];
      if (c != JointCondition::lost)
        c = item.type == DamageType::unpower ? JointCondition::unpowered : JointCondition::blocked;
    }
  }
  apply_physics(m, physics);
  refresh_constants(m);
  machine.trial_model = trial_model(robot, machine);
  return machine;
}

}  // namespace tres::mjcf_robot
