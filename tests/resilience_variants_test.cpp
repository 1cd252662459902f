// T-Resilience's named variants on a toy problem (the self-model says every parameter helps;
// on the robot parameter 0 hurts): Variant{} is the paper's algorithm, chosen transfers start
// from the best F_self and never repeat a controller, lost trials are learned, the early stop
// ends the run by its rule. And a variant's run through the harness resumes to the
// uninterrupted result, the recommended algorithm's after its self-model moved.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "harness/adapt.hpp"
#include "regression/gaussian_process.hpp"
#include "resilience/t_resilience.hpp"

namespace tres::resilience {
namespace {

constexpr std::size_t kParameters = 6;

class ToySelfModel : public adaptation::SelfModel {
 public:
  std::size_t parameter_count() const override { return kParameters; }
  std::optional<adaptation::Prediction> predict(std::span<const double> p) const override {
    return adaptation::Prediction{.performance = 0.1 * std::accumulate(p.begin(), p.end(), 0.0),
                                  .descriptor = {p.begin(), p.end()}};
  }
};

class ToyRobot : public adaptation::Robot {
 public:
  bool always_lost = false;
  double parameter0_weight = -2.0;  // the self-model says +1
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t) override {
    if (always_lost) return {.lost_reason = "lost", .duration = 13.0};
    return {.performance =
                0.1 * (std::accumulate(p.begin(), p.end(), 0.0) + (parameter0_weight - 1) * p[0]),
            .duration = 13.0};
  }
};

Params small() {
  Params p;
  p.population = 20;
  p.generations = 60;
  p.transfer_every = 5;  // 12 + 1 trials
  return p;
}

Result run_variant_toy(const Variant& v, ToyRobot& robot, std::uint64_t seed = 3) {
  ToySelfModel self_model;
  regression::GaussianProcess gp;
  return run_variant(small(), v, self_model, robot, gp, seed);
}

TEST(TResilienceVariants, NoSwitchIsThePapersAlgorithm) {
  ToySelfModel self_model;
  ToyRobot a, b;
  regression::GaussianProcess gp_a, gp_b;
  const Result paper = run(small(), self_model, a, gp_a, 5);
  const Result variant = run_variant(small(), Variant{}, self_model, b, gp_b, 5);
  ASSERT_EQ(paper.transfers.size(), variant.transfers.size());
  for (std::size_t i = 0; i < paper.transfers.size(); ++i)
    EXPECT_EQ(paper.transfers[i].parameters, variant.transfers[i].parameters) << i;
  EXPECT_EQ(paper.best, variant.best);
}

TEST(TResilienceVariants, ChosenTransfersStartAtTheBestSelfPerformanceAndNeverRepeat) {
  Variant v;
  v.chosen_transfers = true;
  ToyRobot robot;
  const Result r = run_variant_toy(v, robot);
  ASSERT_EQ(r.transfers.size(), planned_trials(small()));
  std::set<adaptation::Parameters> tried;
  for (const Transfer& t : r.transfers) {
    if (!t.final_choice) {
      EXPECT_TRUE(tried.insert(t.parameters).second) << t.trial_id;
    }
  }
  // Trial 1, before any measurement, is the initial population's best F_self: no other trial
  // before the first learning can beat it in the self-model.
  EXPECT_FALSE(r.transfers[0].predicted_discrepancy.has_value());
  ASSERT_TRUE(r.best_measured);
  EXPECT_LE(r.best[0], 0.25);  // it learned that parameter 0 hurts
  EXPECT_GT(*r.best_measured, 0.35);
}

TEST(TResilienceVariants, LostTrialsAreLearnedWhenAsked) {
  ToyRobot robot;
  robot.always_lost = true;
  Variant v;
  v.chosen_transfers = true;
  const Result discarded = run_variant_toy(v, robot);
  for (const Transfer& t : discarded.transfers) EXPECT_FALSE(t.predicted_discrepancy);
  v.learn_lost_trials = true;
  const Result learned = run_variant_toy(v, robot);
  EXPECT_FALSE(learned.transfers[0].predicted_discrepancy);
  for (std::size_t i = 1; i < learned.transfers.size(); ++i)
    EXPECT_TRUE(learned.transfers[i].predicted_discrepancy) << i;
}

TEST(TResilienceVariants, EarlyStopEndsTheRunByItsRule) {
  ToyRobot robot;
  robot.parameter0_weight = 1.0;  // the robot is its self-model: the first trial is as good
  Variant v;
  v.chosen_transfers = true;
  v.stop_fraction = 0.9;
  const Result r = run_variant_toy(v, robot);
  ASSERT_EQ(r.transfers.size(), 1u);  // measured F_self >= 0.9 x the best F_self in the population
  EXPECT_TRUE(r.stopped_early);
  EXPECT_FALSE(r.transfers[0].final_choice);
  // On the damaged toy robot the first trials lose parameter 0's share, so it goes on longer.
  ToyRobot damaged;
  const Result longer = run_variant_toy(v, damaged);
  EXPECT_GT(longer.transfers.size(), 1u);
}

// An opening of three fixed controllers: they are the first trials, each answer reaches it, and
// T-Resilience's own choices make the rest of the same budget.
class ScriptedOpening final : public Opening {
 public:
  std::vector<adaptation::Parameters> controllers;
  std::vector<adaptation::Measurement> learned;
  std::optional<adaptation::Parameters> next() override {
    if (learned.size() >= controllers.size()) return std::nullopt;
    return controllers[learned.size()];
  }
  void learn(const adaptation::Measurement& m) override { learned.push_back(m); }
};

TEST(TResilienceVariants, AnOpeningChoosesTheFirstTrialsThenTheSearchGoesOn) {
  ScriptedOpening opening;
  opening.controllers = {{0, 0, 0, 0, 0, 0}, {1, 0, 0.25, 0, 0, 1}, {0.5, 0.5, 0.5, 0.5, 0, 0}};
  Variant v;
  v.chosen_transfers = true;
  v.learn_lost_trials = true;
  ToySelfModel self_model;
  ToyRobot robot;
  regression::GaussianProcess gp;
  const Result r = run_variant(small(), v, self_model, robot, gp, 3, nullptr, {}, &opening);
  ASSERT_EQ(r.transfers.size(), planned_trials(small()));
  ASSERT_EQ(opening.learned.size(), 3u);
  for (std::size_t i = 0; i < r.transfers.size(); ++i) {
    const Transfer& t = r.transfers[i];
    EXPECT_EQ(t.opening, i < 3) << i;
    if (i >= 3) continue;
    EXPECT_EQ(t.parameters, opening.controllers[i]);
    EXPECT_EQ(opening.learned[i].performance, t.measurement.performance);
  }
  // The search learned the opening's trials: the first of its own has a predicted discrepancy.
  EXPECT_TRUE(r.transfers[3].predicted_discrepancy);
  // A controller off the grid of levels (0, 0.25, ..., 1) is refused, saying so.
  ScriptedOpening off_grid;
  off_grid.controllers = {{0.3, 0, 0, 0, 0, 0}};
  ToyRobot other;
  regression::GaussianProcess gp2;
  EXPECT_THROW(run_variant(small(), v, self_model, other, gp2, 3, nullptr, {}, &off_grid),
               core::InputError);
}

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

// Runs `o` whole, then again stopped by a crash after `crash_after` trials and resumed; expects
// the same result.json but for timing, and returns the whole run's.
nlohmann::json expect_resumes_to_the_uninterrupted_result(harness::AdaptOptions o,
                                                          std::size_t crash_after,
                                                          const std::filesystem::path& root) {
  harness::AdaptHooks quiet;
  quiet.progress = nullptr;
  o.out = (root / "whole").string();
  const harness::AdaptOutcome whole = harness::run_adapt(o, quiet);
  o.out = (root / "stopped").string();
  harness::AdaptHooks crash = quiet;
  crash.decorate_robot = [crash_after](adaptation::Robot& inner) {
    return std::make_unique<CrashingRobot>(inner, crash_after);
  };
  EXPECT_THROW(harness::run_adapt(o, crash), std::runtime_error);
  harness::AdaptOptions resume;
  resume.resume = (root / "stopped").string();
  const harness::AdaptOutcome resumed = harness::run_adapt(resume, quiet);
  EXPECT_EQ(resumed.replayed, crash_after);
  nlohmann::json a = whole.result, b = resumed.result;
  for (const char* field : harness::kTimingFields) a.erase(field), b.erase(field);
  EXPECT_EQ(a, b);
  return whole.result;
}

std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / fmt::format("tres-variant-{}-{}", name, ::getpid());
  std::filesystem::remove_all(root);
  return root;
}

