// tres adapt as a library: trial budget, determinism across threads, resume after a crash,
// refusal of foreign or corrupt run directories, option errors, and the ground-truth boundary.
#include "harness/adapt.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/algorithms/t_resilience.hpp"
#include "hexapod/platform/bindings.hpp"
#include "resilience/t_resilience.hpp"

namespace tres::harness {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------------------------------
// Compile time: the algorithm's robot offers no ground truth.

template <class T>
concept HandsOutTruth = requires(T t) {
  t.ground_truth();
}
|| requires(T t) {
  t.log();
}
|| requires(T t) {
  t.truth();
}
|| requires(T t) {
  t.rollout();
}
|| requires(T t) {
  t.outcome();
}
|| requires(T t) {
  t.robot();
}
|| requires(T t) {
  t.last();
};
template <class T>
concept HoldsTruth = requires(T t) {
  t.x_displacement;
}
|| requires(T t) {
  t.trajectory;
}
|| requires(T t) {
  t.outcome;
}
|| requires(T t) {
  t.contacts;
}
|| requires(T t) {
  t.max_tilt;
};

static_assert(!HandsOutTruth<adaptation::Robot>);
static_assert(!HandsOutTruth<hexapod::HexapodRobot>);
static_assert(!HoldsTruth<adaptation::Measurement>);
// A hexapod::HexapodRobot's one method answers a Measurement, never a Rollout or a GroundTruth ...
static_assert(std::is_same_v<decltype(std::declval<hexapod::HexapodRobot&>().trial(
                                 std::declval<std::span<const double>>(), 0)),
                             adaptation::Measurement>);
static_assert(!std::is_convertible_v<adaptation::Measurement, hexapod::GroundTruth>);
static_assert(!std::is_convertible_v<adaptation::Measurement, hexapod::Rollout>);
// ... and it is made from the robot alone: a GroundTruthLog cannot be handed to it.
static_assert(std::is_constructible_v<hexapod::HexapodRobot, hexapod::SimulatedRobot&>);
static_assert(!std::is_constructible_v<hexapod::HexapodRobot, hexapod::GroundTruthLog&>);
static_assert(!std::is_constructible_v<hexapod::HexapodRobot, hexapod::SimulatedRobot&,
                                       hexapod::GroundTruthLog&>);
// The algorithm takes the generic robot, so it cannot ask for more than a Measurement.
static_assert(
    std::is_same_v<decltype(&resilience::run),
                   resilience::Result (*)(const resilience::Params&, const adaptation::SelfModel&,
                                          adaptation::Robot&, regression::Regressor&, std::uint64_t,
                                          resilience::Observer*)>);

// ---------------------------------------------------------------------------------------
// Helpers

std::string read_text(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::vector<std::string> lines(const fs::path& path) {
  std::vector<std::string> result;
  std::istringstream text(read_text(path));
  for (std::string line; std::getline(text, line);) result.push_back(line);
  return result;
}

json read_json(const fs::path& path) {
  return json::parse(read_text(path));
}

json without_timing(json result) {
  for (const char* field : kTimingFields) {
    EXPECT_TRUE(result.contains(field)) << field;
    result.erase(field);
  }
  return result;
}

// The journal without its recording times.
std::vector<json> journal_without_time(const fs::path& dir) {
  std::vector<json> result;
  for (const std::string& line : lines(dir / "trials.jsonl")) {
    json entry = json::parse(line);
    entry.erase("time");
    entry.erase("chain");  // of the line's time too
    result.push_back(entry);
  }
  return result;
}

// generations.csv without its last column (elapsed_s).
std::vector<std::string> generations_without_time(const fs::path& dir) {
  std::vector<std::string> result;
  for (const std::string& line : lines(dir / "generations.csv"))
    result.push_back(line.substr(0, line.rfind(',')));
  return result;
}

// Every file of a directory and its bytes (nothing when there is no directory).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    files[entry.path().filename().string()] = read_text(entry.path());
  return files;
}

// Stops the run after `limit` new trials, as a crash would; counts the trials that reach it.
class CrashingRobot final : public adaptation::Robot {
 public:
  CrashingRobot(adaptation::Robot& inner, std::size_t limit, std::size_t* calls)
      : inner_(&inner), limit_(limit), calls_(calls) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    if (*calls_ >= limit_) throw std::runtime_error("simulated crash");
    ++*calls_;
    return inner_->trial(parameters, trial_id);
  }

