#include "hexapod/render/replay.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

namespace tres::render {
namespace {

using namespace tres::hexapod;

// Geom names of hexapod_mjcf: the tibia's geom is the foot.
std::string segment_geom(int leg, int segment) {
  static constexpr const char* kNames[] = {"coxa", "femur", "foot"};
  return fmt::format("leg{}_{}", leg, kNames[segment]);
}

int id_of(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::logic_error(fmt::format("the hexapod model has no '{}'", name));
  return id;
}

}  // namespace

PoseReplay::PoseReplay(const MujocoHexapod& robot) {
  model_ = mj_copyModel(nullptr, robot.model());
  if (!model_) throw std::runtime_error("MuJoCo: cannot copy the robot's model");
  data_ = mj_makeData(model_);
  if (!data_) {
    mj_deleteModel(model_);
    throw std::runtime_error("MuJoCo: cannot allocate data for the robot's model");
  }
  body_ = id_of(model_, mjOBJ_BODY, "body");
  joint_qpos_.fill(0);
  const BodyPlan& plan = robot.plan();
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!plan.legs[leg].present) continue;
    foot_geom_[leg] = id_of(model_, mjOBJ_GEOM, segment_geom(leg, 2));
    for (int j = 0; j < kJointsPerLeg; ++j)
      joint_qpos_[leg * kJointsPerLeg + j] =
          model_->jnt_qposadr[id_of(model_, mjOBJ_JOINT, fmt::format("leg{}_j{}", leg, j))];
  }
  mark_damage(plan);
  mj_kinematics(model_, data_);
}

PoseReplay::~PoseReplay() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

// A shortened segment is red; the segment a disabled joint moves is orange (unpowered) or
// purple (blocked). Shortening wins where both apply.
void PoseReplay::mark_damage(const BodyPlan& plan) {
  const RobotDescription intact = paper_hexapod();
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegPlan& p = plan.legs[leg];
    if (!p.present) continue;
    for (int s = 0; s < kSegmentsPerLeg; ++s) {
      const SegmentPlan& seg = p.segments[s];
      const double length =
          std::hypot(seg.to.x - seg.from.x, seg.to.y - seg.from.y, seg.to.z - seg.from.z);
      const std::array<float, 4>* colour = nullptr;
      if (length < intact.segments[s].length * (1 - 1e-9)) {
        colour = &kShortenedColour;
        shortened_ = true;
      } else if (p.joints[s].condition == JointCondition::unpowered) {
        colour = &kUnpoweredColour;
        unpowered_ = true;
      } else if (p.joints[s].condition == JointCondition::blocked) {
        colour = &kBlockedColour;
        blocked_ = true;
      }
      if (colour)
        std::copy(colour->begin(), colour->end(),
                  model_->geom_rgba + 4 * id_of(model_, mjOBJ_GEOM, segment_geom(leg, s)));
    }
  }
}

void PoseReplay::show(const RobotPose& pose) {
  mjtNum* q = data_->qpos;  // the free joint comes first: position, then quaternion
  std::copy(pose.position.begin(), pose.position.end(), q);
  std::copy(pose.orientation.begin(), pose.orientation.end(), q + 3);
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!foot_geom_[leg]) continue;
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int i = leg * kJointsPerLeg + j;
      q[joint_qpos_[i]] = pose.joint_angles[i];
    }
  }
  mj_kinematics(model_, data_);
}

std::array<double, 3> PoseReplay::body_position() const {
  const mjtNum* p = data_->xpos + 3 * body_;
  return {p[0], p[1], p[2]};
}

std::optional<double> PoseReplay::foot_bottom(int leg) const {
  if (!foot_geom_[leg]) return std::nullopt;
  const int g = *foot_geom_[leg];
  const mjtNum* centre = data_->geom_xpos + 3 * g;
  const mjtNum* axes = data_->geom_xmat + 9 * g;  // row-major: column 2 is the capsule's axis
  const double half = model_->geom_size[3 * g + 1], radius = model_->geom_size[3 * g];
  const double axis_z = axes[8];
  return centre[2] - std::abs(axis_z) * half - radius;
}

std::vector<std::string> PoseReplay::legend() const {
  std::vector<std::string> lines;
  if (shortened_) lines.emplace_back("red: shortened segment");
  if (unpowered_) lines.emplace_back("orange: unpowered joint");
  if (blocked_) lines.emplace_back("purple: blocked joint");
  return lines;
}

}  // namespace tres::render
