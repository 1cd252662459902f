#include "hexapod/candidate_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "core/error.hpp"
#include "hexapod/body_plan.hpp"

namespace tres::hexapod {
namespace {

constexpr int kLengthLevels = static_cast<int>(kLengthFactors.size());
constexpr const char* kSegmentName[] = {"coxa", "femur", "tibia"};

bool segment_present(const LegModel& leg, int segment) {
  return segment == 0 || (segment == 1 ? leg.femur_present() : leg.tibia_present());
}

// The description with the candidate's lengths; motors that do not work are unpowered.
BodyPlan candidate_plan(const RobotDescription& robot, const CandidateParameters& candidate) {
  Damage as_damage;
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegModel& m = candidate.legs[leg];
    as_damage.legs[leg].segment_scale = {1.0, m.femur, m.tibia};
    for (int j = 0; j < kJointsPerLeg; ++j)
      as_damage.legs[leg].joints[j] =
          m.motor_works[j] ? JointCondition::working : JointCondition::unpowered;
  }
  BodyPlan plan = plan_body(robot, as_damage);
  double lowest = -robot.body.size_z / 2;  // as plan_body, over the parts that exist
  for (int leg = 0; leg < kLegs; ++leg)
    for (int s = 0; s < kSegmentsPerLeg; ++s)
      if (segment_present(candidate.legs[leg], s)) {
        const SegmentPlan& seg = plan.legs[leg].segments[s];
        lowest = std::min({lowest, seg.from.z - seg.radius, seg.to.z - seg.radius});
      }
  plan.standing_height = -lowest;
  return plan;
}

std::string vec(const Vec3& v) {
  return fmt::format("{:.17g} {:.17g} {:.17g}", v.x, v.y, v.z);
}

std::string geom_name(int leg, int segment) {
  return segment == 2 ? fmt::format("leg{}_foot", leg)
                      : fmt::format("leg{}_{}", leg, kSegmentName[segment]);
}

// MuJoCo's capsule inertia (user_objects.cc, mjCGeom::SetInertia): a cylinder and two
// hemispheres sharing the mass by volume. Returns {transverse, axial}.
std::array<double, 2> capsule_inertia(double mass, double radius, double length) {
  const double height = length, r = radius;
  const double sphere_mass = mass * 4 * r / (4 * r + 3 * height);
  const double cylinder_mass = mass - sphere_mass;
  const double sphere_inertia = sphere_mass * 2 * r * r / 5;
  const double transverse = cylinder_mass * (3 * r * r + height * height) / 12 + sphere_inertia +
                            sphere_mass * height * (3 * r + 2 * height) / 8;
  const double axial = cylinder_mass * r * r / 2 + sphere_inertia;
  return {transverse, axial};
}

int id_of(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::logic_error("candidate model: no " + name);
  return id;
}

mjModel* compile_mjcf(const std::string& xml) {
  static std::once_flag once;  // MuJoCo's warnings are read from mjData (mujoco_self_model.cpp)
  std::call_once(once, [] { mju_user_warning = [](const char*) {}; });
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "candidate.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot make an in-memory file for the model");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error(fmt::format("MuJoCo rejected a candidate model: {}", error));
  return model;
}

// Places one capsule segment of the template on its (possibly rescaled) axis.
void edit_segment(mjModel* m, int body, int geom, const SegmentPlan& seg, bool present) {
  const Vec3 d{seg.to.x - seg.from.x, seg.to.y - seg.from.y, seg.to.z - seg.from.z};
  const double length = std::hypot(d.x, d.y, d.z);
  const mjtNum centre[3] = {(seg.from.x + seg.to.x) / 2, (seg.from.y + seg.to.y) / 2,
                            (seg.from.z + seg.to.z) / 2};
  if (present) {
    m->geom_size[3 * geom + 1] = length / 2;
    m->geom_rbound[geom] = seg.radius + length / 2;
    std::copy(centre, centre + 3, m->geom_pos + 3 * geom);
    std::copy(centre, centre + 3, m->body_ipos + 3 * body);  // one geom: its centre is the COM
  }
  m->body_mass[body] = present ? seg.mass : 0.0;
  // The principal axis along the segment takes the axial moment, the others the transverse.
  mjtNum axes[9];
  mju_quat2Mat(axes, m->body_iquat + 4 * body);  // column k: principal axis k, body frame
  const Vec3 unit = length > 0 ? Vec3{d.x / length, d.y / length, d.z / length} : Vec3{0, 0, 1};
  int axial = 0;
  double best = -1;
  for (int k = 0; k < 3; ++k) {
    const double along = std::abs(axes[k] * unit.x + axes[3 + k] * unit.y + axes[6 + k] * unit.z);
    if (along > best) best = along, axial = k;
  }
  const auto [transverse, axial_moment] =
      present ? capsule_inertia(seg.mass, seg.radius, length) : std::array<double, 2>{0, 0};
  for (int k = 0; k < 3; ++k)
    m->body_inertia[3 * body + k] = k == axial ? axial_moment : transverse;
}

