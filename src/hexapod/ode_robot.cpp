#include "hexapod/ode_robot.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <ode/ode.h>

#include "core/error.hpp"

namespace tres::hexapod {
namespace {

// dInitODE2 once per process; ODE wants its per-thread data allocated before a thread uses it.
void prepare_ode_for_this_thread() {
  static std::once_flag initialised;
  std::call_once(initialised, [] {
    if (!dInitODE2(0)) throw std::runtime_error("ODE: dInitODE2 failed");
  });
  thread_local bool allocated = false;
  if (allocated) return;
  if (!dAllocateODEDataForThread(dAllocateMaskAll))
    throw std::runtime_error("ODE: dAllocateODEDataForThread failed");
  allocated = true;
}

struct ThreadingDeleter {
  void operator()(dThreadingImplementationID t) const { dThreadingFreeImplementation(t); }
};
struct WorldDeleter {
  void operator()(dWorldID w) const { dWorldDestroy(w); }  // also its bodies and joints
};
struct JointGroupDeleter {
  void operator()(dJointGroupID g) const { dJointGroupDestroy(g); }
};
struct GeomDeleter {
  void operator()(dGeomID g) const { dGeomDestroy(g); }
};
using ThreadingPtr = std::unique_ptr<dxThreadingImplementation, ThreadingDeleter>;
using WorldPtr = std::unique_ptr<dxWorld, WorldDeleter>;
using JointGroupPtr = std::unique_ptr<dxJointGroup, JointGroupDeleter>;
using GeomPtr = std::unique_ptr<dxGeom, GeomDeleter>;

constexpr int kMaxContactsPerGeom = 4;
constexpr double kDropClearance = 0.001;  // start just above the floor, never inside it

double distance(const Vec3& a, const Vec3& b) {
  return std::hypot(b.x - a.x, b.y - a.y, b.z - a.z);
}

// A geom the floor can touch, and whose contact the trial records.
struct RobotGeom {
  GeomPtr geom;
  int leg = -1;  // -1 for the body box
  Segment segment = Segment::coxa;
};

// The HexapodPhysics adapter: one ODE world holding one robot on a flat floor.
class OdePhysics {
 public:
  OdePhysics(const BodyPlan& plan, const OdeSettings& settings)
      : plan_(plan),
        settings_(settings),
        lift_(plan.standing_height + kDropClearance),
        threading_(dThreadingAllocateSelfThreadedImplementation()),
        world_(dWorldCreate()),
        contacts_(dJointGroupCreate(0)),
        floor_(dCreatePlane(nullptr, 0, 0, 1, 0)) {
    if (!threading_ || !world_ || !contacts_ || !floor_)
      throw std::runtime_error("ODE: could not create the world");
    // ODE's default threading object is shared by all worlds and not thread-safe: own one.
    dWorldSetStepThreadingImplementation(
        world_.get(), dThreadingImplementationGetFunctions(threading_.get()), threading_.get());
    dWorldSetGravity(world_.get(), 0, 0, -9.81);
    dWorldSetERP(world_.get(), settings.world_erp);
    dWorldSetCFM(world_.get(), settings.world_cfm);
    build_body();
    for (int leg = 0; leg < kLegs; ++leg)
      if (plan.legs[leg].present) build_leg(leg);
  }

  double joint_angle(int i) const { return dJointGetHingeAngle(joints_[i]); }

  void drive(int i, double target_velocity, double max_torque) {
    dJointSetHingeParam(joints_[i], dParamVel, target_velocity);
    dJointSetHingeParam(joints_[i], dParamFMax, max_torque);
  }

  void step() {
    feet_on_floor_.fill(false);
    body_on_floor_ = false;
    for (const RobotGeom& g : geoms_) {
      if (collide_with_floor(g.geom.get()) == 0) continue;
      if (g.leg < 0)
        body_on_floor_ = true;
      else if (g.segment == Segment::tibia)
        feet_on_floor_[g.leg] = true;
    }
    if (!dWorldStep(world_.get(), settings_.timestep))
      throw std::runtime_error("ODE: dWorldStep could not allocate its working memory");
    dJointGroupEmpty(contacts_.get());
  }

  BodyState body_state() const {
    const dReal* p = dBodyGetPosition(body_);
    const dReal* r = dBodyGetRotation(body_);  // row-major 3x4; column k is local axis k
    const dReal* v = dBodyGetLinearVel(body_);
    return {.position = {p[0], p[1], p[2]},
            .yaw = std::atan2(r[4], r[0]),
            .up_z = r[10],
            .speed = std::hypot(v[0], v[1], v[2])};
  }

  BodyKinematics body_kinematics() const {
    const dReal* r = dBodyGetRotation(body_);
    const dReal* v = dBodyGetLinearVel(body_);
    return {{r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10]}, {v[0], v[1], v[2]}};
  }
  std::array<double, 4> body_quaternion() const {
    const dReal* q = dBodyGetQuaternion(body_);
    return {q[0], q[1], q[2], q[3]};
  }

  bool foot_touches_floor(int leg) const { return feet_on_floor_[leg]; }
  bool body_touches_floor() const { return body_on_floor_; }
  double timestep() const { return settings_.timestep; }
  const char* failure() const { return nullptr; }  // ODE has no alarm of its own

