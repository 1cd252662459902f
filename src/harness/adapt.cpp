#include "harness/adapt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <stdexcept>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "adaptation/journal.hpp"
#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"
#include "core/thread_cap.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/progress.hpp"
#include "harness/robots.hpp"
#include "harness/run_directory.hpp"
#include "harness/version.hpp"
#include "platforms/platforms.hpp"
#include "protocol/connection.hpp"
#include "protocol/messages.hpp"

namespace tres::harness {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------
// Presets, budgets and options

void check_preset(const std::string& preset) {
  if (preset != "paper" && preset != "quick")
    throw core::InputError(
        fmt::format("--preset '{}' is not a preset: use one of {}", preset, kPresetNames));
}

void check_budget(const std::string& budget) {
  if (budget != "tests" && budget != "time")
    throw core::InputError(
        fmt::format("--budget '{}' is not a budget: use one of {}", budget, kBudgetNames));
}

namespace {

// Stream names under the run's seed: the sensor noise must not share the algorithm's.
constexpr std::uint64_t kSensorStream = 0x5e5507;

}  // namespace

std::optional<long long> AdaptOptions::integer(const std::string& flag) const {
  const auto found = algorithm_options.find(flag);
  if (found == algorithm_options.end()) return std::nullopt;
  return std::get<long long>(found->second);
}

std::optional<std::string> AdaptOptions::text(const std::string& flag) const {
  const auto found = algorithm_options.find(flag);
  if (found == algorithm_options.end()) return std::nullopt;
  return std::get<std::string>(found->second);
}

std::uint64_t sensor_seed_for(std::uint64_t run_seed) {
  return core::derive_seed(run_seed, kSensorStream);
}

const platform::Platform& platform_of(const AdaptConfig& config) {
  return *config.platform;
}

platform::RobotSpec robot_spec(const AdaptConfig& config) {
  return {config.damage, config.sensor_seed, config.robot};
}

AdaptConfig new_run_config(const AdaptOptions& o) {
  AdaptConfig config;
  config.platform = platforms::choose(o.platform.value_or(platforms::kDefaultPlatform));
  const platform::Platform& platform = *config.platform;
  config.robot = platform.robot_settings();
  config.algorithm = o.algorithm.value_or(kAlgorithm);
  const Algorithm& algorithm = find_algorithm(config.algorithm);
  check_algorithm_options(o, config.algorithm);
  if (!o.damage)
    throw core::InputError(
        "--damage is required for a new run (e.g. --damage C), or continue one with --resume DIR");
  config.damage_given = *o.damage;
  try {
    config.damage = platform.parse_damage(*o.damage);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("--damage '{}': {}", *o.damage, e.what()));
  }
  config.seed = o.seed.value_or(1);
  config.sensor_seed = sensor_seed_for(config.seed);
  config.budget = o.budget.value_or(kDefaultBudget);
  check_budget(config.budget);
  if (o.reset_time) {
    if (!std::isfinite(*o.reset_time) || *o.reset_time < 0 || *o.reset_time > kMaxResetTime)
      throw core::InputError(
          fmt::format("--reset-time must be a number of seconds from 0 to {} "
                      "(got {})",
                      kMaxResetTime, *o.reset_time));
    config.robot.reset_time = *o.reset_time;
  }
  if (o.robot) {
    if (o.reset_time)
      throw core::InputError(
          "--reset-time cannot be given with --robot: a remote robot reports its own trial "
          "durations (tres robot-server has --reset-time)");
    config.robot_address = protocol::parse_address(*o.robot).text();
    config.robot_session = new_robot_session();
  }
  if (o.own_robot) {
    if (o.robot)
      throw core::InputError(
          "a run has one robot: give either a remote robot (--robot) or your own, not both");
    if (o.reset_time)
      throw core::InputError(
          "--reset-time cannot be given with your own robot: it reports its own trial durations");
    config.own_robot = o.own_robot->name;
  }
  config.settings = algorithm.configure(o, config);
  if (const std::size_t trials = planned_trials(config); trials > kMaxTrials)
    throw core::InputError(fmt::format(
        "this run would make {} robot trials; at most {} are allowed: give smaller sizes", trials,
        kMaxTrials));
  return config;
}

