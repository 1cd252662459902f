// Running a run of tres adapt: its robot, its session (the algorithm, then ground truth and the
// run's files), its header and summary, and `tres adapt` itself (run_adapt).
#include "harness/adapt.hpp"

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "adaptation/robot.hpp"
#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"
#include "core/thread_cap.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/adapt_detail.hpp"
#include "harness/progress.hpp"
#include "harness/robots.hpp"
#include "harness/run_directory.hpp"
#include "harness/run_format.hpp"
#include "harness/version.hpp"
#include "platform/platform.hpp"
#include "protocol/messages.hpp"

namespace tres::harness {
namespace fs = std::filesystem;
using detail::config_text;
using detail::ground_truth;
using detail::GroundTruth;
using detail::read_run_directory;
using detail::record_of;
using detail::score_best_so_far;
using detail::score_candidates;
using nlohmann::json;
using nlohmann::ordered_json;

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

namespace {

// ---------------------------------------------------------------------------------------
// The run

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