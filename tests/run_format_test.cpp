// The run directory's types (src/harness/run_format.hpp): each written then read back gives
// what was written, and a directory of format 1 (docs/results) is still read.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "harness/adapt.hpp"
#include "harness/run_directory.hpp"
#include "harness/run_format.hpp"
#include "harness/version.hpp"

namespace tres::harness {
namespace {

namespace fs = std::filesystem;

class RunFormatTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tres-run-format-" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const char* file, const nlohmann::ordered_json& json) const {
    std::ofstream(dir_ / file) << json.dump(2) << "\n";
  }
  fs::path dir_;
};

// Files written from several threads at once (a campaign) leave Ctrl-C and SIGTERM as they
// were: each write defers them only while it lasts.
TEST_F(RunFormatTest, WritesFromManyThreadsLeaveTheSignalsAsTheyWere) {
  std::vector<std::thread> writers;
  for (int t = 0; t < 4; ++t)
    writers.emplace_back([this, t] {
      for (int i = 0; i < 100; ++i)
        write_atomically(dir_ / fmt::format("file-{}.txt", t), fmt::format("{}\n", i));
    });
  for (std::thread& w : writers) w.join();
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction now {};
    sigaction(signal, nullptr, &now);
    EXPECT_EQ(now.sa_handler, SIG_DFL) << "signal " << signal;
  }
  EXPECT_EQ(std::ifstream(dir_ / "file-3.txt").get(), '9');
}

RunResult full_result() {
  RunResult r;
  r.algorithm = "predefined";
  r.damage = "block:1+block:4";
  r.seed = 18446744073709551615ULL;
  r.budget = "tests";
  r.settings = {{"preset", "quick"}, {"population", 40}};
  r.trials = 3;
  r.planned_trials = 4;
  r.robot_time_s = 39.5;
  r.controller = {0, 0.25, 1};
  r.best_trial = 2;
  r.about_best = {{"self_performance", 0.3}};
  r.measured_displacement = 0.25;
  r.true_displacement = std::nullopt;
  r.reference_true_displacement = -0.01;
  r.final_choice = FinalChoice{4, {1, 0.5}, 0.42, std::nullopt, 0.4};
  r.candidates = std::vector<Candidate>{{.trial_id = 1,
                                         .controller = {0.5},
                                         .measured_displacement = std::nullopt,
                                         .lost_reason = "tracking lost",
                                         .scored = true,
                                         .scored_where_learned = true,
                                         .true_displacement = 0.1,
                                         .learned_true_displacement = std::nullopt},
                                        {.trial_id = 2,
                                         .controller = {1},
                                         .measured_displacement = 0.25,
                                         .lost_reason = "",
                                         .scored = false,
                                         .scored_where_learned = false,
                                         .true_displacement = std::nullopt,
                                         .learned_true_displacement = std::nullopt}};
  r.best_so_far = std::vector<BestSoFar>{{1, 0.2, 0.21}, {3, 0.3, std::nullopt}};
  r.details = {{"evaluations", 1234}};
  r.tres_version = "0.1.0";
  r.compute_time_s = 1.5;
  r.wall_time_s = 2.5;
  r.prior_compute_time_s = 600;
  r.finished = "2026-12-18T00:00:00Z";
  return r;
}

TEST_F(RunFormatTest, ResultReadsBackAsWritten) {
  const RunResult written = full_result();
  write(kResultFile, result_json(written));
  const RunResult read = read_result(dir_);
  EXPECT_EQ(result_json(read).dump(), result_json(written).dump());
  ASSERT_TRUE(read.candidates.has_value());
  EXPECT_TRUE((*read.candidates)[0].scored);
  EXPECT_FALSE((*read.candidates)[1].scored);
  EXPECT_FALSE((*read.candidates)[0].learned_true_displacement.has_value());
  EXPECT_EQ(read.seed, written.seed);
  ASSERT_TRUE(read.best_so_far.has_value());
  EXPECT_EQ((*read.best_so_far)[1].trial_id, 3u);
  EXPECT_FALSE((*read.best_so_far)[1].true_displacement.has_value());
  EXPECT_EQ(read.prior_compute_time_s, 600);
  EXPECT_TRUE(read.details.empty() || !read.details.contains("best_so_far"));
}