// Keeps only the floor pairs whose robot geom exists, in their order.
void keep_pairs(mjModel* m, const std::vector<bool>& geom_exists) {
  int kept = 0;
  for (int p = 0; p < m->npair; ++p) {
    if (!geom_exists[m->pair_geom2[p]]) continue;
    auto move = [&](auto* array, int width) {
      std::copy(array + width * p, array + width * (p + 1), array + width * kept);
    };
    move(m->pair_dim, 1);
    move(m->pair_geom1, 1);
    move(m->pair_geom2, 1);
    move(m->pair_signature, 1);
    move(m->pair_solref, mjNREF);
    move(m->pair_solimp, mjNIMP);
    move(m->pair_margin, 1);
    move(m->pair_gap, 1);
    move(m->pair_friction, 5);
    ++kept;
  }
  m->npair = kept;
}

}  // namespace

std::vector<int> candidate_gene_levels() {
  std::vector<int> levels;
  for (int leg = 0; leg < kLegs; ++leg)
    levels.insert(levels.end(), {kLengthLevels, kLengthLevels, 2, 2, 2});
  return levels;
}

std::vector<int> nominal_candidate_genome() {
  std::vector<int> genome;
  for (int leg = 0; leg < kLegs; ++leg)
    genome.insert(genome.end(), {kNominalLengthLevel, kNominalLengthLevel, 1, 1, 1});
  return genome;
}

CandidateParameters candidate_from_genome(std::span<const int> genome) {
  if (genome.size() != kModelGenes)
    throw core::InputError(
        fmt::format("a candidate self-model has {} genes, not {}", kModelGenes, genome.size()));
  const std::vector<int> levels = candidate_gene_levels();
  for (std::size_t g = 0; g < genome.size(); ++g)
    if (genome[g] < 0 || genome[g] >= levels[g])
      throw core::InputError(
          fmt::format("candidate gene {} is {}; it must be in 0..{}", g, genome[g], levels[g] - 1));
  CandidateParameters c;
  for (int leg = 0; leg < kLegs; ++leg) {
    const int* g = genome.data() + leg * kModelGenesPerLeg;
    c.legs[leg].femur = kLengthFactors[g[0]];
    c.legs[leg].tibia = kLengthFactors[g[1]];
    for (int j = 0; j < kJointsPerLeg; ++j) c.legs[leg].motor_works[j] = g[2 + j] == 1;
  }
  return c;
}

std::vector<int> canonical_candidate_genome(std::span<const int> genome) {
  const CandidateParameters c = candidate_from_genome(genome);
  std::vector<int> canonical(genome.begin(), genome.end());
  for (int leg = 0; leg < kLegs; ++leg) {
    int* g = canonical.data() + leg * kModelGenesPerLeg;
    // no tibia, nothing for j1 to move
    if (!c.legs[leg].femur_present()) g[1] = kNominalLengthLevel, g[3] = 1;
    if (!c.legs[leg].tibia_present()) g[4] = 1;  // nothing for j2 to move
  }
  return canonical;
}

std::string candidate_mjcf(const RobotDescription& robot, const CandidateParameters& candidate,
                           const MujocoSettings& settings) {
  const BodyPlan plan = candidate_plan(robot, candidate);
  std::string legs, actuators, pairs;
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegPlan& p = plan.legs[leg];
    std::string open, close;
    for (int s = 0; s < kSegmentsPerLeg && segment_present(candidate.legs[leg], s); ++s) {
      const SegmentPlan& seg = p.segments[s];
      const std::string indent(6 + 2 * s, ' ');
      open += fmt::format(
          "{0}<body name=\"leg{1}_{2}\">\n"
          "{0}  <joint name=\"leg{1}_j{3}\" pos=\"{4}\" axis=\"{5}\"/>\n"
          "{0}  <geom name=\"{6}\" type=\"capsule\" size=\"{7:.17g}\" fromto=\"{4} {8}\" "
          "mass=\"{9:.17g}\"/>\n",
          indent, leg, kSegmentName[s], s, vec(p.joints[s].anchor), vec(p.joints[s].axis),
          geom_name(leg, s), seg.radius, vec(seg.to), seg.mass);
      close = indent + "</body>\n" + close;
      actuators +=
          fmt::format("    <motor name=\"leg{0}_j{1}\" joint=\"leg{0}_j{1}\" gear=\"{2}\"/>\n", leg,
                      s, candidate.legs[leg].motor_works[s] ? 1 : 0);
      pairs += fmt::format("    <pair geom1=\"floor\" geom2=\"{}\"/>\n", geom_name(leg, s));
    }
    legs += open + close;
  }
  MjcfLook look;  // compiled only: nothing to draw, every digit of the sizes
  look.model = "hexapod-candidate";
  look.digits = 17;
  return hexapod_document(look, mjcf_arguments(plan, settings, legs, actuators, pairs));
}

// ---------------------------------------------------------------- CandidateModel

CandidateModel::CandidateModel(mjModel* model, BodyPlan plan, MujocoSettings settings,
                               ActionSchedule schedule)
    : model_(model), plan_(std::move(plan)), settings_(settings), schedule_(schedule) {}