std::size_t planned_trials(const AdaptConfig& config) {
  return find_algorithm(config.algorithm).planned_trials(config);
}

ordered_json config_json(const AdaptConfig& c) {
  const Algorithm& algorithm = find_algorithm(c.algorithm);
  ordered_json j;
  j["format"] = kRunFormat;
  j["platform"] = c.platform->name();
  if (c.platform.file)
    j["platform_file"] = {{"path", c.platform.file->path},
                          {"fingerprint", c.platform.file->fingerprint}};
  j["algorithm"] = c.algorithm;
  j["tres_version"] = kVersion;
  j["damage"] = c.damage.text;
  j["damage_json"] = c.damage.json;
  j["damage_given"] = c.damage_given;
  j["seed"] = c.seed;
  j["sensor_seed"] = c.sensor_seed;
  j["budget"] = c.budget;
  const ordered_json head = algorithm.adapter.config_head(c),
                     tail = algorithm.adapter.config_tail(c);
  for (const auto& [key, value] : head.items()) j[key] = value;
  j["planned_trials"] = algorithm.planned_trials(c);
  j["robot"] = platform_of(c).robot_settings_json(c.robot);
  if (c.robot_address)
    j["remote_robot"] = {{"address", *c.robot_address}, {"session", c.robot_session}};
  if (c.own_robot) j["own_robot"] = {{"name", *c.own_robot}};
  for (const auto& [key, value] : tail.items()) j[key] = value;
  return j;
}

namespace {

std::string config_text(const AdaptConfig& c) {
  return config_json(c).dump(2) + "\n";
}

}  // namespace

AdaptConfig config_from_json(const json& j, const std::string& what) {
  const core::FieldReader r(j, what);
  if (!j.is_object()) throw core::InputError(fmt::format("{} is not a JSON object", what));
  AdaptConfig c;
  c.algorithm = r.get<std::string>("algorithm");
  const Algorithm* algorithm = nullptr;
  try {
    algorithm = &find_algorithm(c.algorithm);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{} is a run of '{}': tres adapt cannot resume it ({})",
                                       what, c.algorithm, e.what()));
  }
  const int format = r.get<int>("format");
  if (format != kRunFormat && format != 1)
    throw core::InputError(
        fmt::format("{} has format {}; this tres ({}) reads run directories of formats 1 to {}",
                    what, format, kVersion, kRunFormat));
  // Format 1 was written before platforms, by the hexapod's program.
  std::optional<platforms::DescriptionFile> file;
  if (j.contains("platform_file"))
    file = platforms::DescriptionFile{r.get<std::string>("platform_file.path"),
                                      r.get<std::string>("platform_file.fingerprint")};
  try {
    c.platform = platforms::reopen(
        format == 1 ? std::string(platforms::kDefaultPlatform) : r.get<std::string>("platform"),
        file);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: {}", what, e.what()));
  }
  const platform::Platform& platform = *c.platform;
  c.damage_given = r.get<std::string>("damage_given");
  try {
    c.damage = platform.damage_from_json(r.get<json>("damage_json"));
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: field 'damage_json': {}", what, e.what()));
  }
  if (c.damage.text != r.get<std::string>("damage"))
    throw core::InputError(fmt::format("{}: fields 'damage' and 'damage_json' disagree", what));
  c.seed = r.get<std::uint64_t>("seed");
  c.sensor_seed = r.get<std::uint64_t>("sensor_seed");
  // Runs written before --budget existed were T-Resilience runs, whose budget is "tests".
  c.budget = j.contains("budget") ? r.get<std::string>("budget") : std::string(kDefaultBudget);
  try {
    check_budget(c.budget);
    c.settings = algorithm->read_config(r, c);
  } catch (const core::InputError& e) {
    if (std::string(e.what()).starts_with(what)) throw;
    throw core::InputError(fmt::format("{}: {}", what, e.what()));
  }
  c.robot = platform.read_robot_settings(r.get<json>("robot"), what);
  if (j.contains("remote_robot")) {
    c.robot_address = r.get<std::string>("remote_robot.address");
    c.robot_session = r.get<std::string>("remote_robot.session");
  }
  if (j.contains("own_robot")) c.own_robot = r.get<std::string>("own_robot.name");
  return c;
}

