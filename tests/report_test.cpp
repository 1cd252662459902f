// tres report on a tiny synthetic campaign with known numbers: every table and figure is
// written, Table 3's ratios and Table 6's p-values are those computed by hand and by
// src/stats, "+++" and "—" appear where they must, unfinished runs are listed, and bad
// input is refused.
#include "report/report.hpp"
#include "hexapod/platform/hexapod_platform.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "report_expectations.hpp"
#include "stats/rank_tests.hpp"

namespace tres::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<double> controller(double first = 0.5) {
  std::vector<double> c(24, 0.5);
  c[0] = first;
  return c;
}

void write_json(const fs::path& path, const json& value) {
  std::ofstream(path) << value.dump(1);
}

json trajectory(double forward, double lateral) {
  json poses = json::array();
  for (int step = 1; step <= 100; ++step)
    poses.push_back({forward * step / 100, lateral * step * step / 10000.0, 0.01 * step});
  return poses;
}

struct RunSpec {
  std::string algorithm;
  std::string budget;  // empty: none
  std::string case_letter, damage;
  int seed = 1;
  json true_distance, measured = 0.0;
};

fs::path fresh_directory(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("tres-report-test-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "runs");
  return dir;
}

// Writes finished run directories as `tres adapt` (and the harness) would.
struct CampaignWriter {
  fs::path root_;

  fs::path add_run(const RunSpec& spec, bool nested = true) {
    const std::string name = spec.algorithm + (spec.budget.empty() ? "" : "-" + spec.budget) + "-" +
                             spec.case_letter + "-" + std::to_string(spec.seed);
    const fs::path dir = nested ? root_ / "runs" / name : root_ / name;
    fs::create_directories(dir);
    write_json(dir / "config.json", {{"format", 1},
                                     {"algorithm", spec.algorithm},
                                     {"damage", spec.damage},
                                     {"damage_given", spec.case_letter},
                                     {"seed", spec.seed},
                                     {"preset", "quick"},
                                     {"params", {{"transferable_threshold", 0.1}}}});
    json result = {{"algorithm", spec.algorithm},
                   {"damage", spec.damage},
                   {"seed", spec.seed},
                   {"trials", spec.algorithm == "local-search" && spec.budget == "time" ? 50 : 25},
                   {"robot_time_s", 325.0 + spec.seed},
                   {"compute_time_s", 600.0 + 10 * spec.seed},
                   {"wall_time_s", 700.0},
                   {"controller", controller()},
                   {"measured_displacement", spec.measured},
                   {"true_displacement", spec.true_distance},
                   {"reference_true_displacement", 0.236}};
    // As tres adapt writes it: every run has a budget, "tests" unless told otherwise.
    result["budget"] = spec.budget.empty() ? "tests" : spec.budget;
    if (spec.algorithm == "t-resilience") {
      result["final_choice"] = {{"self_performance", 0.4}, {"predicted_discrepancy", 0.05}};
      write_json(dir / "pareto.json", json::array({{{"controller", controller()},
                                                    {"self_performance", 0.9},
                                                    {"predicted_discrepancy", 0.3}},
                                                   {{"controller", controller()},
                                                    {"self_performance", 0.4},
                                                    {"predicted_discrepancy", 0.05}}}));
      write_json(
          dir / "ground_truth.json",
          {{"chosen",
            {{"true_displacement", spec.true_distance},
             {"trajectory", trajectory(spec.true_distance.get<double>(), 0.1)}}},
           {"reference", {{"true_displacement", 0.236}, {"trajectory", trajectory(0.236, -0.2)}}}});
    }
    if (spec.algorithm == "predefined") {
      json candidates = json::array();
      for (int i = 0; i < 10; ++i)
        candidates.push_back({{"controller", controller(0.1 * i)},
                              {"measured_displacement", i == 3 ? json(nullptr) : json(0.2)},
                              {"true_displacement", 0.05 * i - 0.05},
                              {"learned_true_displacement", 0.4 + 0.01 * i}});
      result["candidates"] = candidates;
    }
    write_json(dir / "result.json", result);
    return dir;
  }

  // Case B: every algorithm; case D: T-Resilience and local search (tests) only; case G:
  // T-Resilience and predefined controllers; one unfinished run.
  void add_campaign() {
    for (const auto& [seed, d] : std::map<int, double>{{1, 0.50}, {2, 0.60}, {3, 0.40}})
      add_run({"t-resilience", "", "B", "unpower:4", seed, d});
    for (const auto& [seed, d] : std::map<int, double>{{1, 0.20}, {2, 0.25}, {3, 0.30}})
      add_run({"local-search", "tests", "B", "unpower:4", seed, d}, seed != 2);
    for (const auto& [seed, d] : std::map<int, double>{{1, -0.10}, {2, 0.0}, {3, 0.05}})
      add_run({"local-search", "time", "B", "unpower:4", seed, d});
    add_run({"policy-gradient", "tests", "B", "unpower:4", 1, 0.1});
    add_run({"policy-gradient", "time", "B", "unpower:4", 1, 0.125});
    add_run({"self-modeling", "tests", "B", "unpower:4", 1, 0.05});
    add_run({"self-modeling", "time", "B", "unpower:4", 1, json(nullptr)});
    add_run({"reference", "", "B", "unpower:4", 1, 0.236, 0.17});
    add_run({"t-resilience", "", "D", "lose:2", 1, 0.30});
    add_run({"t-resilience", "", "D", "lose:2", 2, 0.34});
    add_run({"local-search", "tests", "D", "lose:2", 1, 0.10});
    add_run({"local-search", "tests", "D", "lose:2", 2, 0.14});
    add_run({"t-resilience", "", "G", "block:1+block:4", 1, 0.45});
    add_run({"t-resilience", "", "G", "block:1+block:4", 2, 0.35});
    add_run({"predefined", "", "G", "block:1+block:4", 1, 0.40});
    fs::create_directories(root_ / "runs" / "t-resilience-C-9");
    write_json(root_ / "runs" / "t-resilience-C-9" / "config.json", {{"damage_given", "C"}});
  }
};

class CampaignFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    writer_.root_ = root_ =
        fresh_directory(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(root_); }
  void add_campaign() { writer_.add_campaign(); }

  CampaignWriter writer_;
  fs::path root_;
};