 private:
  adaptation::Robot* inner_;
  std::size_t limit_;
  std::size_t* calls_;
};

AdaptHooks crash_after(std::size_t limit, std::size_t* calls) {
  AdaptHooks hooks;
  hooks.progress = nullptr;
  hooks.decorate_robot = [=](adaptation::Robot& inner) {
    return std::make_unique<CrashingRobot>(inner, limit, calls);
  };
  return hooks;
}

AdaptHooks quiet() {
  AdaptHooks hooks;
  hooks.progress = nullptr;
  return hooks;
}

class AdaptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        fmt::format("tres-adapt-{}-{}",
                    ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // population 8, 12 generations, a trial every 4: 3 + 1 trials, a few seconds.
  AdaptOptions tiny(const std::string& name, std::uint64_t seed = 1) const {
    AdaptOptions o;
    o.damage = "C";
    o.seed = seed;
    o.set("--population", 8);
    o.set("--generations", 12);
    o.set("--transfer-every", 4);
    o.out = (root_ / name).string();
    return o;
  }
  static AdaptOptions resume(const fs::path& dir) {
    AdaptOptions o;
    o.resume = dir.string();
    return o;
  }
  // A run stopped by a crash after `trials` trials.
  fs::path stopped_run(const std::string& name, std::size_t trials, std::uint64_t seed = 1) {
    std::size_t calls = 0;
    EXPECT_THROW(run_adapt(tiny(name, seed), crash_after(trials, &calls)), std::runtime_error);
    EXPECT_EQ(calls, trials);
    return root_ / name;
  }

  fs::path root_;
};

constexpr std::size_t kTinyTrials = 4;

// ---------------------------------------------------------------------------------------

TEST(AdaptPresets, TrialBudgetIsThePapers) {
  EXPECT_EQ(resilience::planned_trials(resilience::Params{}), 26u);
  const resilience::Params paper = preset_params("paper");
  EXPECT_EQ(paper.population, 100u);
  EXPECT_EQ(paper.generations, 1000u);
  EXPECT_EQ(paper.transfer_every, 40u);
  EXPECT_EQ(resilience::planned_trials(preset_params("quick")), 26u);
  EXPECT_THROW(preset_params("fast"), core::InputError);
}