// ---------------------------------------------------------------------------------------
// The robot

namespace {

// The caller's robot, shared with the caller.
class BorrowedRobot final : public adaptation::Robot {
 public:
  explicit BorrowedRobot(std::shared_ptr<adaptation::Robot> robot) : robot_(std::move(robot)) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    return robot_->trial(parameters, trial_id);
  }

 private:
  std::shared_ptr<adaptation::Robot> robot_;
};

}  // namespace

RunRobot make_robot(const AdaptConfig& config, const fs::path& dir, const RobotLinkOptions& link,
                    const std::optional<OwnRobot>& own) {
  if (config.own_robot) {
    if (!own)
      throw core::InputError(fmt::format(
          "{} ran on its caller's own robot '{}': continue it from a program that gives that "
          "robot again (in Python: tres.adapt(resume=DIR, robot=...))",
          dir.string(), *config.own_robot));
    RunRobot run;
    run.robot = std::make_unique<BorrowedRobot>(own->robot);
    run.description = fmt::format("your own robot '{}' (in-process)", *config.own_robot);
    return run;
  }
  if (own)
    throw core::InputError(
        fmt::format("{} ran on {}: it cannot continue on another robot (start a new run for yours)",
                    dir.string(),
                    config.robot_address ? "the robot at " + *config.robot_address
                                         : std::string("the built-in simulated robot")));
  return make_robot(platform_of(config),
                    {robot_spec(config), config.robot_address, config.robot_session}, dir, link);
}

std::optional<double> true_displacement(const AdaptConfig& config,
                                        const adaptation::Parameters& parameters,
                                        std::uint64_t trial_id) {
  return platform_of(config).true_trial(robot_spec(config), parameters, trial_id).displacement;
}