// One campaign and one report (matplotlib takes seconds) shared by the tests that read it.
class ReportOfCampaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    CampaignWriter writer{fresh_directory("shared")};
    writer.add_campaign();
    root_ = writer.root_;
    outcome_ =
        std::make_unique<ReportOutcome>(write_report({{root_}, std::nullopt, kDefaultPython}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(root_);
    outcome_.reset();
  }

  static inline fs::path root_;
  static inline std::unique_ptr<ReportOutcome> outcome_;
};

// The row of table3_table6_comparisons.csv for one case and compared variant.
std::map<std::string, std::string> comparison_row(const fs::path& csv, const std::string& group,
                                                  const std::string& algorithm,
                                                  const std::string& budget) {
  std::istringstream lines(read_text(csv));
  std::string line;
  std::getline(lines, line);
  std::vector<std::string> head;
  for (std::istringstream h(line); std::getline(h, line, ',');) head.push_back(line);
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream f(line);
    for (std::string field; std::getline(f, field, ',');) fields.push_back(field);
    fields.resize(head.size());
    if (fields[0] == group && fields[1] == algorithm && fields[2] == budget) {
      std::map<std::string, std::string> row;
      for (std::size_t i = 0; i < head.size(); ++i) row[head[i]] = fields[i];
      return row;
    }
  }
  return {};
}

TEST_F(ReportOfCampaign, WritesEveryTableAndFigure) {
  const ReportOutcome& outcome = *outcome_;
  EXPECT_EQ(outcome.runs, 21u);
  EXPECT_EQ(outcome.unfinished, 1u);
  expect_every_table_and_figure(outcome, root_);
}

