// tres campaign: the paper's plan, seeds, resuming, refusing another campaign's directory, and
// a tiny campaign end to end through its report.
// (The same results over 2 MPI ranks: tests/mpi_campaign_test.sh.)
#include "experiments/campaign.hpp"
#include "report/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "harness/adapt_algorithms.hpp"
#include "report_expectations.hpp"

namespace tres::experiments {
using namespace harness;
namespace {

namespace fs = std::filesystem;

std::size_t count_runs(const std::vector<CampaignRun>& runs, const std::string& algorithm) {
  return static_cast<std::size_t>(std::count_if(
      runs.begin(), runs.end(), [&](const CampaignRun& r) { return r.algorithm == algorithm; }));
}

TEST(CampaignPlan, IsThePapersDesign) {
  CampaignOptions o;
  o.replicates = 5;
  const std::vector<CampaignRun> runs = plan_campaign(o);
  EXPECT_EQ(count_runs(runs, "t-resilience"), 7u * 5);
  EXPECT_EQ(count_runs(runs, "reference"), 7u * 5);
  EXPECT_EQ(count_runs(runs, "local-search"), 6u * 2 * 5);     // A-F, two variants
  EXPECT_EQ(count_runs(runs, "policy-gradient"), 4u * 2 * 5);  // A-D
  EXPECT_EQ(count_runs(runs, "self-modeling"), 4u * 2 * 5);
  EXPECT_EQ(count_runs(runs, "predefined"), 1u * 5);  // G only
  std::set<std::uint64_t> seeds;
  std::set<std::string> names;
  for (const CampaignRun& r : runs) seeds.insert(r.seed), names.insert(r.name);
  EXPECT_EQ(seeds.size(), runs.size()) << "every run has its own seed";
  EXPECT_EQ(names.size(), runs.size());
  EXPECT_TRUE(names.contains("C-local-search-time-r2"));
  EXPECT_TRUE(names.contains("G-predefined-r5"));
}

// The campaign runs every algorithm of the registry, each at its seed stream; the streams of
// the algorithms campaigns have run are fixed (their run directories, docs/results among them,
// resume with these seeds), and "all" is the paper's six.
TEST(CampaignPlan, ItsAlgorithmsAreTheRegistrysAtTheirFixedSeedStreams) {
  const std::vector<std::string> run_before = {"t-resilience",
                                               "local-search",
                                               "policy-gradient",
                                               "self-modeling",
                                               "reference",
                                               "predefined",
                                               "ite",
                                               "t-resilience-gp",
                                               "t-resilience-chosen",
                                               "t-resilience-lost",
                                               "t-resilience-stop"};
  const std::vector<std::string>& campaign = campaign_algorithms();
  ASSERT_GE(campaign.size(), run_before.size());
  EXPECT_TRUE(std::equal(run_before.begin(), run_before.end(), campaign.begin()));
  std::vector<std::string> registry;
  for (const Algorithm& a : algorithms()) {
    registry.push_back(a.name);
    ASSERT_LT(a.campaign.seed_stream, campaign.size()) << a.name;
    EXPECT_EQ(campaign[a.campaign.seed_stream], a.name);
    const bool paper =
        std::find(run_before.begin(), run_before.begin() + 6, a.name) != run_before.begin() + 6;
    EXPECT_EQ(a.campaign.paper, paper) << a.name;
  }
  std::vector<std::string> sorted = campaign;
  std::sort(sorted.begin(), sorted.end());
  std::sort(registry.begin(), registry.end());
  EXPECT_EQ(sorted, registry);
}

// The committed campaigns, planned again from their options, are the same plans to the seed:
// between them they run every algorithm of run_before above.
TEST(CampaignPlan, TheCommittedCampaignsAreThePlansOfTheirOptions) {
  for (const char* name : {"campaign-quick-B", "fewer-trials-quick", "campaign-paper"}) {
    SCOPED_TRACE(name);
    const fs::path file = fs::path(TRES_SOURCE_DIR) / "docs/results" / name / "campaign.json";
    const nlohmann::json committed = core::read_json_file(file.string(), "campaign plan");
    CampaignOptions o;
    o.platform = committed.at("platform").get<std::string>();
    o.seed = committed.at("seed").get<std::uint64_t>();
    o.preset = committed.at("preset").get<std::string>();
    o.cases = committed.at("cases").get<std::string>();
    o.algorithms = committed.at("algorithms").get<std::string>();
    o.replicates = committed.at("replicates").get<int>();
    ASSERT_TRUE(committed.at("overrides").empty());
    EXPECT_EQ(nlohmann::json::parse(campaign_json(o, plan_campaign(o)).dump()), committed);
  }
}

TEST(CampaignPlan, CaseNamesWithDashesMakeRanges) {
  CampaignOptions o;
  o.platform = "quadruped";
  o.algorithms = "reference";
  o.replicates = 1;
  EXPECT_EQ(plan_campaign(o).size(), 4u);  // all: lost-leg-blocked-hip
  o.cases = "short-shin-unpowered-knee";
  const std::vector<CampaignRun> two = plan_campaign(o);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].case_name, "short-shin");
  EXPECT_EQ(two[1].case_name, "unpowered-knee");
  o.cases = "unpowered-knee-short-shin";  // backwards
  EXPECT_THROW(plan_campaign(o), core::InputError);
}

