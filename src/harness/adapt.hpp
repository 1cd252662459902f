#pragma once
// `tres adapt`: an adaptation algorithm (T-Resilience or one of the paper's compared
// algorithms, see adapt_algorithms.hpp and harness/algorithms/) on a platform's damaged robot
// (src/platform), as a library function so tests can drive it. The harness owns the run directory
// (config.json, trials.jsonl, result.json, and each algorithm's own files;
// docs/run-directory.md) and the ground truth; the algorithm sees only an adaptation::Robot (and
// a self-model).
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "harness/algorithm_settings.hpp"
#include "harness/robots.hpp"
#include "harness/run_format.hpp"
#include "platform/platform.hpp"
#include "platforms/platforms.hpp"

namespace tres::harness {

inline constexpr const char* kAlgorithm = "t-resilience";  // the default --algorithm
// The run directory's layout: 2 records the platform; 1 (before platforms) is the hexapod's.
inline constexpr int kRunFormat = 2;
// The most robot trials a run may plan: at about a second of robot time and 0.1 s of
// computing each, more than a day of robot time; the journal stays under 1 GiB.
inline constexpr std::size_t kMaxTrials = 100000;
// The longest --reset-time: an hour between trials; the longest --robot-timeout: a day.
inline constexpr double kMaxResetTime = 3600;
inline constexpr double kMaxRobotTimeout = 86400;

// The presets, which size an algorithm's computing, never its robot budget: "paper" is the
// paper's set-up, "quick" a run of about a minute on two cores. Each algorithm that has
// presets says what they are (--preset); check_preset throws core::InputError for any other
// name.
inline constexpr const char* kPresetNames = "paper | quick";
void check_preset(const std::string& preset);

// The paper's two budgets (Table 5): "tests" (about 25 robot trials) and "time" (about the
// running time of T-Resilience). Default "tests". check_budget throws core::InputError for any
// other name.
inline constexpr const char* kBudgetNames = "tests | time";
inline constexpr const char* kDefaultBudget = "tests";
void check_budget(const std::string& budget);

// An option that belongs to some algorithms, declared by each in its adapter
// (harness/algorithms/): the command line, the refusal of foreign options, the resume
// refusals and the campaign's overrides are all derived from these declarations.
struct AlgorithmOption {
  const char* flag;       // "--population"
  const char* help;       // for --help, after the owners' names
  bool text = false;      // a text (a file, a name); otherwise a whole number
  long long minimum = 1;  // a whole number's smallest accepted value
  // Its largest: what a run can do in a sensible time and memory (stated in --help). Declared
  // next to the minimum, so that every whole-number option states both.
  long long maximum = 0;
  bool campaign = false;  // tres campaign may set it for all runs of its algorithms
};
using OptionValue = std::variant<long long, std::string>;

// What the command line asked. Unset fields come from the preset (new run) or from the run
// directory (--resume, which accepts only `threads` besides itself).
struct AdaptOptions {
  std::optional<std::string> platform;   // default platforms::kDefaultPlatform
  std::optional<std::string> algorithm;  // default kAlgorithm
  std::optional<std::string> budget;     // default kDefaultBudget
  std::optional<std::string> damage;
  std::optional<std::uint64_t> seed;
  std::map<std::string, OptionValue> algorithm_options;  // the AlgorithmOptions given, by flag
  std::optional<double> reset_time;
  std::optional<std::string> out;
  std::optional<std::string> resume;
  long long threads = 0;  // oneTBB worker cap; 0: all cores
  // A remote robot (tcp://HOST:PORT) instead of the built-in one; token and timeout are not
  // stored in config.json, so they may be given again with --resume.
  std::optional<std::string> robot, robot_token;
  std::optional<double> robot_timeout;
  // The caller's own robot instead of the built-in one (not with `robot`); given again with
  // --resume of a run that had one.
  std::optional<OwnRobot> own_robot;
  bool render = false;  // afterwards, draw the result next to the reference gait (render.*)