TEST_F(ReportOfCampaign, Table3IsTheRatioAndDifferenceOfMedians) {
  const ReportOutcome& outcome = *outcome_;
  const fs::path csv = root_ / "tables" / "table3_table6_comparisons.csv";
  // Case B: T-Resilience {0.5, 0.6, 0.4}, local search (tests) {0.2, 0.25, 0.3}.
  auto row = comparison_row(csv, "B", "local-search", "tests");
  ASSERT_FALSE(row.empty());
  EXPECT_NEAR(std::stod(row["ratio"]), 0.50 / 0.25, 1e-12);
  EXPECT_NEAR(std::stod(row["difference_cm"]), 25.0, 1e-9);
  // Case D: {0.30, 0.34} against {0.10, 0.14}: medians 0.32 and 0.12.
  row = comparison_row(csv, "D", "local-search", "tests");
  EXPECT_NEAR(std::stod(row["ratio"]), 0.32 / 0.12, 1e-12);
  // Against the reference gait (0.236 m, as every run records it).
  row = comparison_row(csv, "B", "reference", "");
  EXPECT_NEAR(std::stod(row["ratio"]), 0.50 / 0.236, 1e-12);
  // Local search (time) in B has median 0: "+++", in the CSV and in the report.
  row = comparison_row(csv, "B", "local-search", "time");
  EXPECT_EQ(row["ratio"], "+++");
  EXPECT_NE(read_text(outcome.report).find("| +++ |"), std::string::npos);
  // The self-modeling (time) run has no ground truth: not a cell, never a zero.
  EXPECT_TRUE(comparison_row(csv, "B", "self-modeling", "time").empty());
  // Not run in D: no row, and a dash in the report.
  EXPECT_TRUE(comparison_row(csv, "D", "policy-gradient", "tests").empty());
  EXPECT_NE(read_text(outcome.report).find("| D | 2.7 | — |"), std::string::npos);
  // Global median of local search (tests) over B and D.
  row = comparison_row(csv, "global", "local-search", "tests");
  EXPECT_NEAR(std::stod(row["ratio"]), (2.0 + 0.32 / 0.12) / 2, 1e-12);
}

TEST_F(ReportOfCampaign, Table6IsTheRankSumTest) {
  const fs::path csv = root_ / "tables" / "table3_table6_comparisons.csv";
  const std::vector<double> ours = {0.5, 0.6, 0.4}, theirs = {0.2, 0.25, 0.3};
  auto row = comparison_row(csv, "B", "local-search", "tests");
  EXPECT_EQ(row["test"], "rank-sum");
  EXPECT_DOUBLE_EQ(std::stod(row["p_value"]), stats::rank_sum_test(ours, theirs).p_value);
  const std::vector<double> differences = {0.5 - 0.236, 0.6 - 0.236, 0.4 - 0.236};
  row = comparison_row(csv, "B", "reference", "");
  EXPECT_EQ(row["test"], "signed-rank");
  EXPECT_DOUBLE_EQ(std::stod(row["p_value"]), stats::signed_rank_test(differences).p_value);
}

TEST_F(ReportOfCampaign, ListsUnfinishedRunsAndUsesPredefinedCandidates) {
  const ReportOutcome& outcome = *outcome_;
  const std::string report = read_text(outcome.report);
  EXPECT_NE(report.find("`runs/t-resilience-C-9`"), std::string::npos);  // relative to DIR
  EXPECT_NE(read_text(root_ / "tables" / "unfinished.csv").find("t-resilience-C-9"),
            std::string::npos);
  ASSERT_EQ(outcome.analysis.predefined.size(), 1u);
  const PredefinedPanel& g = outcome.analysis.predefined[0];
  EXPECT_EQ(g.group, "G");
  EXPECT_EQ(g.learned.size(), 10u);
  EXPECT_EQ(g.on_damaged.size(), 10u);
  EXPECT_FALSE(g.best_per_run);
  // Table 2: the reference run's estimate; Table 5: local search (time) made 50 trials.
  EXPECT_NE(report.find("| On-board estimate (m) | 0.170 |"), std::string::npos);
  EXPECT_NE(report.find("| Local search | 15.8 (15.8) | 50 (25) |"), std::string::npos);
}

TEST_F(CampaignFixture, WritesTablesWhenMatplotlibIsMissing) {
  add_campaign();
  const ReportOutcome outcome = write_report({{root_}, std::nullopt, "/nonexistent/python3"});
  ASSERT_TRUE(outcome.plotting_failure);
  EXPECT_NE(outcome.plotting_failure->find("python3-matplotlib"), std::string::npos);
  EXPECT_TRUE(fs::exists(root_ / "tables" / "table3_table6_comparisons.csv"));
  EXPECT_TRUE(fs::exists(root_ / "figures" / "data" / "fig10_distances.json"));
  EXPECT_NE(read_text(root_ / "report.md").find("Figure not drawn"), std::string::npos);
}

