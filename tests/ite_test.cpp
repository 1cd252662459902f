// Intelligent Trial and Error: MAP-Elites fills a toy map with the best of each cell whatever
// the threads, duty factors from a contact matrix, M-BOA's UCB choice and stop rule on a toy
// robot, and `tres adapt --algorithm ite` on a tiny map, resumed to the uninterrupted result.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/thread_cap.hpp"
#include "experiments/ite_map.hpp"
#include "harness/adapt.hpp"
#include "harness/ite_map_file.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "ite/behaviour_map.hpp"
#include "ite/mboa.hpp"
#include "optimizer/map_elites.hpp"

namespace tres {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A genome is a point of [0, 1]^2; its descriptor is itself, its fitness peaks at (0.3, 0.8).
optimizer::MapElitesProblem<std::vector<double>> toy_problem(
    std::vector<std::pair<std::vector<double>, double>>* evaluated, std::mutex* lock) {
  optimizer::MapElitesProblem<std::vector<double>> p;
  p.evaluate = [=](const std::vector<double>& g) -> std::optional<optimizer::Behaviour> {
    const double f = -(g[0] - 0.3) * (g[0] - 0.3) - (g[1] - 0.8) * (g[1] - 0.8);
    if (evaluated) {
      const std::lock_guard<std::mutex> guard(*lock);
      evaluated->push_back({g, f});
    }
    return optimizer::Behaviour{f, g};
  };
  p.random = [](core::Rng& rng) { return std::vector<double>{rng.uniform(), rng.uniform()}; };
  p.mutate = [](std::vector<double>& g, core::Rng& rng) {
    for (double& x : g) x = std::min(1.0, std::max(0.0, x + rng.uniform(-0.1, 0.1)));
  };
  return p;
}

TEST(MapElites, EachCellHoldsTheBestEvaluatedGenomeOfItsCell) {
  const optimizer::MapElitesParams params{{3, 4}, 600, 50, 25};
  std::vector<std::pair<std::vector<double>, double>> evaluated;
  std::mutex lock;
  const auto map = optimizer::map_elites(params, toy_problem(&evaluated, &lock), 7);
  ASSERT_EQ(evaluated.size(), 600u);
  EXPECT_EQ(map.cell_count(), 12u);
  EXPECT_EQ(map.filled().size(), 12u);  // 600 evaluations fill 12 cells
  std::map<std::size_t, double> best;
  for (const auto& [genome, fitness] : evaluated) {
    const std::size_t cell = map.cell_of(genome);
    best[cell] = best.contains(cell) ? std::max(best[cell], fitness) : fitness;
  }
  for (std::size_t cell : map.filled()) {
    EXPECT_EQ(map.cell_of(map.cell(cell)->behaviour.descriptor), cell);
    EXPECT_EQ(map.cell(cell)->behaviour.fitness, best.at(cell));
  }
  // Nearest-bin rule: 3 bins are {0, 0.5, 1}, so 0.74 falls in bin 1 and 0.76 in bin 2.
  EXPECT_EQ(map.cell_of({0.74, 0.0}), 1u * 4);
  EXPECT_EQ(map.cell_of({0.76, 1.0}), 2u * 4 + 3);
}

TEST(MapElites, TheSeedFixesTheMapWhateverTheThreads) {
  const optimizer::MapElitesParams params{{5, 5}, 400, 40, 20};
  auto genomes = [&](long long threads) {
    const core::ThreadCap cap(threads);
    const auto map = optimizer::map_elites(params, toy_problem(nullptr, nullptr), 11);
    std::vector<std::vector<double>> cells;
    for (std::size_t c : map.filled()) cells.push_back(map.cell(c)->genome);
    return cells;
  };
  EXPECT_EQ(genomes(1), genomes(2));
  EXPECT_THROW(optimizer::validate(optimizer::MapElitesParams{{5, 1}, 10, 1, 1}), core::InputError);
}

TEST(Ite, DutyFactorsAreEachFootsShareOfContactSteps) {
  const std::vector<double> contacts = {1, 1, 0, 0, /* foot 2 */ 1, 1, 1, 1, /* foot 3 */ 0,
                                        0, 0, 1};
  EXPECT_EQ(ite::duty_factors(contacts, 3), (std::vector<double>{0.5, 1.0, 0.25}));
  EXPECT_THROW(ite::duty_factors(contacts, 5), core::InputError);
}

// A robot whose performance is a fixed table of the map's entries.
class TableRobot final : public adaptation::Robot {
 public:
  TableRobot(const std::vector<ite::MapEntry>& map, std::vector<double> performance)
      : map_(map), performance_(std::move(performance)) {}
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t) override {
    for (std::size_t i = 0; i < map_.size(); ++i)
      if (std::equal(p.begin(), p.end(), map_[i].parameters.begin())) {
        tried.push_back(i);
        return {.performance = performance_[i], .duration = 1.0};
      }
    throw std::logic_error("not a map entry");
  }
  std::vector<std::size_t> tried;