namespace {

AdaptConfig read_run_directory(const fs::path& dir) {
  if (core::path_kind(dir, "--resume") != core::PathKind::directory)
    throw core::InputError(fmt::format("--resume '{}': there is no such directory", dir.string()));
  const fs::path config = dir / kConfigFile;
  if (core::path_kind(config, "--resume") == core::PathKind::missing)
    throw core::InputError(
        fmt::format("--resume '{}' is not a tres adapt run directory: it has no {}", dir.string(),
                    kConfigFile));
  if (core::path_kind(dir / kResultFile, "--resume") != core::PathKind::missing)
    throw core::InputError(
        fmt::format("--resume '{}': this run is finished ({} exists); start a new run instead",
                    dir.string(), kResultFile));
  AdaptConfig read =
      config_from_json(core::read_json_file(config.string(), "run configuration"), config.string());
  if (const std::size_t trials = planned_trials(read); trials > kMaxTrials)
    throw core::InputError(
        fmt::format("--resume '{}': its {} plans {} robot trials; at most {} "
                    "are allowed",
                    dir.string(), kConfigFile, trials, kMaxTrials));
  return read;
}

// ---------------------------------------------------------------------------------------
// The run

struct GroundTruth {
  bool known = false;  // false for a robot the harness cannot simulate
  platform::TrueTrial chosen, reference;
  std::optional<std::vector<BestSoFar>> best_so_far;
};

// ground_truth.json's content (the report's Fig. 9), after the run.
TrueTrialRecord record_of(const platform::TrueTrial& trial) {
  TrueTrialRecord record{trial.displacement, std::nullopt};
  if (trial.displacement) record.trajectory = trial.trajectory;
  return record;
}

// Only the harness reads ground truth, after the algorithm has finished. The chosen controller
// runs again on a fresh robot with the same damage, sensor seed and trial id: the simulated
// physics is deterministic (a world per trial), so this is exactly what its trial did, and its
// reading equals the journaled one. The reference controller runs on another fresh robot.
GroundTruth ground_truth(const platform::Platform& platform,
                         const std::optional<platform::RobotSpec>& robot,
                         const adaptation::Parameters& chosen, std::uint64_t chosen_trial) {
  GroundTruth truth;
  if (!robot) return truth;
  truth.known = true;
  tbb::parallel_invoke(
      [&] { truth.chosen = platform.true_trial(*robot, chosen, chosen_trial); },
      [&] { truth.reference = platform.true_trial(*robot, platform.reference_controller(), 0); });
  return truth;
}

// Predefined controllers (the report's Fig. 11): the ground truth of every candidate the
// algorithm tried, not only of the chosen one, and on the robot they were learned for when the
// file says which. Each runs again on a fresh robot with its own trial id, exactly as its trial
// did; the algorithm has finished and never sees these.
void score_candidates(const platform::Platform& platform,
                      const std::optional<platform::RobotSpec>& robot,
                      const std::string& learned_on,
                      std::optional<std::vector<Candidate>>& candidates) {
  if (!robot || !candidates) return;
  platform::RobotSpec learned_for = *robot;
  if (!learned_on.empty()) learned_for.damage = platform.parse_damage(learned_on);
  tbb::parallel_for(std::size_t{0}, candidates->size(), [&](std::size_t i) {
    Candidate& c = (*candidates)[i];
    c.scored = true;
    c.true_displacement = platform.true_trial(*robot, c.controller, c.trial_id).displacement;
    c.scored_where_learned = !learned_on.empty();
    if (c.scored_where_learned)
      c.learned_true_displacement =
          platform.true_trial(learned_for, c.controller, c.trial_id).displacement;
  });
}

// Every algorithm: the ground truth of each controller that became the best measured, trial
// by trial, from the journal (the algorithm has finished and never sees these). Each runs again
// on a fresh robot with its own trial id, exactly as its trial did.
std::optional<std::vector<BestSoFar>> score_best_so_far(
    const platform::Platform& platform, const std::optional<platform::RobotSpec>& robot,
    const std::vector<adaptation::JournalEntry>& trials) {
  if (!robot) return std::nullopt;
  std::vector<BestSoFar> records;
  std::vector<const adaptation::Parameters*> controllers;
  for (const adaptation::JournalEntry& t : trials) {
    const std::optional<double>& measured = t.measurement.performance;
    if (!measured || (!records.empty() && *measured <= records.back().measured_displacement))
      continue;
    records.push_back({t.trial_id, *measured, std::nullopt});
    controllers.push_back(&t.parameters);
  }
  tbb::parallel_for(std::size_t{0}, records.size(), [&](std::size_t i) {
    records[i].true_displacement =
        platform.true_trial(*robot, *controllers[i], records[i].trial_id).displacement;
  });
  return records;
}

void print_header(std::FILE* out, const AdaptConfig& config, const fs::path& dir, bool resuming,
                  std::size_t journaled, const adaptation::JournaledActionRobot* actions) {
  if (!out) return;
  const Algorithm& algorithm = find_algorithm(config.algorithm);
  fmt::print(out, "tres adapt: {}, damage {} ({}), seed {}{}\n", algorithm.title,
             config.damage.text, config.damage_given, config.seed, algorithm.header(config));
  fmt::print(out, "  run directory {}\n", dir.string());
  if (resuming && actions)
    fmt::print(out,
               "  resuming: {} trials and {} one-leg actions of the journals are replayed, the "
               "robot runs the rest\n",
               journaled, actions->opened_with());
  else if (resuming)
    fmt::print(out, "  resuming: {} trials of the journal are replayed, the robot runs the rest\n",
               journaled);
  std::fflush(out);
}

RunResult run_result(const AdaptConfig& config, const AlgorithmOutcome& outcome,
                     const GroundTruth& truth, double compute_seconds, double wall_seconds) {
  RunResult r;
  r.algorithm = config.algorithm;
  r.damage = config.damage.text;
  r.seed = config.seed;
  r.budget = config.budget;
  r.settings = outcome.settings;
  r.trials = outcome.trials;
  r.planned_trials = planned_trials(config);
  r.robot_time_s = outcome.robot_time;
  r.controller = outcome.best;
  r.best_trial = outcome.best_trial;
  r.about_best = outcome.about_best;
  r.measured_displacement = outcome.best_measured;
  r.true_displacement = truth.chosen.displacement;
  r.reference_true_displacement = truth.reference.displacement;
  r.final_choice = outcome.final_choice;
  r.candidates = outcome.candidates;
  r.best_so_far = truth.best_so_far;
  r.prior_compute_time_s = outcome.prior_compute_time;
  r.details = outcome.details;
  r.tres_version = kVersion;
  r.compute_time_s = compute_seconds;
  r.wall_time_s = wall_seconds;
  r.finished = core::utc_timestamp();
  return r;
}

void print_summary(std::FILE* out, const platform::Platform& platform,
                   const AlgorithmOutcome& result, const GroundTruth& truth, std::size_t replayed,
                   double compute_seconds, const fs::path& dir) {
  if (!out) return;
  fmt::print(out, "\nchosen controller  {}  (trial {} of {}: {})\n",
             platform.controller_text(result.best), result.best_trial, result.trials,
             short_form(result.best, platform.levels()));
  fmt::print(out, "  estimate         {}  (on-board)\n", metres(result.best_measured));
  const std::string unknown = "unknown (real robot)";
  fmt::print(out, "  ground truth     {}\n",
             truth.known ? metres(truth.chosen.displacement) : unknown);
  fmt::print(out, "reference gait on the damaged robot: {}\n",
             truth.known ? metres(truth.reference.displacement) + " (ground truth)" : unknown);
  fmt::print(
      out, "trials {} ({} from the journal), robot time {:.0f} s ({}), compute time {:.1f} s\n",
      result.trials, replayed, result.robot_time, clock_text(result.robot_time), compute_seconds);
  fmt::print(out, "run directory {}\n", dir.string());
  std::fflush(out);
}

// Throws core::InputError when the journal holds more entries than the run asked for: it
// belongs to another run.
template <class Journal>
void confirm_journal(const Journal& journal, const char* what) {
  if (journal.replayed() < journal.opened_with())
    throw core::InputError(fmt::format(
        "{} holds {} {} but this run asked for only {}: the journal belongs to another run",
        journal.path().string(), journal.opened_with(), what,
        journal.replayed() + journal.recorded()));
}

// The robot's one-leg actions, journaled, for an algorithm that asks for them.
struct JournaledActions {
  std::unique_ptr<adaptation::ActionRobot> decorated;
  std::unique_ptr<adaptation::JournaledActionRobot> journal;  // nullptr: not asked for
};
JournaledActions journaled_actions(const Algorithm& algorithm, TimedRobot& robot,
                                   const fs::path& dir, const std::string& tie,
                                   const AdaptHooks& hooks) {
  JournaledActions actions;
  if (!algorithm.one_leg_actions) return actions;
  adaptation::ActionRobot* timed = robot.timed_actions();
  if (hooks.decorate_action_robot) actions.decorated = hooks.decorate_action_robot(*timed);
  actions.journal = std::make_unique<adaptation::JournaledActionRobot>(
      actions.decorated ? *actions.decorated : *timed, dir / kActionsFile, tie);
  return actions;
}

// `journal_tie`: what the journals are tied to (adaptation::JournalChain), the run's
// configuration as config.json holds it, canonicalized.
AdaptOutcome execute(const fs::path& dir, const AdaptConfig& config, const std::string& journal_tie,
                     bool resuming, const RobotLinkOptions& link,
                     const std::optional<OwnRobot>& own, const AdaptHooks& hooks) {
  const auto session_start = std::chrono::steady_clock::now();
  std::FILE* out = hooks.progress;
  const Algorithm& algorithm = find_algorithm(config.algorithm);
  const std::size_t planned = algorithm.planned_trials(config);

  // The algorithm gets only the robot's measurements; ground truth is scored after the run.
  const platform::Platform& platform = platform_of(config);
  const RunRobot robot = make_robot(config, dir, link, own);
  if (algorithm.one_leg_actions && !robot.actions)
    throw core::InputError(fmt::format(
        "--algorithm {} needs one-leg actions, which {} does not do (its hello does not declare "
        "'{}'); nothing was run. Continue the run with: tres adapt --resume {} once it does",
        algorithm.name, robot.description, protocol::kOneLegAction, dir.string()));
  TimedRobot timed(*robot.robot, robot.actions);
  std::unique_ptr<adaptation::Robot> decorated;
  if (hooks.decorate_robot) decorated = hooks.decorate_robot(timed);
  adaptation::JournaledRobot journal(decorated ? *decorated : timed, dir / kTrialsFile,
                                     journal_tie);
  const auto actions = journaled_actions(algorithm, timed, dir, journal_tie, hooks);

  print_header(out, config, dir, resuming, journal.opened_with(), actions.journal.get());
  if (out) fmt::print(out, "  robot: {}\n", robot.description);

  const auto algorithm_start = std::chrono::steady_clock::now();
  RunContext context{config, platform, dir, journal, actions.journal.get(), out};
  AlgorithmOutcome result;
  try {
    result = algorithm.run(context);
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    const std::size_t done =
        journal.entries().size() + (actions.journal ? actions.journal->entries().size() : 0);
    throw std::runtime_error(fmt::format(
        "{}\nthe run stopped after {} of {} trials; they are in {}{}. Continue it with: tres "
        "adapt --resume {}",
        e.what(), done, planned, (dir / kTrialsFile).string(),
        actions.journal ? " and " + (dir / kActionsFile).string() : "", dir.string()));
  }
  const double algorithm_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - algorithm_start).count();
  confirm_journal(journal, "trials");
  if (actions.journal) confirm_journal(*actions.journal, "one-leg actions");