  void set(const std::string& flag, OptionValue value) { algorithm_options[flag] = value; }
  // An algorithm option's value, empty when not given; std::bad_variant_access when it was given
  // with the other type (a programming error: a flag is declared with one type).
  std::optional<long long> integer(const std::string& flag) const;
  std::optional<std::string> text(const std::string& flag) const;
};

// Everything that fixes a run's outcome; config.json holds it.
struct AdaptConfig {
  platforms::Choice platform;  // the platform (config.json: its name, and its description file)
  std::string algorithm = kAlgorithm;
  std::string budget = kDefaultBudget;
  std::string damage_given;  // as the user wrote it
  platform::Damage damage;
  std::uint64_t seed = 1;                    // the algorithm's seed
  std::uint64_t sensor_seed = 0;             // the robot's sensor noise, derived from seed
  platform::RobotSettings robot;             // the simulated robot's (the platform's)
  std::optional<std::string> robot_address;  // tcp://HOST:PORT; empty: the built-in robot
  std::string robot_session;                 // the run's key in the remote robot's record
  std::optional<std::string> own_robot;      // the caller's in-process robot's name (OwnRobot)
  AlgorithmSettings settings;  // the algorithm's own, of its adapter's type (harness/algorithms)
};

// The sensor-noise seed of a run's simulated robot, derived from the run's seed: the built-in
// robot and `tres robot-server --seed N` both use it, so they give the same readings.
std::uint64_t sensor_seed_for(std::uint64_t run_seed);
// The platform of a run, and its simulated robot (damage, sensor seed and settings of `config`).
const platform::Platform& platform_of(const AdaptConfig& config);
platform::RobotSpec robot_spec(const AdaptConfig& config);

// Ground truth (the harness's motion capture) of trial `trial_id` of `parameters` on a fresh
// simulated robot of `config`: what that trial really did (ODE is deterministic). Empty when
// the physics diverged. Only harnesses call this, never an algorithm.
std::optional<double> true_displacement(const AdaptConfig& config,
                                        const adaptation::Parameters& parameters,
                                        std::uint64_t trial_id);

// The run's robot (harness/robots.hpp) for `config`: the built-in simulated one, the remote
// robot of config.robot_address, or `own` (required when config.own_robot names one).
RunRobot make_robot(const AdaptConfig& config, const std::filesystem::path& dir,
                    const RobotLinkOptions& link, const std::optional<OwnRobot>& own = {});

// A new run's configuration; throws core::InputError naming the bad option.
AdaptConfig new_run_config(const AdaptOptions& options);
std::size_t planned_trials(const AdaptConfig& config);          // the run's exact robot trial count
nlohmann::ordered_json config_json(const AdaptConfig& config);  // config.json's content
// Throws core::InputError naming `what` (the file) and the missing or bad field.
AdaptConfig config_from_json(const nlohmann::json& json, const std::string& what);

struct AdaptHooks {
  // Wraps the robot on which the journal runs new trials (journaled trials never reach it):
  // tests use it to stop a run after k trials, as a crash would.
  std::function<std::unique_ptr<adaptation::Robot>(adaptation::Robot&)> decorate_robot;
  // The same for the robot's one-leg actions (actions.jsonl).
  std::function<std::unique_ptr<adaptation::ActionRobot>(adaptation::ActionRobot&)>
      decorate_action_robot;
  std::FILE* progress = stdout;  // where progress and the summary go; nullptr: nowhere
};

struct AdaptOutcome {
  std::filesystem::path directory;
  nlohmann::json result;                   // as written to result.json
  std::size_t replayed = 0, recorded = 0;  // trials answered by the journal, run on the robot
  std::size_t actions_replayed = 0, actions_recorded = 0;  // the same for one-leg actions
};

// A new run, or the run in options.resume continued. Throws core::InputError for bad options
// or a run directory that cannot be resumed (left as it was), std::runtime_error when the run
// stops (its message says how to resume).
AdaptOutcome run_adapt(const AdaptOptions& options, const AdaptHooks& hooks = {});

}  // namespace tres::harness