TEST(CampaignPlan, SeedsComeFromTheCampaignSeedOnly) {
  CampaignOptions a, b;
  a.cases = "B-D";
  b.cases = "B,C,D";
  EXPECT_EQ(campaign_json(a, plan_campaign(a))["runs"], campaign_json(b, plan_campaign(b))["runs"]);
  b.seed = 2;
  EXPECT_NE(plan_campaign(a).front().seed, plan_campaign(b).front().seed);
}

TEST(CampaignPlan, RefusesBadOptions) {
  auto refused = [](auto change) {
    CampaignOptions o;
    change(o);
    EXPECT_THROW(plan_campaign(o), core::InputError);
  };
  refused([](CampaignOptions& o) { o.cases = "A-H"; });
  refused([](CampaignOptions& o) { o.cases = "D-B"; });
  refused([](CampaignOptions& o) { o.cases = "B,B"; });
  refused([](CampaignOptions& o) { o.cases = ""; });
  refused([](CampaignOptions& o) { o.algorithms = "t-resilience,simulated-annealing"; });
  refused([](CampaignOptions& o) { o.replicates = 0; });
  refused([](CampaignOptions& o) { o.preset = "slow"; });
  refused([](CampaignOptions& o) {  // the paper ran predefined controllers on G only
    o.cases = std::string("B");     // a move: GCC 12 warns falsely (-Wrestrict) on the literal
    o.algorithms = "predefined";
  });
}

class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        fmt::format("tres-campaign-{}-{}",
                    ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Two cases of tiny T-Resilience runs (3 + 1 trials each): a few seconds.
  CampaignOptions tiny() const {
    CampaignOptions o;
    o.cases = "B,C";
    o.algorithms = "t-resilience";
    o.replicates = 1;
    o.preset = "quick";
    o.overrides.set("--population", 8);
    o.overrides.set("--generations", 12);
    o.overrides.set("--transfer-every", 4);
    o.out = root_.string();
    return o;
  }
  fs::path root_;
};

TEST_F(CampaignTest, RunsEveryRunOnceAndResumesWithoutRedoingThem) {
  const Cluster alone;
  const CampaignOutcome first = run_campaign(tiny(), alone, nullptr);
  EXPECT_EQ(first.finished, 2u);
  EXPECT_EQ(first.failed, 0u);
  const nlohmann::json b = core::read_json_file(
      (root_ / "runs" / "B-t-resilience-r1" / "result.json").string(), "result");
  EXPECT_EQ(b.at("trials"), 4);
  const CampaignOutcome again = run_campaign(tiny(), alone, nullptr);
  EXPECT_EQ(again.finished, 0u);
  EXPECT_EQ(again.skipped, 2u);
  EXPECT_TRUE(fs::exists(root_ / "campaign.json"));
  EXPECT_TRUE(fs::exists(root_ / "logs" / "C-t-resilience-r1.log"));
}