  GroundTruth truth = ground_truth(platform, robot.truth, result.best, result.best_trial);
  truth.best_so_far = score_best_so_far(platform, robot.truth, journal.entries());
  score_candidates(platform, robot.truth, result.candidates_learned_on, result.candidates);
  if (truth.known && truth.chosen.estimate != result.best_measured)
    fmt::print(stderr,
               "tres: warning: running trial {} again gave the estimate {} instead of the "
               "journaled {}: the robot is not what this run's journal was recorded on\n",
               result.best_trial, metres(truth.chosen.estimate), metres(result.best_measured));

  for (const auto& [name, text] : result.files) write_atomically(dir / name, text);
  if (truth.known)
    write_atomically(
        dir / kGroundTruthFile,
        ground_truth_json({record_of(truth.chosen), record_of(truth.reference)}).dump(1) + "\n");

  const double compute_seconds = algorithm_seconds - result.robot_wait.value_or(timed.seconds());
  const ordered_json r = result_json(run_result(
      config, result, truth, compute_seconds,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count()));
  write_atomically(dir / kResultFile, r.dump(2) + "\n");

  const std::size_t replayed =
      journal.replayed() + (actions.journal ? actions.journal->replayed() : 0);
  print_summary(out, platform, result, truth, replayed, compute_seconds, dir);
  AdaptOutcome outcome{dir, json::parse(r.dump()), journal.replayed(), journal.recorded()};
  if (actions.journal) {
    outcome.actions_replayed = actions.journal->replayed();
    outcome.actions_recorded = actions.journal->recorded();
  }
  return outcome;
}