class VariantResume : public ::testing::TestWithParam<const char*> {};

TEST_P(VariantResume, ARunResumesToTheUninterruptedResult) {
  const std::filesystem::path root = fresh_directory(GetParam());
  harness::AdaptOptions o;
  o.algorithm = GetParam();
  o.damage = "D";
  o.seed = 4;
  o.set("--population", 8);
  o.set("--generations", 12);
  o.set("--transfer-every", 4);
  const nlohmann::json whole = expect_resumes_to_the_uninterrupted_result(o, 2, root);
  EXPECT_EQ(whole["trials"], 4u);
  EXPECT_EQ(whole["stopped_early"], false);
  // config.json's variant survives a round trip.
  const nlohmann::json written = harness::config_json(harness::new_run_config(o));
  const nlohmann::json config = harness::config_json(
      harness::config_from_json(nlohmann::json::parse(written.dump()), "config"));
  EXPECT_EQ(config, written);
  EXPECT_EQ(config["variant"]["learn_lost_trials"], true);
  EXPECT_EQ(config["regression"]["type"], "gaussian-process");
  std::filesystem::remove_all(root);
}

// The recommended algorithm, stopped after its self-model moved: the resumed run derives the
// same move from the journal's trials and goes on to the same result.
TEST(UpdateResume, ARunStoppedAfterItsModelMovedResumesToTheUninterruptedResult) {
  const std::filesystem::path root = fresh_directory("update-moved");
  harness::AdaptOptions o;
  o.algorithm = "t-resilience-update";
  o.damage = "D";
  o.seed = 1;  // moves to lose:2 after trial 3, then once more after trial 6 (measured)
  o.set("--population", 8);
  o.set("--generations", 40);
  o.set("--transfer-every", 4);
  constexpr std::size_t kCrashAfter = 7;
  const nlohmann::json whole = expect_resumes_to_the_uninterrupted_result(o, kCrashAfter, root);
  ASSERT_FALSE(whole["model_updates"].empty());
  EXPECT_LE(whole["model_updates"][0]["after_trial"].get<std::size_t>(), kCrashAfter);
  std::filesystem::remove_all(root);
}