 private:
  void build_body() {
    const Box& box = plan_.body;
    body_ = dBodyCreate(world_.get());
    dMass mass;
    dMassSetBoxTotal(&mass, box.mass, box.size_x, box.size_y, box.size_z);
    dBodySetMass(body_, &mass);
    dBodySetPosition(body_, 0, 0, lift_);
    add_geom(dCreateBox(nullptr, box.size_x, box.size_y, box.size_z), body_, -1, Segment::coxa);
  }

  void build_leg(int leg) {
    const LegPlan& plan = plan_.legs[leg];
    dBodyID parent = body_;
    for (int s = 0; s < kSegmentsPerLeg; ++s) {
      const dBodyID segment = build_segment(plan.segments[s], leg, static_cast<Segment>(s));
      joints_[leg * kJointsPerLeg + s] = build_hinge(parent, segment, plan.joints[s]);
      parent = segment;
    }
  }

  // A capsule body whose local z runs along the segment, centred at its midpoint.
  dBodyID build_segment(const SegmentPlan& plan, int leg, Segment segment) {
    const double length = distance(plan.from, plan.to);
    const dBodyID body = dBodyCreate(world_.get());
    dMass mass;
    dMassSetCapsuleTotal(&mass, plan.mass, 3, plan.radius, length);
    dBodySetMass(body, &mass);
    dBodySetPosition(body, (plan.from.x + plan.to.x) / 2, (plan.from.y + plan.to.y) / 2,
                     (plan.from.z + plan.to.z) / 2 + lift_);
    dMatrix3 rotation;
    dRFromZAxis(rotation, plan.to.x - plan.from.x, plan.to.y - plan.from.y,
                plan.to.z - plan.from.z);
    dBodySetRotation(body, rotation);
    add_geom(dCreateCapsule(nullptr, plan.radius, length), body, leg, segment);
    return body;
  }

  // Child first: ODE's hinge angle is body 1's rotation about the axis relative to body 2,
  // so this way a positive angle turns the child positively about the plan's axis.
  dJointID build_hinge(dBodyID parent, dBodyID child, const JointPlan& plan) {
    const dJointID joint = dJointCreateHinge(world_.get(), nullptr);
    dJointAttach(joint, child, parent);
    dJointSetHingeAnchor(joint, plan.anchor.x, plan.anchor.y, plan.anchor.z + lift_);
    dJointSetHingeAxis(joint, plan.axis.x, plan.axis.y, plan.axis.z);
    dJointSetHingeParam(joint, dParamLoStop, -plan_.servo.joint_limit);
    dJointSetHingeParam(joint, dParamHiStop, plan_.servo.joint_limit);
    return joint;
  }

  void add_geom(dGeomID geom, dBodyID body, int leg, Segment segment) {
    GeomPtr owned(geom);
    dGeomSetBody(geom, body);
    geoms_.push_back({std::move(owned), leg, segment});
  }

  // Adds this step's contact joints between the geom and the floor; returns their number.
  int collide_with_floor(dGeomID geom) {
    std::array<dContact, kMaxContactsPerGeom> contacts{};
    const int count =
        dCollide(geom, floor_.get(), kMaxContactsPerGeom, &contacts[0].geom, sizeof(dContact));
    for (int c = 0; c < count; ++c) {
      contacts[c].surface = surface();
      const dJointID joint = dJointCreateContact(world_.get(), contacts_.get(), &contacts[c]);
      dJointAttach(joint, dGeomGetBody(geom), nullptr);
    }
    return count;
  }

  dSurfaceParameters surface() const {
    dSurfaceParameters s{};
    s.mode = dContactApprox1 | dContactSlip1 | dContactSlip2 | dContactSoftERP | dContactSoftCFM;
    s.mu = plan_.ground_friction;
    s.slip1 = s.slip2 = settings_.contact_slip;
    s.soft_erp = settings_.contact_erp;
    s.soft_cfm = settings_.contact_cfm;
    return s;
  }

  const BodyPlan& plan_;
  OdeSettings settings_;
  double lift_;  // body-frame z to world z
  // Declared so that destruction runs geoms, contact group, world, threading.
  ThreadingPtr threading_;
  WorldPtr world_;
  JointGroupPtr contacts_;
  GeomPtr floor_;
  std::vector<RobotGeom> geoms_;
  dBodyID body_ = nullptr;
  std::array<dJointID, kJoints> joints_{};  // null for lost legs
  std::array<bool, kLegs> feet_on_floor_{};
  bool body_on_floor_ = false;
};

static_assert(ActionPhysics<OdePhysics>);

}  // namespace

OdeHexapod::OdeHexapod(const RobotDescription& robot, const Damage& damage, OdeSettings settings)
    : plan_(plan_body(robot, damage)), settings_(settings) {
  substeps_per_control_period(settings_.timestep);  // refuses a step that does not fit
}

RolloutOutcome OdeHexapod::simulate(const Controller& controller,
                                    const TrialSchedule& schedule) const {
  prepare_ode_for_this_thread();
  OdePhysics physics(plan_, settings_);
  return run_trial(physics, plan_, controller, schedule);
}

}  // namespace tres::hexapod

namespace tres::hexapod {

std::optional<AccelerometerTrace> OdeHexapod::perform(const OneLegAction& action,
                                                      const ActionSchedule& schedule) const {
  prepare_ode_for_this_thread();
  OdePhysics physics(plan_, settings_);
  settle_at_rest(physics, plan_, schedule);
  return perform_one_leg_action(physics, plan_, action, schedule);
}

}  // namespace tres::hexapod