// `tres adapt --render`: the chosen controller next to the reference controller on the same
// damaged robot, drawn by the platform.
void render_result(const AdaptOutcome& outcome, const AdaptConfig& config, std::FILE* progress) {
  const platform::Renderer* renderer = platform_of(config).renderer();
  const auto parameters = outcome.result.at("controller").get<adaptation::Parameters>();
  try {
    const auto files =
        renderer->render_comparison(outcome.directory, robot_spec(config), parameters);
    if (progress)
      for (const auto& file : files) fmt::print(progress, "drawn: {}\n", file.string());
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("the run is finished ({}), but drawing it failed: {}",
                                         (outcome.directory / kResultFile).string(), e.what()));
  }
}

}  // namespace

AdaptOutcome run_adapt(const AdaptOptions& o, const AdaptHooks& hooks) {
  const core::ThreadCap threads_cap(o.threads);  // before anything is written
  if (o.robot_timeout && !(*o.robot_timeout > 0 && *o.robot_timeout <= kMaxRobotTimeout))
    throw core::InputError(
        fmt::format("--robot-timeout must be a number of seconds > 0 and at most {} (got {})",
                    kMaxRobotTimeout, *o.robot_timeout));
  AdaptConfig config;
  fs::path dir;
  std::string journal_tie;  // config.json's content, canonicalized: its JSON, compact, sorted
  const bool resuming = o.resume.has_value();
  if (resuming) {
    std::vector<std::string> given;
    if (o.platform) given.push_back("--platform");
    if (o.algorithm) given.push_back("--algorithm");
    if (o.budget) given.push_back("--budget");
    if (o.damage) given.push_back("--damage");
    if (o.seed) given.push_back("--seed");
    for (const auto& [flag, value] : o.algorithm_options) given.push_back(flag);
    if (o.reset_time) given.push_back("--reset-time");
    if (o.out) given.push_back("--out");
    if (o.robot) given.push_back("--robot");
    if (!given.empty())
      throw core::InputError(fmt::format(
          "--resume takes the run's configuration from {}/{}: {} cannot be given with it",
          *o.resume, kConfigFile, fmt::join(given, ", ")));
    dir = *o.resume;
    config = read_run_directory(dir);
    const json written = core::read_json_file((dir / kConfigFile).string(), "run configuration");
    journal_tie = written.dump();
    if (written.value("tres_version", std::string()) != kVersion && hooks.progress)
      fmt::print(stderr, "tres: warning: this run was started by tres {}, this is tres {}\n",
                 written.value("tres_version", std::string("?")), kVersion);
  } else {
    config = new_run_config(o);
    dir = create_run_directory(
        o.out, fmt::format("{}-{}{}-{}", file_name_part(config.damage_given),
                           config.algorithm == kAlgorithm ? "" : config.algorithm + "-",
                           config.seed, core::timestamp("%Y%m%d-%H%M%S", false)));
    const std::string text = config_text(config);
    journal_tie = json::parse(text).dump();
    write_atomically(dir / kConfigFile, text);
  }
  if (o.render && !platform_of(config).renderer())
    throw core::InputError(fmt::format("--render: the {} platform draws no trials; run without it",
                                       config.platform->name()));
  AdaptOutcome outcome;
  try {
    outcome = execute(dir, config, journal_tie, resuming, {o.robot_token, o.robot_timeout},
                      o.own_robot, hooks);
  } catch (const std::bad_alloc&) {
    throw core::InputError(fmt::format(
        "not enough memory for this run of {} robot trials (at most {} are allowed, and smaller "
        "sizes need less): start a new run with smaller sizes (tres adapt --help states each "
        "one's maximum); the trials done are in {}",
        planned_trials(config), kMaxTrials, dir.string()));
  }
  if (o.render) render_result(outcome, config, hooks.progress);
  return outcome;
}

}  // namespace tres::harness