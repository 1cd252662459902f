#include "mjcf_robot/physics.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/rng.hpp"
#include "legged/attitude.hpp"
#include "mjcf_robot/tracking.hpp"

namespace tres::mjcf_robot {
namespace {

using core::InputError;

// MuJoCo prints its warnings on stdout, where they would spoil JSON output; the ones that
// matter are read back from mjData::warning (failure() below).
void silence_mujoco_warnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = [](const char*) {}; });
}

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

bool in_subtree(const mjModel& m, int body, int root) {
  for (; body > 0; body = m.body_parentid[body])
    if (body == root) return true;
  return false;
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

// The values of attribute `attribute` in the tags of `xml`, in order; with `element`, only in
// that element's. One pass over the text rather than std::regex, whose recursion overflows
// the stack on a long file.
std::vector<std::string> attribute_values(const std::string& xml, const std::string& attribute,
                                          const std::string& element = "") {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  std::vector<std::string> values;
  std::string tag;  // the element whose tag the scan is in; empty outside tags
  for (std::size_t i = 0; i < xml.size(); ++i) {
    const char c = xml[i];
    if (c == '<') {
      std::size_t end = i + 1;
      while (end < xml.size() && !space(xml[end]) && xml[end] != '>' && xml[end] != '/') ++end;
      tag = xml.substr(i + 1, end - i - 1);
      i = end - 1;
    } else if (c == '>') {
      tag.clear();
    } else if (tag.empty()) {
      continue;
    } else if (c == '"' || c == '\'') {
      const std::size_t close = xml.find(c, i + 1);
      if (close == std::string::npos) break;
      i = close;
    } else if (space(c) && xml.compare(i + 1, attribute.size(), attribute) == 0 &&
               (element.empty() || tag == element)) {
      std::size_t k = i + 1 + attribute.size();
      while (k < xml.size() && space(xml[k])) ++k;
      if (k >= xml.size() || xml[k] != '=') continue;
      ++k;
      while (k < xml.size() && space(xml[k])) ++k;
      if (k >= xml.size() || (xml[k] != '"' && xml[k] != '\'')) continue;
      const std::size_t close = xml.find(xml[k], k + 1);
      if (close == std::string::npos) break;
      values.push_back(xml.substr(k + 1, close - k - 1));
      i = close;
    }
  }
  return values;
}

constexpr int kMaxIncludeDepth = 16;

// Checks, before MuJoCo reads them, the MJCF file `file` and every file it names (includes,
// meshes, textures, height fields, skins): each that exists must be a regular file within the
// size limit (core::check_input_file), an include must not include itself. MuJoCo would read
// a FIFO or /dev/zero forever, and recurse on an include loop until the stack overflows.
// Resolved as MuJoCo does, against the main model's folder and its compiler's meshdir,
// texturedir and assetdir; a path that does not exist is left to MuJoCo's own message.
void check_model_files(const std::filesystem::path& file, const std::filesystem::path& root,
                       std::vector<std::filesystem::path>& including) {
  namespace fs = std::filesystem;
  if (std::find(including.begin(), including.end(), file) != including.end())
    throw InputError(fmt::format(
        "the MJCF model '{}' includes '{}', which includes itself (through {} files): remove "
        "the loop of <include> elements",
        root.string(), file.string(), including.size()));
  if (including.size() >= kMaxIncludeDepth)
    throw InputError(fmt::format("the MJCF model '{}' nests <include> more than {} deep",
                                 root.string(), kMaxIncludeDepth));
  const std::string xml = core::read_input_file(
      file, including.empty() ? "MJCF model" : "MJCF file included by '" + root.string() + "',");
  including.push_back(file);
  std::vector<fs::path> folders = {root.parent_path(), file.parent_path()};
  for (const char* dir : {"meshdir", "texturedir", "assetdir"})
    for (const std::string& value : attribute_values(xml, dir, "compiler"))
      folders.push_back(root.parent_path() / value);
  const std::vector<std::string> includes = attribute_values(xml, "file", "include");
  for (const std::string& named : attribute_values(xml, "file")) {
    const bool include = std::find(includes.begin(), includes.end(), named) != includes.end();
    for (const fs::path& folder : folders) {
      const fs::path path = (folder / named).lexically_normal();
      if (!core::path_exists(path)) continue;
      if (include)
        check_model_files(path, root, including);
      else
        core::check_input_file(path, "file named by the MJCF model '" + root.string() + "',");
    }
  }
  including.pop_back();
}

}  // namespace

void ModelDeleter::operator()(mjModel_* model) const {
  mj_deleteModel(model);
}

ModelPtr load_model(const std::filesystem::path& mjcf) {
  std::vector<std::filesystem::path> including;
  check_model_files(mjcf, mjcf, including);
  silence_mujoco_warnings();
  char error[1000] = "";
  ModelPtr model(mj_loadXML(mjcf.string().c_str(), nullptr, error, sizeof error));
  if (!model)
    throw InputError(fmt::format("MuJoCo refused the model '{}': {}", mjcf.string(), error));
  return model;
}

double model_timestep(const mjModel_& model) {
  return model.opt.timestep;
}

std::string saved_model(const mjModel_& model) {
  // MuJoCo 2.2 writes the file format only to a file (into a buffer it pads the arrays, which
  // mj_loadModel refuses), so through a temporary file.
  std::string path = (std::filesystem::temp_directory_path() / "tres-model-XXXXXX").string();
  const int fd = ::mkstemp(path.data());
  if (fd < 0) throw std::runtime_error(fmt::format("cannot create a temporary file '{}'", path));
  ::close(fd);
  mj_saveModel(&model, path.c_str(), nullptr, 0);
  std::ifstream file(path, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  std::filesystem::remove(path);
  if (bytes.empty()) throw std::runtime_error("MuJoCo wrote no model file");
  return bytes;
}

int physics_steps_per_control_step(double timestep, double control_step, const std::string& what) {
  const double steps = control_step / timestep;
  // At most a million physics steps per control step: beyond, a timestep is a typo.
  if (!(timestep > 0) || !(steps >= 1 && steps <= 1e6) ||
      std::abs(steps - std::round(steps)) > 1e-9)
    throw InputError(fmt::format(
        "{}: time step {} s is not allowed: it must divide the {} s control step into a whole "
        "number of steps, 1 to 1000000",
        what, timestep, control_step));
  return static_cast<int>(std::lround(steps));
}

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
