#pragma once
// A platform: one kind of robot as the program sees it. Everything the harness, the campaign,
// the report, rendering and the robot server need of a robot, and nothing else: its
// controller, its damage, its undamaged self-model, a simulated robot to stand in for the
// hardware and the ground truth of a trial on it (harness only), and the capabilities some
// platforms have (one-leg actions and candidate models for self-modeling, rendering).
// Platforms are chosen by name at run time (src/platforms); no code above this interface
// names a platform's own types.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "platform/published_results.hpp"
#include "self_modeling/self_modeling.hpp"

namespace tres::platform {

// A damage of the platform's robot in its canonical forms; only the platform makes one.
struct Damage {
  std::string text;             // canonical text, e.g. "lose:1+shorten:0.tibia:0.5"
  nlohmann::ordered_json json;  // the same as JSON, e.g. {"items": [...]}
  bool operator==(const Damage& other) const { return text == other.text; }
};

// A damage with a name, such as the paper's cases A-G of the hexapod.
struct NamedCase {
  std::string name;   // "C"
  std::string title;  // "Front right leg shortened by half (case C)"
  Damage damage;
  // The algorithms a campaign runs on this case by default (the paper's design); empty:
  // every algorithm.
  std::vector<std::string> campaign_algorithms;
};

// The simulated robot's settings as a run records them (config.json's "robot"): the time to
// put the robot back between trials, which every robot has, and the platform's own fields
// (sensors, physics), written and read by the platform alone.
struct RobotSettings {
  double reset_time = 0;  // [s]
  nlohmann::ordered_json fields = nlohmann::ordered_json::object();
};

// Everything that makes a simulated robot what it is: built again from this, it gives the
// same readings and the same ground truth, trial id by trial id.
struct RobotSpec {
  Damage damage;
  std::uint64_t sensor_seed = 0;
  RobotSettings settings;
};

// The body's pose on the floor, relative to where a trial started (m, m, rad).
struct Pose {
  double x = 0, y = 0, yaw = 0;
  bool operator==(const Pose&) const = default;
};

// What motion capture saw of one trial on a fresh simulated robot (harness only).
struct TrueTrial {
  std::optional<double> displacement;  // ground truth; empty when the physics diverged
  std::optional<double> estimate;      // the on-board reading of the same trial
  std::vector<Pose> trajectory;        // one pose per control step (empty when diverged)
};

// A simulated robot for a run: gait trials, and one-leg actions when the platform has them.
// Its ground truth stays inside it, out of reach of the code that holds it.
struct SimulatedRobot {
  std::unique_ptr<adaptation::Robot> robot;
  adaptation::ActionRobot* actions = nullptr;  // the same robot's, owned by `robot`; or none
};

// One-leg actions (Bongard's self-modeling): numbered actions that move one leg, read by the
// robot's accelerometer, and the candidate models that predict their readings.
class OneLegActions {
 public:
  virtual ~OneLegActions() = default;
  virtual std::size_t count() const = 0;
  virtual std::string describe() const = 0;  // "the 36 one-leg actions of the paper's Fig. 14"
  virtual std::string name(std::size_t action) const = 0;  // for progress lines
  // The action as the robot protocol sends it: the leg and its joints' targets.
  virtual int leg(std::size_t action) const = 0;
  virtual std::vector<double> joint_targets(std::size_t action) const = 0;
  // The action a protocol request names; empty when it is none of them.
  virtual std::optional<std::size_t> find(int leg, std::span<const double> targets) const = 0;
  virtual double max_action_time() const = 0;  // the simulated robot's reading deadline [s]
  // The candidate models of the robot (self_modeling::ModelFamily), owning what they need.
  virtual std::unique_ptr<self_modeling::ModelFamily> candidate_models() const = 0;
};

// The robot's MuJoCo model with a damage, as a file to open in MuJoCo's own viewer.
struct ModelFile {
  std::string extension;  // "xml" (MJCF text) or "mjb" (a compiled model, binary)
  std::string bytes;
  std::string caveat;  // what the file does not show (damage the servo loop applies), or empty
};

// Drawing trials for people to watch.
class Renderer {
 public:
  virtual ~Renderer() = default;
  // The chosen controller next to the reference controller on the same damaged robot, as
  // `directory`/render.mp4 and render.png; returns the files written.
  virtual std::vector<std::filesystem::path> render_comparison(
      const std::filesystem::path& directory, const RobotSpec& robot,
      std::span<const double> chosen) const = 0;
};

class Platform {
 public:
  virtual ~Platform() = default;
  virtual std::string name() const = 0;         // recorded in config.json, e.g. "hexapod"
  virtual std::string description() const = 0;  // one line for headers