CandidateModel::~CandidateModel() {
  if (model_) mj_deleteModel(model_);
}

CandidateModel::CandidateModel(CandidateModel&& other) noexcept
    : model_(std::exchange(other.model_, nullptr)),
      plan_(other.plan_),
      settings_(other.settings_),
      schedule_(other.schedule_) {}

CandidateModel& CandidateModel::operator=(CandidateModel&& other) noexcept {
  if (this != &other) {
    if (model_) mj_deleteModel(model_);
    model_ = std::exchange(other.model_, nullptr);
    plan_ = other.plan_;
    settings_ = other.settings_;
    schedule_ = other.schedule_;
  }
  return *this;
}

std::vector<std::optional<BodyOrientation>> CandidateModel::predict(
    std::span<const int> actions) const {
  std::vector<std::optional<BodyOrientation>> readings;
  for (const auto& trace : one_leg_actions_on(*model_, plan_, settings_, actions, schedule_))
    readings.push_back(trace ? std::optional(ideal_reading(*trace)) : std::nullopt);
  return readings;
}

RolloutOutcome CandidateModel::simulate(const Controller& controller) const {
  return simulate_on(*model_, plan_, settings_, controller);
}

std::vector<BodySummary> CandidateModel::bodies() const {
  std::vector<BodySummary> out;
  for (int b = 1; b < model_->nbody; ++b) {
    if (model_->body_mass[b] <= 0) continue;
    BodySummary s;
    s.name = mj_id2name(model_, mjOBJ_BODY, b);
    s.mass = model_->body_mass[b];
    std::copy(model_->body_ipos + 3 * b, model_->body_ipos + 3 * b + 3, s.com.begin());
    mjtNum q[9];
    mju_quat2Mat(q, model_->body_iquat + 4 * b);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double sum = 0;
        for (int k = 0; k < 3; ++k)
          sum += q[3 * i + k] * model_->body_inertia[3 * b + k] * q[3 * j + k];
        s.inertia[3 * i + j] = sum;
      }
    out.push_back(s);
  }
  return out;
}

double CandidateModel::standing_height() const {
  return model_->qpos0[2];
}

int CandidateModel::active_contact_pairs() const {
  return model_->npair;
}

// ---------------------------------------------------------------- CandidateModels

CandidateModels::CandidateModels(const RobotDescription& robot, MujocoSettings settings,
                                 ActionSchedule schedule)
    : robot_(robot), settings_(settings), schedule_(schedule) {
  substeps_per_control_period(settings_.timestep);
  template_ = compile_mjcf(candidate_mjcf(robot_, CandidateParameters{}, settings_));
}

CandidateModels::~CandidateModels() {
  mj_deleteModel(template_);
}

CandidateModel CandidateModels::compile(const CandidateParameters& candidate) const {
  return CandidateModel(compile_mjcf(candidate_mjcf(robot_, candidate, settings_)),
                        candidate_plan(robot_, candidate), settings_, schedule_);
}

CandidateModel CandidateModels::edit(const CandidateParameters& candidate) const {
  const BodyPlan plan = candidate_plan(robot_, candidate);
  mjModel* m = mj_copyModel(nullptr, template_);
  if (!m) throw std::runtime_error("MuJoCo: cannot copy the candidate template");
  CandidateModel owner(m, plan, settings_, schedule_);  // frees m if anything below throws
  std::vector<bool> geom_exists(m->ngeom, true);
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegModel& lm = candidate.legs[leg];
    for (int s = 1; s < kSegmentsPerLeg; ++s) {
      const int body = id_of(m, mjOBJ_BODY, fmt::format("leg{}_{}", leg, kSegmentName[s]));
      const int geom = id_of(m, mjOBJ_GEOM, geom_name(leg, s));
      const bool present = segment_present(lm, s);
      edit_segment(m, body, geom, plan.legs[leg].segments[s], present);
      geom_exists[geom] = present;
    }
    const int tibia_joint = id_of(m, mjOBJ_JOINT, fmt::format("leg{}_j2", leg));
    const Vec3& anchor = plan.legs[leg].joints[2].anchor;  // the femur's far end
    m->jnt_pos[3 * tibia_joint] = anchor.x;
    m->jnt_pos[3 * tibia_joint + 1] = anchor.y;
    m->jnt_pos[3 * tibia_joint + 2] = anchor.z;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int actuator = id_of(m, mjOBJ_ACTUATOR, fmt::format("leg{}_j{}", leg, j));
      m->actuator_gear[6 * actuator] = lm.motor_works[j] && segment_present(lm, j) ? 1 : 0;
    }
  }
  keep_pairs(m, geom_exists);
  const int root = id_of(m, mjOBJ_BODY, "body");
  m->body_pos[3 * root + 2] = m->qpos0[2] = plan.standing_height + 0.001;
  // Subtree masses, inverse weights, actuator lengths, statistics: MuJoCo's own recomputation.
  mjData* d = mj_makeData(m);
  if (!d) throw std::runtime_error("MuJoCo: cannot allocate simulation data");
  mj_setConst(m, d);
  mj_deleteData(d);
  return owner;
}

}  // namespace tres::hexapod
