// Writing a description for a model not made for tres (src/mjcf_robot): neutral targets for
// joints whose range excludes 0, servo bounds the motor cannot give, fields that apply only to
// one servo type, unpowered position actuators, parts named by body, joint or geom, a floor
// from a scene file, one form of path in errors, the camera framed by the robot's size, and
// what `tres eval` and `tres render` say and write.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <regex>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "harness/platform_tools.hpp"
#include "mjcf_robot/damage.hpp"
#include "mjcf_robot/description.hpp"
#include "mjcf_robot/physics.hpp"
#include "mjcf_robot/render.hpp"
#include "platforms/platforms.hpp"
#include "render/offscreen_context.hpp"

namespace tres {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kRobots = fs::path(TRES_SOURCE_DIR) / "robots";

std::string read_text(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) ADD_FAILURE() << "no '" << from << "' to replace";
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

void says(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << message << "\nshould say: " << part;
}

class DescribedRobotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        fmt::format("tres-described-{}-{}",
                    ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // The shipped quadruped changed by `edit`, next to its model changed by `model`.
  std::string edited(const std::function<void(json&)>& edit,
                     const std::function<std::string(std::string)>& model = nullptr) {
    json d = json::parse(read_text(kRobots / "quadruped" / "quadruped.json"));
    edit(d);
    std::ofstream(root_ / "robot.json") << d.dump(2);
    const std::string xml = read_text(kRobots / "quadruped" / "quadruped.xml");
    std::ofstream(root_ / "quadruped.xml") << (model ? model(xml) : xml);
    return (root_ / "robot.json").string();
  }
  static std::string refusal(const std::string& path) {
    try {
      platforms::choose(path);
    } catch (const core::InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " was accepted";
    return "";
  }
  // The quadruped with position actuators (kp 5) instead of motors, servo.type "actuators",
  // then changed by `edit` and `model`.
  std::string with_position_actuators(
      const std::function<void(json&)>& edit = nullptr,
      const std::function<std::string(std::string)>& model = nullptr) {
    return edited(
        [&](json& d) {
          d["servo"] = {{"type", "actuators"}};
          d["reality_gap"].erase("servo_velocity_gain");
          if (edit) edit(d);
        },
        [&](std::string xml) {
          xml = std::regex_replace(xml, std::regex(R"re(<motor name="(\w+)" joint="(\w+)"/>)re"),
                                   R"re(<position name="$1" joint="$2" kp="5"/>)re");
          return model ? model(xml) : xml;
        });
  }

  fs::path root_;
};

// The quadruped's knees bent at rest: range [-2.0, -0.2] excludes 0.
std::string bent_knees(std::string xml) {
  for (const char* leg : {"fr", "fl", "rr", "rl"})
    xml =
        replaced(xml, fmt::format("<joint name=\"{}_knee\" axis=\"0 1 0\"/>", leg),
                 fmt::format("<joint name=\"{}_knee\" axis=\"0 1 0\" range=\"-2.0 -0.2\"/>", leg));
  return xml;
}

TEST_F(DescribedRobotTest, AJointWhoseRangeExcludesZeroNeedsANeutralTargetInItsRange) {
  const std::string refused = refusal(edited([](json&) {}, bent_knees));
  says(refused, "joint 'fr_knee' has the range [-2, -0.2], which excludes its neutral target 0");
  says(refused, "controller.neutral.fr_knee");
  const json neutral = {{"fr_knee", -1.0}, {"fl_knee", -1.0}, {"rr_knee", -1.0}, {"rl_knee", -1.0}};
  const std::string path =
      edited([&](json& d) { d["controller"]["neutral"] = neutral; }, bent_knees);
  const mjcf_robot::Description robot = mjcf_robot::read_description(path);
  EXPECT_EQ(robot.controller.neutral.at("rl_knee"), -1.0);
  // The targets swing around the neutral pose: at t = 0 with amplitude 0, exactly it.
  const mjcf_robot::ModelPtr model = mjcf_robot::load_model(robot.model);
  const mjcf_robot::Layout layout = mjcf_robot::Layout::of(robot, *model);
  const std::vector<double> still(robot.parameter_count(), 0.0);
  const std::vector<double> targets = mjcf_robot::joint_targets(robot, layout, still, 0.0);
  for (std::size_t i = 0; i < layout.joints.size(); ++i)
    EXPECT_EQ(targets[i], layout.joints[i].name.ends_with("_knee") ? -1.0 : 0.0)
        << layout.joints[i].name;
  // Moving: the knee's target is the neutral plus its drives.
  const std::vector<double> swing(robot.parameter_count(), 1.0);
  const std::vector<double> moving = mjcf_robot::joint_targets(robot, layout, swing, 0.1);
  const mjcf_robot::Description shipped =
      mjcf_robot::read_description(kRobots / "quadruped" / "quadruped.json");
  const mjcf_robot::ModelPtr shipped_model = mjcf_robot::load_model(shipped.model);
  const std::vector<double> around_zero = mjcf_robot::joint_targets(
      shipped, mjcf_robot::Layout::of(shipped, *shipped_model), swing, 0.1);
  for (std::size_t i = 0; i < layout.joints.size(); ++i)
    EXPECT_DOUBLE_EQ(moving[i] - around_zero[i], layout.joints[i].neutral);
  // Outside the range, or a joint that is not driven.
  says(refusal(edited(
           [&](json& d) {
             d["controller"]["neutral"] = neutral;
             d["controller"]["neutral"]["fl_knee"] = 0.5;
           },
           bent_knees)),
       "joint 'fl_knee' has the range [-2, -0.2], which excludes its neutral target 0.5");
  const std::string undriven = refusal(edited([](json& d) {
    d["controller"]["neutral"] = {{"tail", 0.1}};
  }));
  says(undriven, "controller.neutral.tail");
  says(undriven, "fr_knee");  // the driven joints
  says(refusal(edited([](json& d) {
         d["controller"]["neutral"] = {{"fr_knee", "bent"}};
       })),
       "controller.neutral.fr_knee");
}

TEST_F(DescribedRobotTest, AServoBoundAboveWhatTheMotorCanGiveIsRefusedWithBothNumbers) {
  auto limited = [](const std::string& range) {
    return [range](std::string xml) {
      return replaced(
          xml, "<motor ctrllimited=\"false\"/>",
          fmt::format("<motor ctrllimited=\"true\" ctrlrange=\"{}\" gear=\"2\"/>", range));
    };
  };
  const std::string weak = refusal(edited([](json&) {}, limited("-0.5 0.5")));
  says(weak, "field 'servo.max_torque' is 1.5 N.m");
  says(weak, "ctrlrange [-0.5, 0.5] x gear 2 = 1 N.m");
  const std::string block = refusal(edited([](json&) {}, limited("-1 1")));
  says(block, "field 'servo.blocked_torque' is 50 N.m");
  says(block, "= 2 N.m");
  // Within the motor's reach: accepted.
  EXPECT_NO_THROW(platforms::choose(
      edited([](json& d) { d["servo"]["blocked_torque"] = 2.0; }, limited("-1 1"))));
}

TEST_F(DescribedRobotTest, TheServoVelocityGainIsRequiredOnlyWhereItApplies) {
  EXPECT_NO_THROW(platforms::choose(with_position_actuators()));
  says(refusal(
           with_position_actuators([](json& d) { d["reality_gap"]["servo_velocity_gain"] = 1; })),
       "field 'reality_gap.servo_velocity_gain' is 1; it must be left out with servo.type");
  says(refusal(edited([](json& d) { d["reality_gap"].erase("servo_velocity_gain"); })),
       "field 'reality_gap.servo_velocity_gain' is missing");
}

// Unpowered means no torque for every servo type: a position actuator gives none once the
// trial has started (the trial's model), and its joint is powered while the robot settles.
TEST_F(DescribedRobotTest, AnUnpoweredPositionActuatorGivesNoTorqueOnceTheTrialStarts) {
  const mjcf_robot::Description robot = mjcf_robot::read_description(with_position_actuators());
  const mjcf_robot::ModelPtr model = mjcf_robot::load_model(robot.model);
  const mjcf_robot::DamageTargets targets = mjcf_robot::damage_targets(robot, *model);
  const mjcf_robot::Machine machine = mjcf_robot::damaged_machine(
      robot, *model, mjcf_robot::parse_damage("unpower:fr_knee", robot, targets),
      mjcf_robot::robot_physics(robot.reality_gap));
  const mjModel* settling = machine.model.get();
  for (const mjModel* m : {settling, machine.trial_model.get()}) {
    mjData* d = mj_makeData(m);
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = 0.7;  // every target 0.7 rad away
    mj_forward(m, d);
    for (const mjcf_robot::ServoJoint& j : machine.layout.joints) {
      if (j.name == "fr_knee" && m == machine.trial_model.get())
        EXPECT_EQ(d->actuator_force[j.actuator], 0.0);
      else
        EXPECT_NEAR(d->actuator_force[j.actuator], 5 * 0.7, 1e-9) << j.name;  // kp (target - 0)
    }
    mj_deleteData(d);
  }
}

// Whatever an actuator of an unpowered joint is, it gives no force in the trial's model: here
// the knee's servo is a velocity actuator, and a second actuator on it has activation
// dynamics, a velocity term and a force range that excludes 0.
TEST_F(DescribedRobotTest, EveryActuatorOfAnUnpoweredJointGivesNoForceOnceTheTrialStarts) {
  const mjcf_robot::Description robot =
      mjcf_robot::read_description(with_position_actuators(nullptr, [](std::string xml) {
        xml = replaced(xml, R"(<position name="fr_knee" joint="fr_knee" kp="5"/>)",
                       R"(<velocity name="fr_knee" joint="fr_knee" kv="2"/>)");
        return replaced(  // stateful actuators come last in MuJoCo 2.2
            xml, "</actuator>",
            R"(<general name="fr_knee_filtered" joint="fr_knee" dyntype="filter" dynprm="0.05" )"
            R"(gainprm="5" biastype="affine" biasprm="0 -5 -0.5" forcelimited="true" )"
            R"(forcerange="1 2"/></actuator>)");
      }));
  const mjcf_robot::ModelPtr model = mjcf_robot::load_model(robot.model);
  const mjcf_robot::Machine machine = mjcf_robot::damaged_machine(
      robot, *model,
      mjcf_robot::parse_damage("unpower:fr_knee", robot, mjcf_robot::damage_targets(robot, *model)),
      mjcf_robot::robot_physics(robot.reality_gap));
  const int knee = mj_name2id(model.get(), mjOBJ_JOINT, "fr_knee");
  const std::vector<int> on_knee = {mj_name2id(model.get(), mjOBJ_ACTUATOR, "fr_knee"),
                                    mj_name2id(model.get(), mjOBJ_ACTUATOR, "fr_knee_filtered")};
  const mjModel* settling = machine.model.get();
  for (const mjModel* m : {settling, machine.trial_model.get()}) {
    mjData* d = mj_makeData(m);
    d->qpos[m->jnt_qposadr[knee]] = 0.3;
    d->qvel[m->jnt_dofadr[knee]] = 1;
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = 0.7;
    for (int k = 0; k < m->na; ++k) d->act[k] = 0.7;
    mj_forward(m, d);
    for (const int a : on_knee)
      if (m == settling)
        EXPECT_NE(d->actuator_force[a], 0.0) << a;
      else
        EXPECT_EQ(d->actuator_force[a], 0.0) << a;
    mj_deleteData(d);
  }
}

// A damage acts once the trial starts, for every servo type: the robot with a knee unpowered
// settles as the undamaged one does, to the same pose, and only then the knee gives way.
TEST_F(DescribedRobotTest, AnUnpoweredJointIsPoweredWhileTheRobotSettles) {
  const std::string velocity_servo = (kRobots / "quadruped" / "quadruped.json").string();
  for (const std::string& path : {velocity_servo, with_position_actuators()}) {
    const mjcf_robot::Description robot = mjcf_robot::read_description(path);
    const mjcf_robot::ModelPtr model = mjcf_robot::load_model(robot.model);
    const mjcf_robot::DamageTargets targets = mjcf_robot::damage_targets(robot, *model);
    const auto frames = [&](const std::string& damage) {
      const mjcf_robot::Machine machine = mjcf_robot::damaged_machine(
          robot, *model, mjcf_robot::parse_damage(damage, robot, targets),
          mjcf_robot::robot_physics(robot.reality_gap));
      const std::vector<double> standing(robot.reference_controller.size(), 0.0);  // no swing
      const mjcf_robot::Outcome outcome = mjcf_robot::run_trial(machine, robot, standing, 1.0);
      const auto* trial = std::get_if<mjcf_robot::Trial>(&outcome);
      return trial ? trial->frames : std::vector<std::vector<double>>{};
    };
    const auto undamaged = frames("none"), unpowered = frames("unpower:fr_knee");
    ASSERT_FALSE(undamaged.empty() || unpowered.empty()) << path;
    EXPECT_EQ(unpowered.front(), undamaged.front()) << path;  // the pose when the trial starts
    const int knee = mj_name2id(model.get(), mjOBJ_JOINT, "fr_knee");
    const int q = model->jnt_qposadr[knee];
    EXPECT_GT(std::abs(unpowered.back()[q] - undamaged.back()[q]), 0.3) << path;
  }
}

TEST(DescribedRobot, ALostPartMayBeNamedByAJointOrAGeomOnIt) {
  const platforms::Choice q = platforms::choose("quadruped");
  const json settings = q->self_model_settings();
  const auto by_body =
      q->self_model(settings, q->parse_damage("lose:fr_shin"))->predict(q->reference_controller());
  for (const std::string other : {"lose:fr_knee", "lose:fr_foot"}) {
    const platform::Damage d = q->parse_damage(other);
    EXPECT_EQ(q->damage_from_json(d.json), d) << other;
    EXPECT_EQ(q->parse_damage(d.text), d) << other;
    const auto prediction = q->self_model(settings, d)->predict(q->reference_controller());
    ASSERT_TRUE(prediction && by_body);
    EXPECT_EQ(prediction->performance, by_body->performance) << other;
    EXPECT_EQ(prediction->descriptor, by_body->descriptor) << other;
  }
  EXPECT_EQ(q->parse_damage("lose:fr_knee").json["items"][0]["joint"], "fr_knee");
  try {
    q->parse_damage("lose:tail");
    ADD_FAILURE() << "lose:tail was accepted";
  } catch (const core::InputError& e) {
    says(e.what(), "or a joint or a geom on one");
    says(e.what(), "joints: fr_hip_roll");
  }
}

TEST_F(DescribedRobotTest, FeetMayBeNamedByBody) {
  const std::string path = edited([](json& d) {
    d["feet"] = {{{"body", "fr_shin"}}, {{"geom", "fl_foot"}}, {{"body", "rr_shin"}}, "rl_foot"};
  });
  const platforms::Choice by_body = platforms::choose(path);
  const platforms::Choice shipped = platforms::choose("quadruped");
  const auto a =
      by_body->self_model(by_body->self_model_settings())->predict(shipped->reference_controller());
  const auto b =
      shipped->self_model(shipped->self_model_settings())->predict(shipped->reference_controller());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->descriptor, b->descriptor);  // each shin body's only geom is its foot
  says(refusal(edited([](json& d) { d["feet"][0] = {{"body", "paw"}}; })), "field 'feet[0]'");
  says(refusal(edited([](json& d) { d["feet"][0] = {{"bone", "fr_shin"}}; })), "{\"body\": NAME}");
}

// A robot file without a floor, and a scene file that includes it and adds one.
TEST_F(DescribedRobotTest, TheFloorMayComeFromASceneFile) {
  const std::string floor =
      "<geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\" contype=\"0\" conaffinity=\"1\" "
      "rgba=\"0.85 0.85 0.85 1\"/>";
  const std::string path = edited([](json& d) { d["model"] = "scene.xml"; },
                                  [&](std::string xml) { return replaced(xml, floor, ""); });
  std::ofstream(root_ / "scene.xml") << "<mujoco><include file=\"quadruped.xml\"/><worldbody>"
                                     << floor << "</worldbody></mujoco>\n";
  const platforms::Choice scene = platforms::choose(path);
  const auto walked =
      scene->self_model(scene->self_model_settings())->predict(scene->reference_controller());
  ASSERT_TRUE(walked);
  EXPECT_GT(walked->performance, 0.3);
  // The robot's file alone has no floor: refused, naming the field.
  const std::string alone =
      refusal(edited([](json&) {}, [&](std::string xml) { return replaced(xml, floor, ""); }));
  says(alone, "field 'floor_geom'");
}

TEST_F(DescribedRobotTest, DescriptionErrorsNameTheFileByOneAbsolutePath) {
  edited([](json& d) { d["controller"]["levels"] = 1; });
  const fs::path here = fs::current_path();
  fs::current_path(root_);
  const std::string in_json = refusal("robot.json");
  edited([](json& d) { d["feet"][0] = "paw"; });
  const std::string in_model = refusal("./robot.json");
  fs::current_path(here);
  const std::string absolute =
      fmt::format("robot description '{}'", (root_ / "robot.json").string());
  says(in_json, absolute);
  says(in_model, absolute);
}

TEST(DescribedRobot, TheCameraStandsAwayByTheRobotsSize) {
  auto radius = [](const std::string& name) {
    const mjcf_robot::Description robot =
        mjcf_robot::read_description(kRobots / name / (name + ".json"));
    const mjcf_robot::ModelPtr model = mjcf_robot::load_model(robot.model);
    return mjcf_robot::robot_radius(
        mjcf_robot::self_model_machine(robot, *model, mjcf_robot::model_timestep(*model), 0.5));
  };
  // The quadruped's torso 0.30 x 0.16 m with its legs below; the hexapod 0.5 m across its legs.
  const double quadruped = radius("quadruped");
  EXPECT_GT(quadruped, 0.25);
  EXPECT_LT(quadruped, 0.35);
  EXPECT_GT(radius("hexapod-mjcf"), quadruped);
}

std::string printed(const std::function<void(std::FILE*)>& print) {
  std::FILE* file = std::tmpfile();
  print(file);
  std::rewind(file);
  std::string text;
  for (int c; (c = std::fgetc(file)) != EOF;) text.push_back(static_cast<char>(c));
  std::fclose(file);
  return text;
}

TEST_F(DescribedRobotTest, EvalSaysWhichWayTheGaitWentAndWhatTheTableCompares) {
  harness::PlatformEvalOptions o;
  o.platform = "quadruped";
  says(printed([&](std::FILE* out) { harness::eval_on_platform(o, out); }),
       "forward (along the platform's forward axis)");
  o.platform = edited([](json& d) { d["forward_axis"] = "-x"; });
  says(printed([&](std::FILE* out) { harness::eval_on_platform(o, out); }),
       "backward (against the platform's forward axis");
  o.platform = "quadruped";
  o.table = true;
  const std::string table = printed([&](std::FILE* out) { harness::eval_on_platform(o, out); });
  says(table, "the algorithms' self-model stays undamaged");
  says(table, "damaged model");
  o.table = false;
  o.damage = "lost-leg";
  try {
    harness::eval_on_platform(o);
    ADD_FAILURE() << "--damage on the self-model was accepted";
  } catch (const core::InputError& e) {
    says(e.what(), "--table gives the reference controller on the self-model with each damage");
  }
}

TEST_F(DescribedRobotTest, RenderWritesTheFileItIsGiven) {
  try {
    const render::OffscreenContext probe;
  } catch (const render::OffscreenUnavailable& e) {
    GTEST_SKIP() << "no offscreen OpenGL context on this machine: " << e.what();
  }
  harness::PlatformEvalOptions o;
  o.platform = "quadruped";
  const fs::path png = root_ / "x.png";
  printed([&](std::FILE* out) { harness::render_on_platform(o, png.string(), out); });
  EXPECT_TRUE(fs::is_regular_file(png));
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 1);
  EXPECT_THROW(harness::render_on_platform(o, (root_ / "x.gif").string()), core::InputError);
}

}  // namespace
}  // namespace tres