TEST_F(AdaptTest, TrialBudgetIsExactAndEveryFileIsWritten) {
  const AdaptOutcome outcome = run_adapt(tiny("run"), quiet());
  const fs::path dir = outcome.directory;
  const json result = read_json(dir / "result.json");
  EXPECT_EQ(result, outcome.result);
  EXPECT_EQ(lines(dir / "trials.jsonl").size(), kTinyTrials);
  EXPECT_EQ(lines(dir / "transfers.jsonl").size(), kTinyTrials);
  EXPECT_EQ(result["trials"], kTinyTrials);
  EXPECT_EQ(result["planned_trials"], kTinyTrials);
  EXPECT_EQ(outcome.recorded, kTinyTrials);
  EXPECT_EQ(outcome.replayed, 0u);

  const json config = read_json(dir / "config.json");
  EXPECT_EQ(config["algorithm"], "t-resilience");
  EXPECT_EQ(config["format"], kRunFormat);
  EXPECT_EQ(config["damage"], "shorten:0.tibia:0.5");
  EXPECT_EQ(config["params"]["population"], 8);
  EXPECT_EQ(t_resilience_settings(config_from_json(config, "config.json")).params.generations, 12u);

  for (const char* field :
       {"algorithm", "damage", "seed", "trials", "robot_time_s", "compute_time_s", "controller",
        "measured_displacement", "true_displacement", "reference_true_displacement", "evaluations",
        "cache_hits", "best_trial"})
    EXPECT_TRUE(result.contains(field)) << field;
  EXPECT_EQ(result["controller"].size(), 24u);
  EXPECT_DOUBLE_EQ(result["robot_time_s"].get<double>(), kTinyTrials * 13.0);
  EXPECT_NEAR(result["reference_true_displacement"].get<double>(), 0.112, 0.005);  // Table 2

  // The result is the best measured trial, as journaled.
  const std::size_t best = result["best_trial"];
  ASSERT_GE(best, 1u);
  ASSERT_LE(best, kTinyTrials);
  const json trial = json::parse(lines(dir / "trials.jsonl")[best - 1]);
  EXPECT_EQ(trial["parameters"], result["controller"]);
  EXPECT_EQ(trial["performance"], result["measured_displacement"]);
  if (result["measured_displacement"].is_number()) {
    EXPECT_NEAR(result["true_displacement"].get<double>(),
                result["measured_displacement"].get<double>(), 0.1);
  }

  const std::vector<std::string> generations = lines(dir / "generations.csv");
  ASSERT_EQ(generations.size(), 13u);
  EXPECT_EQ(generations[0],
            "generation,trials,best_self_performance,best_predicted_discrepancy,evaluations,"
            "cache_hits,elapsed_s");
  const json pareto = read_json(dir / "pareto.json");
  ASSERT_TRUE(pareto.is_array());
  ASSERT_FALSE(pareto.empty());
  EXPECT_EQ(pareto[0]["controller"].size(), 24u);
  EXPECT_FALSE(fs::exists(dir / "result.json.tmp"));

  // A finished run cannot be resumed, and is left as it is.
  const auto before = snapshot(dir);
  try {
    run_adapt(resume(dir), quiet());
    FAIL() << "a finished run was resumed";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("this run is finished"), std::string::npos) << e.what();
  }
  EXPECT_EQ(snapshot(dir), before);
}

TEST_F(AdaptTest, SameSeedSameResultWithOneAndTwoThreads) {
  AdaptOptions one = tiny("one"), two = tiny("two");
  one.threads = 1;
  two.threads = 2;
  const AdaptOutcome a = run_adapt(one, quiet());
  const AdaptOutcome b = run_adapt(two, quiet());
  EXPECT_EQ(without_timing(a.result), without_timing(b.result));
  EXPECT_EQ(journal_without_time(a.directory), journal_without_time(b.directory));
  EXPECT_EQ(read_text(a.directory / "transfers.jsonl"), read_text(b.directory / "transfers.jsonl"));
  EXPECT_EQ(read_text(a.directory / "pareto.json"), read_text(b.directory / "pareto.json"));
  EXPECT_EQ(generations_without_time(a.directory), generations_without_time(b.directory));
}

TEST_F(AdaptTest, ResumeAfterACrashGivesTheUninterruptedResult) {
  const AdaptOutcome uninterrupted = run_adapt(tiny("uninterrupted"), quiet());

  const fs::path dir = stopped_run("stopped", 2);
  EXPECT_FALSE(fs::exists(dir / "result.json"));
  const std::vector<std::string> journal_before = lines(dir / "trials.jsonl");
  ASSERT_EQ(journal_before.size(), 2u);

  // Only the two missing trials reach the robot; the journal answers the others.
  std::size_t calls = 0;
  const AdaptOutcome resumed = run_adapt(resume(dir), crash_after(100, &calls));
  EXPECT_EQ(calls, kTinyTrials - 2);
  EXPECT_EQ(resumed.replayed, 2u);
  EXPECT_EQ(resumed.recorded, kTinyTrials - 2);

  EXPECT_EQ(without_timing(resumed.result), without_timing(uninterrupted.result));
  EXPECT_EQ(without_timing(read_json(dir / "result.json")),
            without_timing(read_json(uninterrupted.directory / "result.json")));
  const std::vector<std::string> journal_after = lines(dir / "trials.jsonl");
  ASSERT_EQ(journal_after.size(), kTinyTrials);
  EXPECT_EQ(journal_after[0], journal_before[0]);  // journaled lines are never rewritten
  EXPECT_EQ(journal_after[1], journal_before[1]);
  EXPECT_EQ(journal_without_time(dir), journal_without_time(uninterrupted.directory));
  EXPECT_EQ(read_text(dir / "transfers.jsonl"),
            read_text(uninterrupted.directory / "transfers.jsonl"));
  EXPECT_EQ(read_text(dir / "pareto.json"), read_text(uninterrupted.directory / "pareto.json"));
  EXPECT_EQ(generations_without_time(dir), generations_without_time(uninterrupted.directory));
}

