// Robots described by files (src/mjcf_robot): the shipped descriptions load, bad descriptions and
// bad damage names are refused naming the field, the paper's hexapod as a description gives the
// built-in self-model's answers bit for bit, and a quick adaptation of the quadruped completes
// and resumes to the same result.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <regex>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "harness/adapt.hpp"
#include "harness/platform_tools.hpp"
#include "hexapod/body_plan.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "platforms/platforms.hpp"

namespace tres {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kRobots = fs::path(TRES_SOURCE_DIR) / "robots";

std::string read_text(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

json read_json(const fs::path& path) {
  return json::parse(read_text(path));
}

class MjcfRobotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        fmt::format("tres-mjcf-{}-{}",
                    ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
    fs::copy_file(kRobots / "quadruped" / "quadruped.xml", root_ / "quadruped.xml");
  }
  void TearDown() override { fs::remove_all(root_); }

  // The shipped quadruped's description changed by `edit`, written next to a copy of its model.
  std::string edited(const std::function<void(json&)>& edit, const std::string& model = "") {
    json d = read_json(kRobots / "quadruped" / "quadruped.json");
    edit(d);
    const fs::path path = root_ / "robot.json";
    std::ofstream(path) << d.dump(2);
    std::ofstream(root_ / "quadruped.xml")
        << (model.empty() ? read_text(kRobots / "quadruped" / "quadruped.xml") : model);
    return path.string();
  }
  // The message of the refusal of `path`; a failure when it loads.
  static std::string refusal(const std::string& path) {
    try {
      platforms::choose(path);
    } catch (const core::InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " was accepted";
    return "";
  }

  fs::path root_;
};

TEST(MjcfRobot, ShippedDescriptionsLoadByName) {
  const platforms::Choice quadruped = platforms::choose("quadruped");
  EXPECT_EQ(quadruped->name(), "quadruped");
  EXPECT_EQ(quadruped->parameter_count(), 24u);  // 12 oscillators
  EXPECT_EQ(quadruped->descriptor_text(), "foot contacts, 4 x 100");
  ASSERT_TRUE(quadruped.file);
  EXPECT_EQ(quadruped.file->path, (kRobots / "quadruped" / "quadruped.json").string());
  EXPECT_EQ(quadruped->named_cases().size(), 4u);
  EXPECT_EQ(quadruped->one_leg_actions(), nullptr);

  const platforms::Choice hexapod = platforms::choose("hexapod-mjcf");
  EXPECT_EQ(hexapod->parameter_count(), 24u);
  EXPECT_EQ(hexapod->descriptor_text(), "foot contacts, 6 x 100");
  EXPECT_EQ(hexapod->reference_controller(), hexapod::hexapod_platform().reference_controller());
  // By path too, and the built-in name is still the built-in platform.
  EXPECT_EQ(platforms::choose((kRobots / "quadruped" / "quadruped.json").string())->name(),
            "quadruped");
  EXPECT_FALSE(platforms::choose("hexapod").file);
}

TEST_F(MjcfRobotTest, BadDescriptionsAreRefusedNamingTheField) {
  auto says = [](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(part), std::string::npos) << message << "\nshould say: " << part;
  };
  const std::string missing_model = refusal(edited([](json& d) { d["model"] = "nowhere.xml"; }));
  says(missing_model, "field 'model'");
  says(missing_model, "nowhere.xml");
  const std::string unknown_foot = refusal(edited([](json& d) { d["feet"][2] = "paw"; }));
  says(unknown_foot, "field 'feet[2]'");
  says(unknown_foot, "rl_foot");  // the geoms the model has
  const std::string no_free_joint = refusal(edited([](json& d) { d["root_body"] = "fr_hip"; }));
  says(no_free_joint, "field 'root_body'");
  says(no_free_joint, "free joint");
  const std::string unknown_joint = refusal(
      edited([](json& d) { d["controller"]["oscillators"][0]["drives"][0]["joint"] = "elbow"; }));
  says(unknown_joint, "controller.oscillators[0].drives[0].joint");
  says(unknown_joint, "fr_knee");
  const std::string drives_nothing =
      refusal(edited([](json& d) { d["controller"]["oscillators"][3]["drives"] = json::array(); }));
  says(drives_nothing, "controller.oscillators[3].drives");
  says(drives_nothing, "drives nothing");
  // The model without the motor of one knee: that joint has no servo.
  std::string model = read_text(kRobots / "quadruped" / "quadruped.xml");
  const std::string motor = "<motor name=\"fr_knee\" joint=\"fr_knee\"/>";
  ASSERT_NE(model.find(motor), std::string::npos);
  model.erase(model.find(motor), motor.size());
  const std::string no_servo = refusal(edited([](json&) {}, model));
  says(no_servo, "joint 'fr_knee' has no servo");
  says(no_servo, "controller.oscillators[1].drives[0].joint");
  const std::string bad_sign = refusal(
      edited([](json& d) { d["controller"]["oscillators"][1]["drives"][1]["sign"] = 0.5; }));
  says(bad_sign, "controller.oscillators[1].drives[1].sign");
  const std::string bad_reference =
      refusal(edited([](json& d) { d["reference_controller"].erase(0); }));
  says(bad_reference, "field 'reference_controller'");
  says(bad_reference, "24 numbers");
  const std::string bad_step =
      refusal(edited([](json& d) { d["reality_gap"]["timestep"] = 0.007; }));
  says(bad_step, "reality_gap.timestep");
  const std::string missing = refusal(edited([](json& d) { d.erase("servo"); }));
  says(missing, "field 'servo.type' is missing");
  const std::string bad_case =
      refusal(edited([](json& d) { d["damage_cases"][0]["damage"] = "lose:tail"; }));
  says(bad_case, "damage case 'lost-leg'");
  says(bad_case, "fr_thigh");
  const std::string taken_name = refusal(edited([](json& d) { d["name"] = "hexapod"; }));
  says(taken_name, "built-in platform");
}

TEST_F(MjcfRobotTest, MalformedTrackingConditionsAreRefusedEachNamingTheField) {
  auto refused = [&](const json& lost_when, const std::string& field, const std::string& part) {
    const std::string message =
        refusal(edited([&](json& d) { d["trial"]["sensors"]["lost_when"] = lost_when; }));
    EXPECT_NE(message.find("trial.sensors.lost_when" + field), std::string::npos) << message;
    EXPECT_NE(message.find(part), std::string::npos) << message << "\nshould say: " << part;
  };
  refused(0.52, "'", "an object of the conditions");
  refused({{"tilt_above", 0}}, ".tilt_above", "radians in (0, pi)");
  refused({{"tilt_above", 3.5}}, ".tilt_above", "radians in (0, pi)");
  refused({{"tilt_above", "30 degrees"}}, ".tilt_above", "radians in (0, pi)");
  refused({{"upside_down", 1}}, ".upside_down", "true or false");
  refused({{"turn_rate_above", -2}}, ".turn_rate_above", "radians per second > 0");
  refused({{"floor_contact", "torso"}}, ".floor_contact", "a list of the parts");
  refused({{"floor_contact", {{{"limb", "torso"}}}}}, ".floor_contact[0]", "{\"body\": NAME}");
  refused({{"floor_contact", {"torso", "belly"}}}, ".floor_contact[1]", "rl_foot");     // its geoms
  refused({{"floor_contact", {{{"body", "tail"}}}}}, ".floor_contact[0]", "fr_thigh");  // bodies
  refused({{"floor_contact", {"floor"}}}, ".floor_contact[0]", "is not on the robot");
  refused({{"shaking", 5}}, ".shaking", "is no tracking condition");
  const std::string missing =
      refusal(edited([](json& d) { d["trial"]["sensors"].erase("lost_when"); }));
  EXPECT_NE(missing.find("field 'trial.sensors.lost_when' is missing"), std::string::npos)
      << missing;
  const std::string old_field =
      refusal(edited([](json& d) { d["trial"]["sensors"]["lost_tilt"] = 0.52; }));
  EXPECT_NE(old_field.find("'trial.sensors.lost_tilt'"), std::string::npos) << old_field;
  EXPECT_NE(old_field.find("lost_when"), std::string::npos) << old_field;
}

// The on-board reading of one trial on the robot a description's tracking conditions make.
adaptation::Measurement reading_of(const std::string& description, const std::string& damage,
                                   const platform::RobotSettings* settings = nullptr) {
  const platforms::Choice p = platforms::choose(description);
  const platform::RobotSpec spec{p->parse_damage(damage), 1,
                                 settings ? *settings : p->robot_settings()};
  return p->simulated_robot(spec).robot->trial(p->reference_controller(), 0);
}

// The inertial sensor reads where the body leaned, when the odometry is lost too: on three
// legs the quadruped's front right corner goes down (up in its axes points back and left),
// its front left corner when that leg is lost instead; four legs keep it nearly level.
TEST_F(MjcfRobotTest, TheMeanAttitudeSaysWhichCornerTheBodyLeanedInto) {
  const adaptation::Measurement front_right = reading_of("quadruped", "lose:fr_hip");
  const adaptation::Measurement front_left = reading_of("quadruped", "lose:fl_hip");
  const adaptation::Measurement undamaged = reading_of("quadruped", "none");
  ASSERT_TRUE(front_right.attitude && front_left.attitude && undamaged.attitude);
  EXPECT_FALSE(front_right.performance) << "lost trials report their attitude too";
  EXPECT_LT(front_right.attitude->forward, -0.1);
  EXPECT_GT(front_right.attitude->left, 0.1);
  EXPECT_LT(front_left.attitude->left, -0.1);
  EXPECT_GT(undamaged.attitude->up, 0.95);
}

TEST_F(MjcfRobotTest, TrackingIsLostByTheConditionsTheDescriptionGives) {
  auto with = [&](const json& lost_when, const std::string& model = "") {
    return edited([&](json& d) { d["trial"]["sensors"]["lost_when"] = lost_when; }, model);
  };
  // On three legs the reference trot drags the torso: lost when the torso's floor contact
  // loses tracking, named by body or by geom, and not when no contact does.
  const auto by_body = reading_of(with({{"floor_contact", {{{"body", "torso"}}}}}), "lost-leg");
  EXPECT_EQ(by_body.lost_reason, "tracking lost: body 'torso' touched the floor");
  const auto by_geom = reading_of(with({{"floor_contact", {"fr_hip", "torso"}}}), "lost-leg");
  EXPECT_EQ(by_geom.lost_reason, "tracking lost: geom 'torso' touched the floor");
  const auto no_contact = reading_of(with(json::object()), "lost-leg");
  EXPECT_TRUE(no_contact.performance) << no_contact.lost_reason;
  // Tilt and shaking, with thresholds any walking body passes.
  const auto tilted = reading_of(with({{"tilt_above", 0.001}}), "none");
  EXPECT_TRUE(tilted.lost_reason.starts_with("tracking lost: the body tilted"))
      << tilted.lost_reason;
  const auto shaken = reading_of(with({{"turn_rate_above", 0.001}}), "none");
  EXPECT_TRUE(shaken.lost_reason.starts_with("tracking lost: the body shook"))
      << shaken.lost_reason;
  // A robot that starts upside down (its torso turned half a turn about x).
  std::string model = read_text(kRobots / "quadruped" / "quadruped.xml");
  const std::string torso = "<body name=\"torso\" pos=\"0 0 0.2\">";
  ASSERT_NE(model.find(torso), std::string::npos);
  model.replace(model.find(torso), torso.size(),
                "<body name=\"torso\" pos=\"0 0 0.2\" quat=\"0 1 0 0\">");
  const auto flipped = reading_of(with({{"upside_down", true}}, model), "none");
  EXPECT_TRUE(flipped.lost_reason.starts_with("tracking lost: the body turned upside down"))
      << flipped.lost_reason;
  EXPECT_TRUE(reading_of(with({{"upside_down", false}}, model), "none").performance);
}

// A config.json written before the tracking conditions were described ("lost_tilt") means what
// it meant then: the tilt, and the root body's floor contact.
TEST(MjcfRobot, AnOldConfigsSensorsMeanTheOldTrackingConditions) {
  const platforms::Choice q = platforms::choose("quadruped");
  const json old_robot = {
      {"engine", "mujoco"},
      {"reset_time", 10.0},
      {"sensors", {{"noise_sd", 0.02}, {"relative_noise_sd", 0.05}, {"lost_tilt", 0.52}}},
      {"physics", q->robot_settings().fields["physics"]}};
  const platform::RobotSettings old = q->read_robot_settings(old_robot, "config.json");
  EXPECT_EQ(json(old.fields["sensors"]["lost_when"]),
            json({{"tilt_above", 0.52},
                  {"upside_down", false},
                  {"floor_contact", {{{"body", "torso"}}}}}));
  EXPECT_EQ(reading_of("quadruped", "lost-leg", &old).lost_reason,
            "tracking lost: body 'torso' touched the floor");
  // What a run records now reads back as itself.
  const platform::RobotSettings now = q->robot_settings();
  EXPECT_EQ(q->read_robot_settings(json(q->robot_settings_json(now)), "config.json").fields,
            now.fields);
}

TEST(MjcfRobot, BadDamageNamesAreRefusedWithTheNamesThatAre) {
  const platforms::Choice q = platforms::choose("quadruped");
  auto refused = [&](const std::string& damage, const std::string& part) {
    try {
      q->parse_damage(damage);
      ADD_FAILURE() << damage << " was accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused("lose:tail", "fr_hip, fr_thigh, fr_shin");
  refused("lose:torso", "bodies below the root");  // the root itself cannot be lost
  refused("shorten:torso:0.5", "fr_thigh, fr_foot");
  refused("shorten:fr_foot:1.5", "0.05 <= FACTOR < 1");
  refused("shorten:fr_foot:half", "not a decimal number");
  refused("unpower:fr_elbow", "fr_hip_pitch, fr_knee, fr_hip_roll");
  refused("block:fr_knee+unpower:fr_knee", "damaged twice");
  refused("fly:fr_knee", "allowed: a damage case");
  // Accepted: names, cases, '+', and the canonical forms read back.
  const platform::Damage d = q->parse_damage("lost-leg+unpower:fl_knee+shorten:rl_foot:0.5");
  EXPECT_EQ(d.text, "lose:fr_hip+unpower:fl_knee+shorten:rl_foot:0.5");
  EXPECT_EQ(q->damage_from_json(d.json), d);
  EXPECT_EQ(q->parse_damage(d.text), d);
  EXPECT_EQ(q->parse_damage("none").text, "none");
}

// The paper's hexapod as a description of the MJCF `tres model` writes: the same self-model
// answers, bit for bit, as the built-in platform's with the built-in's own settings.
TEST(MjcfRobot, HexapodDescriptionGivesTheBuiltInSelfModelBitForBit) {
  const hexapod::MujocoSettings defaults;
  const std::string expected =
      hexapod::hexapod_mjcf(hexapod::plan_body(hexapod::paper_hexapod(), {}), defaults);
  ASSERT_EQ(read_text(kRobots / "hexapod-mjcf" / "hexapod.xml"), expected)
      << "robots/hexapod-mjcf/hexapod.xml is not what the built-in hexapod is now: regenerate it "
         "with `build/tres model --out robots/hexapod-mjcf/hexapod.xml`";
  const platform::Platform& built_in = hexapod::hexapod_platform();
  const platforms::Choice file = platforms::choose("hexapod-mjcf");
  // The built-in's settings, whatever they are, drive both. The file platform records the
  // time step and the servo gain, the MJCF's own; the rest (the armature) is in the MJCF,
  // checked above to be what the built-in writes with its defaults.
  const json settings = built_in.self_model_settings();
  const json recorded = file->self_model_settings();
  for (const auto& [field, value] : recorded.items()) EXPECT_EQ(value, settings.at(field)) << field;
  const auto a = built_in.self_model(settings);
  const auto b = file->self_model(settings);
  std::vector<adaptation::Parameters> controllers = {built_in.reference_controller()};
  for (std::uint64_t seed = 0; seed < 12; ++seed)
    controllers.push_back(harness::random_parameters(24, 5, core::derive_seed(99, seed)));
  for (const adaptation::Parameters& p : controllers) {
    const auto pa = a->predict(p), pb = b->predict(p);
    ASSERT_EQ(pa.has_value(), pb.has_value());
    if (!pa) continue;
    EXPECT_EQ(pa->performance, pb->performance);  // bit-identical: the same servo model
    EXPECT_EQ(pa->descriptor, pb->descriptor);
  }
}

// Damaged hexapods: the built-in builds the damaged robot anew, the file platform edits the
// compiled model. Servo conditions (B, G) and a shortened tibia (C: the geom moved, its body
// given the mass properties MuJoCo's compiler computes for the shorter capsule) give the same
// bits. A lost leg (D, E, F) is massless and out of contact rather than gone: its joints'
// integration leaves rounding differences (measured: below 1e-12 m), the contacts are the same.
TEST(MjcfRobot, HexapodDescriptionDamagesTheRobotAsTheBuiltInDoes) {
  const platform::Platform& built_in = hexapod::hexapod_platform();
  const platforms::Choice file = platforms::choose("hexapod-mjcf");
  const json settings = built_in.self_model_settings();
  std::vector<adaptation::Parameters> controllers = {built_in.reference_controller()};
  for (std::uint64_t seed = 0; seed < 4; ++seed)
    controllers.push_back(harness::random_parameters(24, 5, core::derive_seed(7, seed)));
  for (const std::string name : {"B", "C", "D", "E", "F", "G"}) {
    const auto a = built_in.self_model(settings, built_in.parse_damage(name));
    const auto b = file->self_model(settings, file->parse_damage(name));
    const bool lost_leg = name == "D" || name == "E" || name == "F";
    for (const adaptation::Parameters& p : controllers) {
      const auto pa = a->predict(p), pb = b->predict(p);
      ASSERT_EQ(pa.has_value(), pb.has_value()) << name;
      if (!pa) continue;
      if (lost_leg)
        EXPECT_NEAR(pa->performance, pb->performance, 1e-9) << name;
      else
        EXPECT_EQ(pa->performance, pb->performance) << name;
      EXPECT_EQ(pa->descriptor, pb->descriptor) << name;
    }
  }
}

TEST(MjcfRobot, QuadrupedReferenceTrotWalksAndDamageHurtsIt) {
  const platforms::Choice q = platforms::choose("quadruped");
  const json settings = q->self_model_settings();
  const auto undamaged = q->self_model(settings)->predict(q->reference_controller());
  ASSERT_TRUE(undamaged);
  EXPECT_GT(undamaged->performance, 0.3);  // m in 3 s
  for (const platform::NamedCase& c : q->named_cases()) {
    const auto damaged = q->self_model(settings, c.damage)->predict(q->reference_controller());
    ASSERT_TRUE(damaged) << c.name;
    EXPECT_LT(damaged->performance, 0.8 * undamaged->performance) << c.name;
  }
}

class QuadrupedAdaptTest : public MjcfRobotTest {
 protected:
  harness::AdaptOptions tiny(const std::string& name) const {
    harness::AdaptOptions o;
    o.platform = "quadruped";
    o.damage = "lost-leg";
    o.set("--population", 8);
    o.set("--generations", 16);
    o.set("--transfer-every", 8);
    o.out = (root_ / name).string();
    return o;
  }
  static harness::AdaptHooks quiet() {
    harness::AdaptHooks hooks;
    hooks.progress = nullptr;
    return hooks;
  }
};

json without_timing(json result) {
  for (const char* field : {"compute_time_s", "wall_time_s", "finished"}) result.erase(field);
  return result;
}

TEST_F(QuadrupedAdaptTest, QuickAdaptationCompletesAndResumesToTheSameResult) {
  const harness::AdaptOutcome full = harness::run_adapt(tiny("full"), quiet());
  EXPECT_EQ(full.result["trials"], 3);  // ceil(16 / 8) + 1
  const json config = read_json(full.directory / "config.json");
  EXPECT_EQ(config["platform"], "quadruped");
  EXPECT_EQ(config["platform_file"]["path"], (kRobots / "quadruped" / "quadruped.json").string());
  EXPECT_EQ(config["damage"], "lose:fr_hip");
  EXPECT_TRUE(full.result["true_displacement"].is_number());

  // The same run stopped after its first trial (the journal cut to one line), resumed.
  harness::AdaptOptions second = tiny("stopped");
  harness::run_adapt(second, quiet());
  const fs::path dir = root_ / "stopped";
  const std::string journal = read_text(dir / "trials.jsonl");
  std::ofstream(dir / "trials.jsonl") << journal.substr(0, journal.find('\n') + 1);
  fs::remove(dir / "result.json");
  harness::AdaptOptions resume;
  resume.resume = dir.string();
  const harness::AdaptOutcome resumed = harness::run_adapt(resume, quiet());
  EXPECT_EQ(resumed.replayed, 1u);
  EXPECT_EQ(resumed.recorded, 2u);
  EXPECT_EQ(without_timing(resumed.result), without_timing(full.result));
}

TEST_F(QuadrupedAdaptTest, AResumeIsRefusedWhenTheDescriptionChanged) {
  const std::string path = edited([](json&) {});
  harness::AdaptOptions o = tiny("run");
  o.platform = path;
  harness::run_adapt(o, quiet());
  fs::remove(root_ / "run" / "result.json");
  edited([](json& d) { d["trial"]["settle_time"] = 0.4; });
  harness::AdaptOptions resume;
  resume.resume = (root_ / "run").string();
  try {
    harness::run_adapt(resume, quiet());
    ADD_FAILURE() << "resumed a run whose description changed";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("changed since the run began"), std::string::npos)
        << e.what();
  }
}

// The fingerprint a resume checks is of the compiled model: a change in a file the MJCF includes
// changes it, a comment does not.
TEST_F(MjcfRobotTest, TheFingerprintSeesIncludedFilesAndNotComments) {
  const std::string quadruped = read_text(kRobots / "quadruped" / "quadruped.xml");
  const std::string path = edited([](json& d) { d["model"] = "wrapper.xml"; });
  std::ofstream(root_ / "wrapper.xml") << "<mujoco><include file=\"quadruped.xml\"/></mujoco>\n";
  const auto fingerprint = [&] { return platforms::choose(path).file->fingerprint; };
  const std::string original = fingerprint();
  std::ofstream(root_ / "quadruped.xml") << quadruped << "<!-- a comment -->\n";
  EXPECT_EQ(fingerprint(), original);
  const std::string heavier_hip = std::regex_replace(
      quadruped, std::regex(R"(name="fr_hip" type="sphere" size="0.018" mass="0.04")"),
      R"(name="fr_hip" type="sphere" size="0.018" mass="0.05")");
  ASSERT_NE(heavier_hip, quadruped);
  std::ofstream(root_ / "quadruped.xml") << heavier_hip;
  EXPECT_NE(fingerprint(), original);
}

TEST(MjcfRobot, SelfModelingIsRefusedForADescribedRobot) {
  harness::AdaptOptions o;
  o.platform = "quadruped";
  o.algorithm = "self-modeling";
  o.damage = "lost-leg";
  try {
    harness::run_adapt(o);
    ADD_FAILURE() << "self-modeling ran on the quadruped";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one-leg actions"), std::string::npos) << e.what();
  }
}

// tres model: the hexapod's MJCF is the one the built-in self-model compiles; a described robot's
// is its damaged self-model compiled (MJB), which MuJoCo loads back with the damage in it.
TEST(MjcfRobot, TheModelFileIsTheDamagedSelfModel) {
  const platform::Platform& built_in = hexapod::hexapod_platform();
  const auto hexapod_file = built_in.mujoco_model(built_in.parse_damage("none"));
  ASSERT_TRUE(hexapod_file);
  EXPECT_EQ(hexapod_file->extension, "xml");
  EXPECT_EQ(hexapod_file->bytes,
            hexapod::hexapod_mjcf(hexapod::plan_body(hexapod::paper_hexapod(), {}), {}));
  EXPECT_EQ(hexapod_file->caveat, "");
  EXPECT_NE(built_in.mujoco_model(built_in.parse_damage("block:1"))->caveat, "");

  const platforms::Choice q = platforms::choose("quadruped");
  const auto file = q->mujoco_model(q->parse_damage("lost-leg+shorten:rl_foot:0.5"));
  ASSERT_TRUE(file);
  EXPECT_EQ(file->extension, "mjb");
  EXPECT_EQ(file->caveat, "");
  const fs::path path = fs::temp_directory_path() / fmt::format("tres-model-{}.mjb", ::getpid());
  std::ofstream(path, std::ios::binary) << file->bytes;
  mjModel* m = mj_loadModel(path.string().c_str(), nullptr);
  fs::remove(path);
  ASSERT_NE(m, nullptr);
  const auto geom = [&](const char* name) { return mj_name2id(m, mjOBJ_GEOM, name); };
  EXPECT_EQ(m->geom_contype[geom("fr_foot")] | m->geom_conaffinity[geom("fr_foot")], 0);
  EXPECT_NE(m->geom_contype[geom("fl_foot")] | m->geom_conaffinity[geom("fl_foot")], 0);
  EXPECT_NEAR(m->geom_size[3 * geom("rl_foot") + 1], 0.5 * m->geom_size[3 * geom("rr_foot") + 1],
              1e-12);  // capsule half-lengths; the rear shins are alike undamaged
  mj_deleteModel(m);
  EXPECT_NE(q->mujoco_model(q->parse_damage("unpowered-knee"))->caveat, "");
}

}  // namespace
}  // namespace tres