TEST_F(CampaignTest, ContinuesAnInterruptedRunFromItsJournal) {
  const Cluster alone;
  CampaignOptions o = tiny();
  o.cases = "B";
  run_campaign(o, alone, nullptr);
  const fs::path run = root_ / "runs" / "B-t-resilience-r1";
  const nlohmann::json whole = core::read_json_file((run / "result.json").string(), "result");
  // As if stopped after the journal's first two trials: keep config.json and those lines.
  std::ifstream in(run / "trials.jsonl");
  std::string line1, line2;
  std::getline(in, line1);
  std::getline(in, line2);
  in.close();
  for (const auto& entry : fs::directory_iterator(run))
    if (entry.path().filename() != "config.json") fs::remove(entry.path());
  std::ofstream(run / "trials.jsonl") << line1 << '\n' << line2 << '\n';
  const CampaignOutcome resumed = run_campaign(o, alone, nullptr);
  EXPECT_EQ(resumed.finished, 1u);
  nlohmann::json again = core::read_json_file((run / "result.json").string(), "result");
  for (const char* timing : {"compute_time_s", "wall_time_s", "finished"}) {
    again.erase(timing);
  }
  nlohmann::json expected = whole;
  for (const char* timing : {"compute_time_s", "wall_time_s", "finished"}) expected.erase(timing);
  EXPECT_EQ(again, expected);
}

TEST_F(CampaignTest, RefusesADirectoryHoldingAnotherCampaign) {
  const Cluster alone;
  CampaignOptions o = tiny();
  fs::create_directories(root_);
  std::ofstream(root_ / "campaign.json") << campaign_json(o, plan_campaign(o)).dump(2);
  o.replicates = 2;
  EXPECT_THROW(run_campaign(o, alone, nullptr), core::InputError);
  o = tiny();
  o.seed = 9;
  EXPECT_THROW(run_campaign(o, alone, nullptr), core::InputError);
  EXPECT_FALSE(fs::exists(root_ / "runs" / "B-t-resilience-r1")) << "nothing was run";
}

// End to end as a user runs it: a campaign of every algorithm of the registry but
// self-modeling (whose quick preset still makes its 25 or 11 one-leg actions a run: its runs
// are tested by tres adapt's tests) on a case where the paper ran them all (B) and on G, every
// run shrunk, then its report.
TEST_F(CampaignTest, TinyCampaignOfEveryAlgorithmButSelfModelingGivesACompleteReport) {
  CampaignOptions o = tiny();
  o.cases = "B,G";
  std::vector<std::string> names;
  std::size_t after_the_paper = 0;  // each runs on every case
  for (const harness::Algorithm& algorithm : harness::algorithms()) {
    if (std::string(algorithm.name) != "self-modeling") names.push_back(algorithm.name);
    if (!algorithm.campaign.paper) ++after_the_paper;
  }
  o.algorithms = fmt::format("{}", fmt::join(names, ","));
  o.overrides.set("--trials", 3);
  o.overrides.set("--iterations", 1);
  o.overrides.set("--perturbations", 2);
  const CampaignOutcome outcome = run_campaign(o, Cluster{}, nullptr);
  EXPECT_EQ(outcome.failed, 0u);
  EXPECT_EQ(outcome.finished, (1 + 2 + 2 + 1) + (1 + 1 + 1) + 2 * after_the_paper);
  const report::ReportOutcome r = report::write_report({{root_}, std::nullopt});
  EXPECT_EQ(r.runs, outcome.finished);
  EXPECT_EQ(r.unfinished, 0u);
  report::expect_every_table_and_figure(r, root_);
}

// Hostile input: an unrelated directory is not taken for a campaign, and a bad
// override is refused before any run starts.
TEST_F(CampaignTest, RefusesANonEmptyUnrelatedDirectoryAndBadOverridesBeforeRunning) {
  fs::create_directories(root_);
  std::ofstream(root_ / "notes.txt") << "mine";
  const Cluster cluster;
  EXPECT_THROW(run_campaign(tiny(), cluster, nullptr), core::InputError);
  EXPECT_FALSE(fs::exists(root_ / "campaign.json"));
  EXPECT_FALSE(fs::exists(root_ / "runs"));

  CampaignOptions o = tiny();
  o.out = (root_ / "fresh").string();
  o.overrides.set("--population", 2);
  try {
    plan_campaign(o);
    ADD_FAILURE() << "a population of 2 was planned";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--population must be at least 4"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tres::experiments