TEST_F(RunFormatTest, ResultNamesTheFileAndTheBadField) {
  nlohmann::ordered_json bad = result_json(full_result());
  bad["trials"] = "three";
  write(kResultFile, bad);
  try {
    read_result(dir_);
    FAIL() << "a result with text for a number was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("result.json: field 'trials' is not a whole number"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(RunFormatTest, GroundTruthReadsBackAsWritten) {
  const GroundTruthRecord written{
      {0.5, std::vector<platform::Pose>{{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}}},
      {std::nullopt, std::nullopt}};
  write(kGroundTruthFile, ground_truth_json(written));
  const GroundTruthRecord read = read_ground_truth(dir_);
  EXPECT_EQ(read.chosen.true_displacement, written.chosen.true_displacement);
  EXPECT_EQ(read.chosen.trajectory, written.chosen.trajectory);
  EXPECT_FALSE(read.reference.true_displacement.has_value());
  EXPECT_FALSE(read.reference.trajectory.has_value());
}

TEST_F(RunFormatTest, ParetoReadsBackAsWritten) {
  const std::vector<ParetoPoint> written = {{{0, 1}, 0.5, 0.01}, {{1, 1}, 0.7, std::nullopt}};
  write(kParetoFile, pareto_json(written));
  const std::vector<ParetoPoint> read = read_pareto(dir_);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(pareto_json(read).dump(), pareto_json(written).dump());
}

TEST_F(RunFormatTest, ConfigReadsBackAsWritten) {
  AdaptOptions o;
  o.damage = "lose:1+shorten:0.tibia:0.5";
  o.seed = 9;
  o.set("--population", 8);
  const AdaptConfig written = new_run_config(o);
  const AdaptConfig read =
      config_from_json(nlohmann::json::parse(config_json(written).dump()), "config.json");
  EXPECT_EQ(config_json(read).dump(), config_json(written).dump());
  EXPECT_EQ(read.platform->name(), "hexapod");
  EXPECT_EQ(read.damage, written.damage);
}

// The self-model update records its evidence weight, and reads back a configuration made
// before the weight existed (none recorded) as weighing its evidence fully.
TEST_F(RunFormatTest, TheUpdateRecordsItsEvidenceWeightAndOlderRunsWeighFully) {
  AdaptOptions o;
  o.algorithm = "t-resilience-update";
  o.damage = "D";
  o.set("--preset", std::string("quick"));
  const nlohmann::ordered_json written = config_json(new_run_config(o));
  const nlohmann::ordered_json& update = written["variant"]["self_model_update"];
  EXPECT_DOUBLE_EQ(update["evidence_weight"].get<double>(), 0.2);
  nlohmann::json older = nlohmann::json::parse(written.dump());
  older["variant"]["self_model_update"].erase("evidence_weight");
  const nlohmann::ordered_json read = config_json(config_from_json(older, "config.json"));
  EXPECT_FALSE(read["variant"]["self_model_update"].contains("evidence_weight"));
  older["variant"]["self_model_update"]["evidence_weight"] = 1.5;
  EXPECT_THROW(config_from_json(older, "config.json"), core::InputError);
}

// Every committed run's config.json of the built-in platform (docs/results: every algorithm,
// each as it is run) reads back into the configuration that writes it again field for field,
// in its order: the runs resume as they were made. (A described robot's run names its
// description file where it was run, which another checkout does not have as it was.)
TEST(CommittedRuns, EveryConfigReadsBackAsWritten) {
  std::size_t read = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(TRES_SOURCE_DIR) / "docs/results")) {
    if (entry.path().filename() != kConfigFile) continue;
    SCOPED_TRACE(entry.path().string());
    std::ifstream file(entry.path());
    nlohmann::ordered_json written = nlohmann::ordered_json::parse(file);
    if (written.contains("platform_file")) continue;
    written["tres_version"] = kVersion;  // the one field the writing program sets
    const AdaptConfig config =
        config_from_json(nlohmann::json::parse(written.dump()), entry.path().string());
    EXPECT_EQ(config_json(config).dump(1), written.dump(1));
    ++read;
  }
  EXPECT_GT(read, 600u);
}

// A config.json of format 1 (every run in docs/results): no "platform", read as the hexapod's.
TEST_F(RunFormatTest, ConfigOfFormatOneIsTheHexapods) {
  AdaptOptions o;
  o.damage = "C";
  nlohmann::ordered_json old = config_json(new_run_config(o));
  old["format"] = 1;
  old.erase("platform");
  const AdaptConfig read = config_from_json(nlohmann::json::parse(old.dump()), "config.json");
  EXPECT_EQ(read.platform->name(), "hexapod");
  write(kConfigFile, old);
  EXPECT_EQ(read_labels(dir_).platform, "hexapod");
  EXPECT_EQ(read_labels(dir_).damage_given, "C");
}

}  // namespace
}  // namespace tres::harness