 private:
  const std::vector<ite::MapEntry>& map_;
  std::vector<double> performance_;
};

std::vector<ite::MapEntry> line_map() {
  std::vector<ite::MapEntry> map;
  for (int i = 0; i < 5; ++i)  // descriptors 0, 0.25, ..., 1; self-model performance 0.1 .. 0.5
    map.push_back({{i / 4.0}, 0.1 * (i + 1), {i / 4.0}});
  return map;
}

TEST(Mboa, StopsAtItsFirstTrialWhenTheRobotIsTheSelfModel) {
  const auto map = line_map();
  TableRobot robot(map, {0.1, 0.2, 0.3, 0.4, 0.5});
  const ite::MboaResult r = ite::mboa({}, map, robot);
  ASSERT_EQ(r.trials.size(), 1u);  // the best of the map is 0.5, measured 0.5 >= 0.9 * 0.5
  EXPECT_EQ(robot.tried, (std::vector<std::size_t>{4}));
  EXPECT_EQ(r.stopped, ite::StopReason::reached_fraction);
  EXPECT_EQ(r.best_trial, 1u);
}

TEST(Mboa, LearnsAwayFromAFailedRegionAndStopsByItsRule) {
  const auto map = line_map();
  // The high end of the map fails on this robot; the low end works as predicted. Simulated by
  // hand (plain Python, the same GP: Matern 5/2, l 0.4, s2 1, n2 0.001, kappa 0.05): entry 4
  // first (largest prior, 0.5 + 0.05); measuring 0 there pulls entries 3 and 2 down to 0.024
  // and 0.105, so the UCB picks entry 1 (0.116 + 0.049); its 0.2 is >= 0.9 x 0.1999, the
  // largest prediction after it.
  TableRobot robot(map, {0.1, 0.2, 0.3, 0.0, 0.0});
  const ite::MboaResult r = ite::mboa({}, map, robot);
  EXPECT_EQ(robot.tried, (std::vector<std::size_t>{4, 1}));
  EXPECT_EQ(r.stopped, ite::StopReason::reached_fraction);
  EXPECT_EQ(r.best_trial, 2u);
  EXPECT_DOUBLE_EQ(*r.best_measured, 0.2);
  EXPECT_NEAR(r.trials[1].predicted, 0.1166046, 1e-6);  // 0.2 - 0.5 k(0.25, 1) / 1.001
}

TEST(Mboa, RunsToItsTrialLimitWhenNothingReachesTheFraction) {
  const auto map = line_map();
  TableRobot robot(map, {0, 0, 0, 0, 0});  // 0 never reaches 0.9 of a positive prediction
  ite::MboaParams params;
  params.max_trials = 3;
  const ite::MboaResult r = ite::mboa(params, map, robot);
  EXPECT_EQ(robot.tried, (std::vector<std::size_t>{4, 1, 2}));
  EXPECT_EQ(r.stopped, ite::StopReason::max_trials);
  params.stop_fraction = 1.5;
  EXPECT_THROW(ite::mboa(params, map, robot), core::InputError);
  EXPECT_THROW(ite::mboa({}, {}, robot), core::InputError);
}