// Overlapping trials (--overlap on): a run stopped by a crash resumes to the result of one that
// was not, and config.json says the run overlapped.
TEST_F(AdaptTest, AnOverlappingRunResumesToTheUninterruptedResult) {
  auto overlapping = [&](const std::string& name) {
    AdaptOptions o = tiny(name);
    o.set("--overlap", std::string("on"));
    return o;
  };
  const AdaptOutcome uninterrupted = run_adapt(overlapping("uninterrupted"), quiet());
  std::size_t calls = 0;
  EXPECT_THROW(run_adapt(overlapping("stopped"), crash_after(2, &calls)), std::runtime_error);
  const fs::path dir = root_ / "stopped";
  ASSERT_EQ(lines(dir / "trials.jsonl").size(), 2u);
  calls = 0;
  const AdaptOutcome resumed = run_adapt(resume(dir), crash_after(100, &calls));
  EXPECT_EQ(calls, kTinyTrials - 2);
  EXPECT_EQ(without_timing(resumed.result), without_timing(uninterrupted.result));
  EXPECT_EQ(journal_without_time(dir), journal_without_time(uninterrupted.directory));
  EXPECT_EQ(read_text(dir / "transfers.jsonl"),
            read_text(uninterrupted.directory / "transfers.jsonl"));
  EXPECT_EQ(read_json(dir / "config.json")["params"]["overlap"], true);
  AdaptOptions bad = tiny("bad");
  bad.set("--overlap", std::string("yes"));
  EXPECT_THROW(run_adapt(bad, quiet()), core::InputError);
}

// Unless told, a run overlaps with a remote robot (it takes real time) and not with the
// built-in one.
TEST_F(AdaptTest, OverlapIsTheDefaultForARemoteRobotOnly) {
  AdaptOptions built_in = tiny("built-in");
  EXPECT_FALSE(t_resilience_settings(new_run_config(built_in)).params.overlap);
  AdaptOptions remote = tiny("remote");
  remote.robot = "tcp://127.0.0.1:5555";
  EXPECT_TRUE(t_resilience_settings(new_run_config(remote)).params.overlap);
  remote.set("--overlap", std::string("off"));
  EXPECT_FALSE(t_resilience_settings(new_run_config(remote)).params.overlap);
}