  // The controller: parameter_count() numbers, each one of `levels` evenly spaced values in
  // [0, 1].
  virtual std::size_t parameter_count() const = 0;
  virtual int levels() const = 0;
  virtual adaptation::Parameters reference_controller() const = 0;
  // core::InputError naming what is wrong with a controller given from outside.
  virtual void check_controller(std::span<const double> parameters) const = 0;
  virtual std::string controller_text(std::span<const double> parameters) const = 0;
  virtual double trial_duration() const = 0;  // a trial's robot time, reset excluded [s]

  // Damage: text (a named case, items joined by '+', or FILE.json) or JSON; core::InputError
  // naming the problem.
  virtual Damage parse_damage(const std::string& text) const = 0;
  virtual Damage damage_from_json(const nlohmann::json& json) const = 0;
  virtual std::vector<NamedCase> named_cases() const = 0;
  // The forms parse_damage takes, for --help ("A..G, none, lose:LEG, ..., or FILE.json").
  virtual std::string damage_syntax() const = 0;
  // The single damage items a self-model update may infer, as parse_damage texts: every damage
  // the platform's vocabulary names without a number (a leg lost, a leg or joint unpowered or
  // blocked), not shortening, whose factor is continuous. Empty: none.
  virtual std::vector<std::string> candidate_damage_items() const { return {}; }

  // The undamaged self-model, its settings as config.json's "self_model" records them.
  virtual nlohmann::ordered_json self_model_settings() const = 0;  // the defaults
  // core::InputError naming `what` and the field.
  virtual nlohmann::ordered_json read_self_model_settings(const nlohmann::json& json,
                                                          const std::string& what) const = 0;
  // The undamaged self-model, or with `damage` an accurate model of a damaged robot (the
  // transferability approach learns predefined controllers in one).
  virtual std::unique_ptr<adaptation::SelfModel> self_model(
      const nlohmann::json& settings, const std::optional<Damage>& damage = std::nullopt) const = 0;
  virtual std::string descriptor_text() const = 0;  // what the behaviour descriptor is
  // How many feet, when the descriptor is a contact matrix stored foot by foot (a row of 0 or
  // 1 per control step); empty when it is something else. IT&E's duty factors need it.
  virtual std::optional<std::size_t> contact_feet() const { return std::nullopt; }

  // The simulated robot.
  virtual RobotSettings robot_settings() const = 0;  // the defaults
  virtual nlohmann::ordered_json robot_settings_json(const RobotSettings& settings) const = 0;
  virtual RobotSettings read_robot_settings(const nlohmann::json& json,
                                            const std::string& what) const = 0;
  virtual SimulatedRobot simulated_robot(const RobotSpec& spec) const = 0;
  // Ground truth of `parameters`' trial `trial_id` on a fresh robot of `spec`. Only
  // harnesses call this, never an algorithm.
  virtual TrueTrial true_trial(const RobotSpec& spec, std::span<const double> parameters,
                               std::uint64_t trial_id) const = 0;
  // The spec as a simulated robot server's hello gives it ("simulation"), and back
  // (core::InputError naming the field).
  virtual nlohmann::ordered_json spec_json(const RobotSpec& spec) const = 0;
  virtual RobotSpec spec_from_json(const nlohmann::json& json) const = 0;
  virtual std::string simulated_robot_name() const = 0;  // the server's hello

  // Optional capabilities: nullptr when the platform has none.
  virtual const OneLegActions* one_leg_actions() const { return nullptr; }
  virtual std::shared_ptr<const PublishedResults> published_results() const { return nullptr; }
  virtual const Renderer* renderer() const { return nullptr; }
  // The self-model with `damage` as a MuJoCo file; empty when the platform is not MuJoCo's.
  virtual std::optional<ModelFile> mujoco_model(const Damage& /*damage*/) const {
    return std::nullopt;
  }
};

}  // namespace tres::platform