namespace tres {
namespace {

// MuJoCo Menagerie's Unitree A1 as shipped: its own files, two visual meshes stood in for, the
// floor from its scene file, feet named by body, knees driven around its standing pose.
TEST(DescribedRobot, TheUnitreeA1LoadsWithItsTwoStandInMeshes) {
  const fs::path a1 = kRobots / "unitree-a1";
  for (const char* mesh : {"trunk.obj", "calf.obj"})
    EXPECT_TRUE(read_text(a1 / "assets" / mesh).starts_with("# A stand-in for Unitree's")) << mesh;
  EXPECT_NE(read_text(a1 / "LICENSE").find("BSD 3-Clause License"), std::string::npos);
  const platforms::Choice p = platforms::choose("unitree-a1");
  EXPECT_EQ(p->parameter_count(), 24u);
  EXPECT_EQ(p->descriptor_text(), "foot contacts, 4 x 100");
  EXPECT_EQ(p->named_cases().size(), 3u);
  const auto walked = p->self_model(p->self_model_settings())->predict(p->reference_controller());
  ASSERT_TRUE(walked);
  EXPECT_GT(walked->performance, 0.1);  // forward: +0.18 m in 3 s
  const mjcf_robot::Description robot = mjcf_robot::read_description(a1 / "unitree-a1.json");
  const mjcf_robot::ModelPtr model = mjcf_robot::load_model(robot.model);
  const double radius = mjcf_robot::robot_radius(
      mjcf_robot::self_model_machine(robot, *model, mjcf_robot::model_timestep(*model), 0.5));
  EXPECT_GT(radius, 0.4);  // 0.6 m long with its legs: the camera stands back
}

TEST_F(DescribedRobotTest, AStartPoseMustBeOneOfTheModelsKeyframes) {
  says(refusal(edited([](json& d) { d["trial"]["start_pose"] = "home"; })),
       "field 'trial.start_pose': the model has no keyframe 'home'; its keyframes are: (none");
  says(refusal(edited([](json& d) { d["trial"]["start_pose"] = 3; })), "trial.start_pose");
}

// The A1 described with its start pose, and without: MuJoCo Menagerie's "home" keyframe (legs
// bent, trunk at 0.27 m) or the model's default pose (legs straight, trunk at 0.43 m). With
// its front right leg lost and every joint held still, it stands from "home" and comes down
// from the default pose hard enough to tip into the missing corner and turn over.
TEST_F(DescribedRobotTest, TheA1WithALegLostStandsFromItsStartPoseAndNotFromTheDefaultOne) {
  const auto standing_still = [&](bool start_pose) {
    json d = json::parse(read_text(kRobots / "unitree-a1" / "unitree-a1.json"));
    d["model"] = (kRobots / "unitree-a1" / "scene.xml").string();
    if (!start_pose) d["trial"].erase("start_pose");
    std::ofstream(root_ / "a1.json") << d.dump(2);
    const platforms::Choice p = platforms::choose((root_ / "a1.json").string());
    const platform::RobotSpec spec{p->parse_damage("lost-leg"), 1, p->robot_settings()};
    const std::vector<double> still(p->parameter_count(), 0.0);
    return p->simulated_robot(spec).robot->trial(still, 0);
  };
  const auto from_home = standing_still(true);
  EXPECT_TRUE(from_home.performance) << from_home.lost_reason;
  const auto from_default = standing_still(false);
  EXPECT_FALSE(from_default.performance);
  says(from_default.lost_reason, "upside down");
}

// The design target of the A1's controller (docs/bring-your-own-robot.md): undamaged, the
// reference trot walks forward with the robot's sensors tracking it, and most random
// controllers keep tracking (the description that copied the quadruped's amplitudes lost 22
// of 25 random controllers and the reference, nearly all upside down).
TEST(DescribedRobot, TheUnitreeA1WalksTrackedAndKeepsMostRandomControllersTracked) {
  const platforms::Choice p = platforms::choose("unitree-a1");
  const platform::RobotSpec spec{p->parse_damage("none"), 1, p->robot_settings()};
  const auto robot = p->simulated_robot(spec).robot;
  const auto reference = robot->trial(p->reference_controller(), 0);
  ASSERT_TRUE(reference.performance) << reference.lost_reason;
  EXPECT_GT(*reference.performance, 0.1);  // +0.20 m in 3 s
  int tracked = 0;
  const int controllers = 12;
  for (int k = 1; k <= controllers; ++k)
    tracked += robot->trial(harness::platform_controller(*p, fmt::format("random:{}", k)), k)
                   .performance.has_value();
  EXPECT_GE(tracked, 10) << "of " << controllers;  // 12 of 12 measured
}

}  // namespace
}  // namespace tres