// Hostile input: a journal with one trial more than the run plans is refused,
// and the run's derived files are left byte for byte (they were rewritten before the refusal).
TEST_F(AdaptTest, AJournalWithOneTrialTooManyIsRefusedAndTheDirectoryIsLeftAsItWas) {
  const fs::path dir = stopped_run("stopped", 2);
  const std::vector<std::string> journal = lines(dir / "trials.jsonl");
  ASSERT_EQ(journal.size(), 2u);
  // The journal of a longer run of the same seed: every trial, and one more.
  const AdaptOutcome longer = run_adapt(tiny("longer"), quiet());
  std::vector<std::string> entries = lines(longer.directory / "trials.jsonl");
  nlohmann::json extra = nlohmann::json::parse(entries.back());
  extra["trial_id"] = entries.size() + 1;
  entries.push_back(extra.dump());
  {
    // Checksums made again for this run's configuration, as a journal of this run with one
    // trial too many would have them: what is refused is the count, not an edit.
    adaptation::JournalChain chain(json::parse(read_text(dir / "config.json")).dump());
    std::ofstream out(dir / "trials.jsonl", std::ios::trunc);
    for (const std::string& line : entries) {
      json entry = json::parse(line);
      entry.erase("config");
      entry.erase("chain");
      out << chain.seal(entry.dump()) << "\n";
    }
  }
  const std::string generations = read_text(dir / "generations.csv");
  const std::string transfers = read_text(dir / "transfers.jsonl");
  const std::string trials = read_text(dir / "trials.jsonl");
  try {
    run_adapt(resume(dir), quiet());
    ADD_FAILURE() << "a journal of " << entries.size() << " trials was resumed";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to another run"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_text(dir / "generations.csv"), generations);
  EXPECT_EQ(read_text(dir / "transfers.jsonl"), transfers);
  EXPECT_EQ(read_text(dir / "trials.jsonl"), trials);
  EXPECT_FALSE(fs::exists(dir / "result.json"));
}

// Hostile input: "--seed -1" does not wrap to 2^64 - 1, and the header
// says when the options resized the preset.
TEST_F(AdaptTest, ANegativeSeedIsRefusedAndAResizedPresetIsSaid) {
  CLI::App app;
  cli::add_adapt_command(app);
  EXPECT_THROW(
      app.parse(fmt::format("adapt --damage C --seed -1 --out {}", (root_ / "s").string())),
      CLI::ValidationError);
  EXPECT_FALSE(fs::exists(root_ / "s"));

  const AdaptConfig config = new_run_config(tiny("header"));
  EXPECT_NE(find_algorithm(config.algorithm).header(config).find("preset paper resized"),
            std::string::npos);
  AdaptOptions plain;
  plain.damage = "C";
  const AdaptConfig paper = new_run_config(plain);
  EXPECT_EQ(find_algorithm(paper.algorithm).header(paper).find("resized"), std::string::npos);
}

TEST_F(AdaptTest, AForeignOrCorruptRunDirectoryIsRefusedAndLeftAsItWas) {
  const fs::path stopped = stopped_run("stopped", 1);
  auto refused = [&](const fs::path& dir, const std::string& expected) {
    const auto before = snapshot(dir);
    try {
      run_adapt(resume(dir), quiet());
      ADD_FAILURE() << "resumed " << dir << ", expected: " << expected;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    EXPECT_EQ(snapshot(dir), before) << dir << " was modified";
  };
  // A copy of the stopped run with one file replaced.
  int copies = 0;
  auto variant = [&](const std::string& file, const std::string& text) {
    const fs::path dir = root_ / fmt::format("variant-{}", ++copies);
    fs::copy(stopped, dir);
    if (text.empty())
      fs::remove(dir / file);
    else
      std::ofstream(dir / file, std::ios::binary) << text;
    return dir;
  };
  json config = read_json(stopped / "config.json");
  auto edited = [&](const char* key, const json& value) {
    json copy = config;
    copy[key] = value;
    return copy.dump(2);
  };

  refused(root_ / "nowhere", "no such directory");
  EXPECT_FALSE(fs::exists(root_ / "nowhere"));
  refused(variant("config.json", ""), "has no config.json");
  refused(variant("config.json", "{\"algorithm\": "), "not valid JSON");
  refused(variant("config.json", edited("algorithm", "map-elites")), "is a run of 'map-elites'");
  refused(variant("config.json", edited("format", 99)), "has format 99");
  refused(variant("config.json", edited("params", json::object())), "'params.population'");
  refused(variant("trials.jsonl", read_text(stopped / "trials.jsonl") + "garbage\n"),
          "trials.jsonl line 2: not JSON");
  // Another seed asks for other trials: the journal belongs to another run.
  refused(variant("config.json", edited("seed", 2)), "belongs to another run");
  // A journal with more trials than this run makes (here: from a longer run).
  const fs::path longer = stopped_run("longer", 3, 1);
  json short_config = config;
  short_config["params"]["generations"] = 4;
  short_config["params"]["transfer_every"] = 4;
  std::ofstream(longer / "config.json", std::ios::binary) << short_config.dump(2);
  refused(longer, "belongs to another run");
}

TEST_F(AdaptTest, BadOptionsNameTheOption) {
  auto refused = [&](AdaptOptions o, const std::string& option) {
    try {
      run_adapt(o, quiet());
      ADD_FAILURE() << "accepted; expected an error about " << option;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
    }
  };
  AdaptOptions o = tiny("bad");
  o.set("--population", 3);
  refused(o, "--population");
  o = tiny("bad");
  o.set("--generations", 0);
  refused(o, "--generations");
  o = tiny("bad");
  o.set("--transfer-every", 0);
  refused(o, "--transfer-every");
  o = tiny("bad");
  o.set("--transfer-every", 13);
  refused(o, "--transfer-every");
  o = tiny("bad");
  o.threads = -1;
  refused(o, "--threads");
  o = tiny("bad");
  o.damage = "lose:9";
  refused(o, "--damage");
  o = tiny("bad");
  o.damage.reset();
  refused(o, "--damage");
  o = tiny("bad");
  o.set("--preset", "fast");
  refused(o, "--preset");
  o = tiny("bad");
  o.reset_time = -1;
  refused(o, "--reset-time");
  EXPECT_FALSE(fs::exists(root_ / "bad")) << "a refused run created its directory";

  fs::create_directories(root_ / "full");
  std::ofstream(root_ / "full" / "notes.txt") << "mine";
  o = tiny("full");
  refused(o, "--out");
  EXPECT_EQ(read_text(root_ / "full" / "notes.txt"), "mine");

  o = tiny("bad");
  o.resume = (root_ / "full").string();
  refused(o, "--resume");
  refused(o, "--damage");

  // Through the command line as well: refused as it is read (tres exits 2), with the range.
  CLI::App app;
  cli::add_adapt_command(app);
  try {
    app.parse(fmt::format("adapt --damage C --population 2 --out {}", (root_ / "cli").string()));
    ADD_FAILURE() << "the command line was accepted";
  } catch (const CLI::ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("--population"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("from 4 to 10000"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root_ / "cli"));
}

TEST(HexapodBindings, SelfModelAndRobotSpeakParameters) {
  const hexapod::MujocoHexapod model(hexapod::paper_hexapod());
  const hexapod::HexapodSelfModel self_model(model);
  EXPECT_EQ(self_model.parameter_count(), 24u);
  const auto& gait = hexapod::reference_gait().parameters;
  const auto prediction = self_model.predict(gait);
  ASSERT_TRUE(prediction);
  EXPECT_NEAR(prediction->performance, 0.658, 0.01);  // docs/self-model.md
  ASSERT_EQ(prediction->descriptor.size(), 600u);
  for (double d : prediction->descriptor) EXPECT_TRUE(d == 0.0 || d == 1.0);
  // Leg by leg: the tripod gait's first leg is on the floor about half of the time.
  double leg0 = 0;
  for (int step = 0; step < 100; ++step) leg0 += prediction->descriptor[step];
  EXPECT_GT(leg0, 20);
  EXPECT_LT(leg0, 90);

  EXPECT_THROW(self_model.predict(std::vector<double>(23, 0.5)), core::InputError);
  hexapod::GroundTruthLog truth;
  hexapod::SimulatedRobot simulated(hexapod::paper_hexapod(), {}, 1, truth);
  hexapod::HexapodRobot robot(simulated);
  EXPECT_THROW(robot.trial(std::vector<double>(25, 0.5), 1), core::InputError);
  EXPECT_THROW(robot.trial(std::vector<double>(24, 1.5), 1), core::InputError);
  EXPECT_TRUE(truth.trials().empty());
}

}  // namespace
}  // namespace tres::harness