TEST_F(CampaignFixture, RefusesMissingOrEmptyCampaigns) {
  EXPECT_THROW(write_report({{root_ / "absent"}, std::nullopt, kDefaultPython}), core::InputError);
  EXPECT_THROW(write_report({{root_}, std::nullopt, kDefaultPython}), core::InputError);
  fs::create_directories(root_ / "runs" / "only-unfinished");
  write_json(root_ / "runs" / "only-unfinished" / "config.json", {{"damage_given", "B"}});
  EXPECT_THROW(write_report({{root_}, std::nullopt, kDefaultPython}), core::InputError);
  EXPECT_FALSE(fs::exists(root_ / "report.md"));
}

// Another campaign directory next to the fixture's, removed with the test.
struct SiblingCampaign {
  explicit SiblingCampaign(const std::string& name)
      : writer{fresh_directory(name + "-" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name())} {}
  ~SiblingCampaign() { fs::remove_all(writer.root_); }
  CampaignWriter writer;
};

// The message of the InputError `write` throws; empty (and a failure) when it throws none.
template <class Write>
std::string refusal(Write write) {
  try {
    write();
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

TEST_F(CampaignFixture, SeveralDirectoriesMakeOneReport) {
  add_campaign();
  SiblingCampaign other("other");
  other.writer.add_run({"t-resilience", "", "B", "unpower:4", 4, 0.70}, false);  // DIR/<run>/
  // The campaign's 10 predefined controllers again, in another run.
  other.writer.add_run({"predefined", "", "G", "block:1+block:4", 2, 0.40}, false);
  const std::vector<fs::path> both{root_, other.writer.root_};
  EXPECT_NE(refusal([&] {
              write_report({both, std::nullopt, "/nonexistent/python3"});
            }).find("--out"),
            std::string::npos);  // where would it go?
  const fs::path out = root_ / "both" / "report.md";
  const ReportOutcome outcome = write_report({both, out, "/nonexistent/python3"});
  EXPECT_EQ(outcome.runs, 23u);  // 21 + 2
  // A controller tried by two predefined runs has one ground truth: counted once (Fig. 11).
  ASSERT_EQ(outcome.analysis.predefined.size(), 1u);
  EXPECT_EQ(outcome.analysis.predefined[0].on_damaged.size(), 10u);
  EXPECT_EQ(outcome.analysis.predefined[0].learned.size(), 10u);
  EXPECT_NE(read_text(out).find(
                fmt::format("`{}` and `{}`", root_.string(), other.writer.root_.string())),
            std::string::npos);
  // Several roots: runs are named as found, root included.
  EXPECT_NE(read_text(root_ / "both" / "tables" / "runs.csv")
                .find((other.writer.root_ / "t-resilience-B-4").string()),
            std::string::npos);
}

TEST_F(CampaignFixture, ARunFoundTwiceIsRefused) {
  add_campaign();
  // A copy of the campaign's t-resilience B seed 2, and between the two (in sorted order) the
  // same seed with another preset: a different run, which must not hide the copy.
  SiblingCampaign other("other"), paper("mixed-paper");
  other.writer.add_run({"t-resilience", "", "B", "unpower:4", 2, 0.60}, false);
  const fs::path paper_run = paper.writer.add_run({"t-resilience", "", "B", "unpower:4", 2, 0.55});
  json config = core::read_json_file((paper_run / "config.json").string(), "config");
  config["preset"] = "paper";
  write_json(paper_run / "config.json", config);
  EXPECT_EQ(
      write_report({{root_, paper.writer.root_}, root_ / "a" / "report.md", "/nonexistent/python3"})
          .runs,
      22u);  // another preset: another run
  const std::string copy = refusal([&] {
    write_report({{root_, paper.writer.root_, other.writer.root_},
                  root_ / "b" / "report.md",
                  "/nonexistent/python3"});
  });
  EXPECT_NE(copy.find("seed 2, preset quick"), std::string::npos) << copy;
  EXPECT_NE(copy.find((other.writer.root_ / "t-resilience-B-2").string()), std::string::npos)
      << copy;
  // A directory given inside another: every run in it is found twice.
  const std::string overlap = refusal([&] {
    write_report({{root_, root_ / "runs"}, root_ / "c" / "report.md", "/nonexistent/python3"});
  });
  EXPECT_NE(overlap.find("overlap"), std::string::npos) << overlap;
}

// A run whose every trial was lost (chosen transfers in case D do that) never fitted its
// regression: its front has no predictions and no point to draw, but the run counts. A front
// predicted in part is a damaged file, listed as unreadable.
TEST_F(CampaignFixture, AFrontWithoutPredictionsIsARunWithoutFront) {
  add_campaign();
  const fs::path run = root_ / "runs" / "t-resilience-B-1";
  json result = core::read_json_file((run / "result.json").string(), "result");
  result["final_choice"]["predicted_discrepancy"] = nullptr;
  write_json(run / "result.json", result);
  json front = core::read_json_file((run / "pareto.json").string(), "pareto");
  for (json& point : front) point["predicted_discrepancy"] = nullptr;
  write_json(run / "pareto.json", front);
  EXPECT_EQ(write_report({{root_}, root_ / "a" / "report.md", "/nonexistent/python3"}).runs, 21u);
  EXPECT_EQ(read_text(root_ / "a" / "tables" / "unfinished.csv").find("t-resilience-B-1"),
            std::string::npos);

  front[0]["predicted_discrepancy"] = 0.3;
  write_json(run / "pareto.json", front);
  EXPECT_EQ(write_report({{root_}, root_ / "b" / "report.md", "/nonexistent/python3"}).runs, 20u);
  EXPECT_NE(read_text(root_ / "b" / "tables" / "unfinished.csv").find("some points of the front"),
            std::string::npos);
}

TEST(ReportGroups, CaseLettersFromWhatWasTypedOrTheCanonicalDamage) {
  EXPECT_EQ(case_group(hexapod::hexapod_platform(), "B", "unpower:4"), "B");
  EXPECT_EQ(case_group(hexapod::hexapod_platform(), "unpower:4", "unpower:4"), "B");
  EXPECT_EQ(case_group(hexapod::hexapod_platform(), "none", "none"), "A");
  EXPECT_EQ(case_group(hexapod::hexapod_platform(), "lose:3", "lose:3"), "lose:3");
  EXPECT_TRUE(group_before("G", "lose:3"));
  EXPECT_TRUE(group_before("A", "B"));
}

// The titles and the published results come from the runs' platform: the hexapod's are the
// paper's; a described robot's case "B" is its own, with no paper beside it.
TEST(ReportPlatform, CaseTitlesAndPublishedResultsAreTheRunsPlatforms) {
  const fs::path root = fresh_directory("platform");
  CampaignWriter writer{root};
  writer.add_run({"t-resilience", "", "B", "unpower:4", 1, 0.3});
  const Analysis hexapod = analyze(read_campaign({root}));
  EXPECT_EQ(group_title(hexapod, "B"), "Middle left leg not powered (case B)");
  ASSERT_TRUE(hexapod.published);
  EXPECT_EQ(hexapod.published->reference.at("B").first, 0.26);

  const fs::path described = fresh_directory("platform-described");
  CampaignWriter{described}.add_run(
      {"t-resilience", "", "B", "unpower:leg4_j0+unpower:leg4_j1+unpower:leg4_j2", 1, 0.3});
  const fs::path config = described / "runs" / "t-resilience-B-1" / "config.json";
  json labels = json::parse(read_text(config));
  labels["platform"] = "hexapod-mjcf";
  write_json(config, labels);
  const Campaign campaign = read_campaign({described});
  const Analysis a = analyze(campaign);
  EXPECT_EQ(group_title(a, "B"), "Middle left leg not powered");
  EXPECT_FALSE(a.published);
  const std::string text = markdown(campaign, a, {}, "tres report");
  EXPECT_EQ(text.find("Koos"), std::string::npos);
  EXPECT_EQ(text.find("Paper:"), std::string::npos) << text;
  fs::remove_all(root);
  fs::remove_all(described);
}

TEST(ReportBoxStats, WhiskersStopAtOneAndAHalfBoxLengths) {
  const BoxStats box = box_stats({1, 2, 3, 4, 100});
  EXPECT_DOUBLE_EQ(box.quartiles.median, 3);
  EXPECT_DOUBLE_EQ(box.whisker_low, 1);
  EXPECT_DOUBLE_EQ(box.whisker_high, 4);
  ASSERT_EQ(box.fliers.size(), 1u);
  EXPECT_DOUBLE_EQ(box.fliers[0], 100);
}

}  // namespace
}  // namespace tres::report