// One trial at a time, as an opening runs it: the same proposals as the loop's, none once it
// stopped, and a trial learned after that is a programming error.
TEST(Mboa, OneTrialAtATimeProposesWhatTheLoopTries) {
  const auto map = line_map();
  const std::vector<double> performance = {0.1, 0.2, 0.3, 0.0, 0.0};
  ite::Mboa search({}, map);
  EXPECT_FALSE(search.stopped());
  std::vector<std::size_t> proposed;
  while (const std::optional<ite::MboaTrial> t = search.next()) {
    proposed.push_back(t->entry);
    search.learn({.performance = performance[t->entry], .duration = 1.0});
  }
  EXPECT_EQ(proposed, (std::vector<std::size_t>{4, 1}));
  EXPECT_EQ(search.stopped(), ite::StopReason::reached_fraction);
  EXPECT_EQ(search.trials().size(), 2u);
  EXPECT_THROW(search.learn({.performance = 0.1, .duration = 1.0}), std::logic_error);
}

class IteAdaptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        fmt::format("tres-ite-{}-{}",
                    ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

class CrashingRobot final : public adaptation::Robot {
 public:
  CrashingRobot(adaptation::Robot& inner, std::size_t limit) : inner_(&inner), limit_(limit) {}
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    if (calls_++ >= limit_) throw std::runtime_error("simulated crash");
    return inner_->trial(p, id);
  }

 private:
  adaptation::Robot* inner_;
  std::size_t limit_, calls_ = 0;
};

TEST_F(IteAdaptTest, ATinyMapRunsAndResumesToTheUninterruptedResult) {
  experiments::IteMapOptions mo;
  mo.platform = "hexapod";
  mo.evaluations = 120;
  mo.batch = 40;
  const harness::IteMapFile made = experiments::compute_ite_map(mo, nullptr);
  EXPECT_EQ(made.cells, 15625u);
  ASSERT_GT(made.entries.size(), 10u);
  const fs::path map_path = root_ / "map.json";
  std::ofstream(map_path) << harness::ite_map_json(made).dump();
  const harness::IteMapFile read =
      harness::read_ite_map(map_path.string(), hexapod::hexapod_platform());
  EXPECT_EQ(read.entries.size(), made.entries.size());
  EXPECT_EQ(read.entries[3].parameters, made.entries[3].parameters);

  harness::AdaptOptions o;
  o.algorithm = "ite";
  o.damage = "C";
  o.seed = 2;
  o.set("--map", map_path.string());
  o.out = (root_ / "whole").string();
  harness::AdaptHooks quiet;
  quiet.progress = nullptr;
  const harness::AdaptOutcome whole = harness::run_adapt(o, quiet);
  const std::size_t trials = whole.result["trials"];
  ASSERT_GE(trials, 1u);
  ASSERT_LE(trials, 20u);
  // The best-so-far record ends at the result, with its ground truth.
  const json& best = whole.result["best_so_far"];
  ASSERT_FALSE(best.empty());
  EXPECT_EQ(best.back()["trial_id"], whole.result["best_trial"]);
  EXPECT_EQ(best.back()["true_displacement"], whole.result["true_displacement"]);

  if (trials < 2) GTEST_SKIP() << "M-BOA stopped at its first trial: nothing to resume";
  o.out = (root_ / "stopped").string();
  harness::AdaptHooks crash = quiet;
  crash.decorate_robot = [](adaptation::Robot& inner) {
    return std::make_unique<CrashingRobot>(inner, 1);
  };
  EXPECT_THROW(harness::run_adapt(o, crash), std::runtime_error);
  harness::AdaptOptions resume;
  resume.resume = (root_ / "stopped").string();
  const harness::AdaptOutcome resumed = harness::run_adapt(resume, quiet);
  EXPECT_EQ(resumed.replayed, 1u);
  json a = whole.result, b = resumed.result;
  for (const char* field : harness::kTimingFields) a.erase(field), b.erase(field);
  EXPECT_EQ(a, b);

  // A changed map is refused on resume.
  o.out = (root_ / "changed").string();
  EXPECT_THROW(harness::run_adapt(o, crash), std::runtime_error);
  std::ofstream(map_path, std::ios::app) << " ";
  resume.resume = (root_ / "changed").string();
  EXPECT_THROW(harness::run_adapt(resume, quiet), core::InputError);
}

}  // namespace
}  // namespace tres