std::vector<nlohmann::json> journal_trials(const std::filesystem::path& run) {
  std::ifstream in(run / "trials.jsonl");
  std::vector<nlohmann::json> trials;
  for (std::string line; std::getline(in, line);) trials.push_back(nlohmann::json::parse(line));
  return trials;
}

// t-resilience-ite's first trials are the ones IT&E makes on the same robot, as many as IT&E
// makes before its stop rule; the search's own follow, to the same budget.
TEST(IteOpening, TheFirstTrialsAreThoseOfIte) {
  const std::filesystem::path root = fresh_directory("ite-opening");
  harness::AdaptHooks quiet;
  quiet.progress = nullptr;
  harness::AdaptOptions o;
  o.damage = "E";
  o.seed = 4;
  o.algorithm = "ite";
  o.out = (root / "ite").string();
  const harness::AdaptOutcome ite = harness::run_adapt(o, quiet);
  o.algorithm = "t-resilience-ite";
  o.out = (root / "opened").string();
  o.set("--population", 8);
  o.set("--generations", 40);
  o.set("--transfer-every", 4);
  const harness::AdaptOutcome opened = harness::run_adapt(o, quiet);
  const std::size_t ite_trials = ite.result["trials"].get<std::size_t>();
  ASSERT_EQ(opened.result["opening_trials"].get<std::size_t>(), ite_trials);
  EXPECT_EQ(opened.result["trials"], 11u);
  const std::vector<nlohmann::json> a = journal_trials(root / "ite"),
                                    b = journal_trials(root / "opened");
  ASSERT_EQ(a.size(), ite_trials);
  for (std::size_t i = 0; i < ite_trials; ++i)
    EXPECT_EQ(a[i]["parameters"], b[i]["parameters"]) << i;
  EXPECT_EQ(b.size(), 11u);
  std::filesystem::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(TResilienceVariants, VariantResume,
                         ::testing::Values("t-resilience-lost", "t-resilience-update",
                                           "t-resilience-loss-update", "t-resilience-ite"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace tres::resilience
