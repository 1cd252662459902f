// tres adapt with every algorithm: exact trial budgets per --budget, a complete run directory
// and result.json for each, resume of a local search, option errors, the predefined
// controllers' learning and the appendix-E command on tiny presets.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "adaptation/self_model_robot.hpp"
#include "baselines/local_search.hpp"
#include "baselines/policy_gradient.hpp"
#include "core/error.hpp"
#include "experiments/appendix_e.hpp"
#include "experiments/predefined.hpp"
#include "harness/adapt.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/algorithms/controllers.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "hexapod/simulated_robot.hpp"

namespace tres::harness {
using namespace experiments;
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}
std::size_t line_count(const fs::path& path) {
  std::istringstream text(read_text(path));
  std::size_t n = 0;
  for (std::string line; std::getline(text, line);) ++n;
  return n;
}
json read_json(const fs::path& path) {
  return json::parse(read_text(path));
}
json without_timing(json result) {
  for (const char* field : kTimingFields) result.erase(field);
  return result;
}

class CrashingRobot final : public adaptation::Robot {
 public:
  CrashingRobot(adaptation::Robot& inner, std::size_t limit) : inner_(&inner), limit_(limit) {}
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    if (calls_ >= limit_) throw std::runtime_error("simulated crash");
    ++calls_;
    return inner_->trial(p, id);
  }

 private:
  adaptation::Robot* inner_;
  std::size_t limit_, calls_ = 0;
};

class CrashingActionRobot final : public adaptation::ActionRobot {
 public:
  CrashingActionRobot(adaptation::ActionRobot& inner, std::size_t limit)
      : inner_(&inner), limit_(limit) {}
  std::size_t action_count() const override { return inner_->action_count(); }
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t id) override {
    if (calls_ >= limit_) throw std::runtime_error("simulated crash");
    ++calls_;
    return inner_->act(action, id);
  }

 private:
  adaptation::ActionRobot* inner_;
  std::size_t limit_, calls_ = 0;
};

AdaptHooks quiet() {
  AdaptHooks hooks;
  hooks.progress = nullptr;
  return hooks;
}

class AdaptAlgorithmsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        fmt::format("tres-algorithms-{}-{}",
                    ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  AdaptOptions options(const std::string& algorithm, const std::string& name) const {
    AdaptOptions o;
    o.algorithm = algorithm;
    o.damage = "C";
    o.seed = 3;
    o.out = (root_ / name).string();
    return o;
  }
  // A predefined-controllers file with the reference gait and one other controller.
  fs::path controllers_file() const {
    json file;
    file["learned_on"] = "lose:1+lose:4";
    file["controllers"] = json::array();
    file["controllers"].push_back(
        {{"controller", hexapod::hexapod_platform().reference_controller()}});
    file["controllers"].push_back({{"controller", std::vector<double>(24, 0.5)}});
    const fs::path path = root_ / "predefined.json";
    std::ofstream(path) << file.dump();
    return path;
  }

  // A run of `algorithm` on case C, in root_/NAME, as small as its declarations allow and
  // still making at least two trials: every whole-number option at max(its minimum, 2), a
  // quick preset, a small controllers file, and the time budget (self-modeling's 11 actions).
  AdaptOptions small_run(const Algorithm& algorithm) const {
    AdaptOptions o = options(algorithm.name, algorithm.name);
    if (algorithm.budget_variants) o.budget = "time";
    for (const AlgorithmOption& option : algorithm.options) {
      const std::string flag = option.flag;
      if (!option.text)
        o.set(flag, std::max(option.minimum, 2LL));
      else if (flag == "--preset")
        o.set(flag, "quick");
      else if (flag == "--controllers")
        o.set(flag, controllers_file().string());
    }
    return o;
  }

  fs::path root_;
};

TEST_F(AdaptAlgorithmsTest, TrialBudgetsAreTable5s) {
  auto planned = [&](const std::string& algorithm, const std::string& budget) {
    AdaptOptions o = options(algorithm, "unused");
    o.budget = budget;
    if (algorithm == "predefined") o.set("--controllers", controllers_file().string());
    return planned_trials(new_run_config(o));
  };
  EXPECT_EQ(planned("t-resilience", "tests"), 26u);
  EXPECT_EQ(planned("t-resilience", "time"), 26u);
  EXPECT_EQ(planned("local-search", "tests"), 25u);
  EXPECT_EQ(planned("local-search", "time"), 50u);
  EXPECT_EQ(planned("policy-gradient", "tests"), 30u);
  EXPECT_EQ(planned("policy-gradient", "time"), 60u);
  EXPECT_EQ(planned("self-modeling", "tests"), 26u);  // 25 actions, then one gait trial
  EXPECT_EQ(planned("self-modeling", "time"), 12u);
  EXPECT_EQ(planned("reference", "tests"), 1u);
  EXPECT_EQ(planned("predefined", "time"), 2u);
  EXPECT_FALSE(fs::exists(root_ / "unused"));
}

// Every algorithm of the registry, each at small sizes: a complete run directory and
// result.json, the result being the best trial journaled.
TEST_F(AdaptAlgorithmsTest, EveryAlgorithmWritesACompleteRun) {
  ASSERT_GE(algorithms().size(), 14u);
  for (const Algorithm& algorithm : algorithms()) {
    SCOPED_TRACE(algorithm.name);
    const AdaptOptions o = small_run(algorithm);
    const AdaptOutcome outcome = run_adapt(o, quiet());
    const fs::path dir = outcome.directory;
    const json result = read_json(dir / "result.json");
    EXPECT_EQ(result, outcome.result);
    for (const char* field :
         {"algorithm", "damage", "seed", "budget", "trials", "planned_trials", "robot_time_s",
          "compute_time_s", "controller", "best_trial", "measured_displacement",
          "true_displacement", "reference_true_displacement", "tres_version", "wall_time_s",
          "finished"})
      EXPECT_TRUE(result.contains(field)) << field;
    EXPECT_EQ(result["algorithm"], algorithm.name);
    EXPECT_EQ(result["budget"], o.budget.value_or("tests"));
    const std::size_t trials = result["trials"], planned = result["planned_trials"];
    EXPECT_GE(trials, 1u);
    // Only an algorithm with a stopping rule makes fewer trials than it planned.
    if (!result.contains("stopped") && !result.value("stopped_early", false)) {
      EXPECT_EQ(trials, planned);
    }
    EXPECT_LE(trials, planned);
    // Every trial is journaled: gait trials in trials.jsonl, one-leg actions in actions.jsonl.
    const std::size_t gait_trials = line_count(dir / "trials.jsonl");
    EXPECT_EQ(gait_trials + (algorithm.one_leg_actions ? line_count(dir / "actions.jsonl") : 0),
              trials);
    EXPECT_EQ(outcome.recorded, gait_trials);
    if (!algorithm.one_leg_actions) {  // one-leg actions take their own robot time
      EXPECT_DOUBLE_EQ(result["robot_time_s"].get<double>(), trials * 13.0);
    }
    EXPECT_NEAR(result["reference_true_displacement"].get<double>(), 0.112, 0.005);  // Table 2
    // The result is the best measured trial, as journaled.
    std::istringstream journal(read_text(dir / "trials.jsonl"));
    bool found = false;
    for (std::string line; std::getline(journal, line);) {
      const json trial = json::parse(line);
      if (trial["trial_id"] != result["best_trial"]) continue;
      found = true;
      EXPECT_EQ(trial["parameters"], result["controller"]);
      EXPECT_EQ(trial["performance"], result["measured_displacement"]);
    }
    EXPECT_TRUE(found) << "the best trial is not in trials.jsonl";
    const json config = read_json(dir / "config.json");
    EXPECT_EQ(config["algorithm"], algorithm.name);
    EXPECT_EQ(config["planned_trials"], planned);
    EXPECT_EQ(config_from_json(config, "config.json").algorithm, algorithm.name);
  }
  // The reference run is the reference gait, and its ground truth is the reference's.
  const json reference = read_json(root_ / "reference" / "result.json");
  EXPECT_EQ(reference["controller"], json(hexapod::hexapod_platform().reference_controller()));
  EXPECT_EQ(reference["true_displacement"], reference["reference_true_displacement"]);
  // Every predefined candidate has its ground truth (the report's Fig. 11): the chosen one's is
  // the result's, the reference gait's (the file's first) the reference's.
  const json predefined = read_json(root_ / "predefined" / "result.json");
  ASSERT_EQ(predefined["candidates"].size(), 2u);
  const json& chosen = predefined["candidates"][predefined["best_trial"].get<int>() - 1];
  EXPECT_EQ(chosen["true_displacement"], predefined["true_displacement"]);
  EXPECT_EQ(predefined["candidates"][0]["controller"],
            json(hexapod::hexapod_platform().reference_controller()));
  EXPECT_EQ(predefined["candidates"][0]["true_displacement"],
            predefined["reference_true_displacement"]);
  // ... and on the robot the file says they were learned for.
  hexapod::GroundTruthLog learned_for;
  hexapod::SimulatedRobot(hexapod::paper_hexapod(), hexapod::parse_damage("lose:1+lose:4"), 1,
                          learned_for)
      .run(hexapod::reference_gait(), 1);
  EXPECT_EQ(predefined["candidates"][0]["learned_true_displacement"],
            std::get<hexapod::Rollout>(learned_for.last().outcome).x_displacement);
  EXPECT_NE(predefined["candidates"][0]["learned_true_displacement"],
            predefined["candidates"][0]["true_displacement"]);
  EXPECT_EQ(read_json(root_ / "policy-gradient" / "result.json")["iterations"].size(), 2u);
  // Only T-Resilience's family writes its generations and final front.
  for (const Algorithm& algorithm : algorithms()) {
    const bool family = std::string(algorithm.name).starts_with("t-resilience");
    EXPECT_EQ(fs::exists(root_ / algorithm.name / "generations.csv"), family) << algorithm.name;
    EXPECT_EQ(fs::exists(root_ / algorithm.name / "pareto.json"), family) << algorithm.name;
  }
}

TEST_F(AdaptAlgorithmsTest, SelfModelingRunsItsActionsThenOneGaitTrialAndResumes) {
  AdaptOptions o = options("self-modeling", "sm");
  o.budget = "time";  // 11 actions
  o.set("--preset", "quick");
  EXPECT_EQ(planned_trials(new_run_config(o)), 12u);
  const AdaptOutcome outcome = run_adapt(o, quiet());
  const json result = read_json(outcome.directory / "result.json");
  EXPECT_EQ(result["trials"], 12);
  EXPECT_EQ(result["action_trials"], 11);
  EXPECT_EQ(result["gait_trials"], 1);
  EXPECT_EQ(result["actions"].size(), 11u);
  EXPECT_EQ(line_count(outcome.directory / "trials.jsonl"), 1u);  // the gait trial
  EXPECT_EQ(line_count(outcome.directory / "actions.jsonl"), 11u);
  EXPECT_EQ(result["best_trial"], 1);
  EXPECT_TRUE(result["true_displacement"].is_number());
  const json truth = read_json(outcome.directory / "ground_truth.json");
  EXPECT_EQ(truth["chosen"]["true_displacement"], result["true_displacement"]);
  EXPECT_EQ(truth["reference"]["trajectory"].size(), 100u);

  // Stopped after 4 actions, resumed: the robot does only the 7 others, the result is the same.
  o.out = (root_ / "stopped").string();
  AdaptHooks crash = quiet();
  crash.decorate_action_robot = [](adaptation::ActionRobot& inner) {
    return std::make_unique<CrashingActionRobot>(inner, 4);
  };
  EXPECT_THROW(run_adapt(o, crash), std::runtime_error);
  EXPECT_EQ(line_count(root_ / "stopped" / "actions.jsonl"), 4u);
  AdaptOptions resume;
  resume.resume = o.out;
  char* printed = nullptr;
  std::size_t printed_size = 0;
  AdaptHooks shown;
  shown.progress = open_memstream(&printed, &printed_size);
  const AdaptOutcome resumed = run_adapt(resume, shown);
  std::fclose(shown.progress);
  const std::string progress(printed, printed_size);
  std::free(printed);
  EXPECT_EQ(resumed.actions_replayed, 4u);
  EXPECT_EQ(resumed.actions_recorded, 7u);
  EXPECT_EQ(without_timing(resumed.result), without_timing(outcome.result));
  // The progress says which actions came from the journal: 1-4, not 5.
  auto action_line = [&](int id) {
    const std::size_t at = progress.find(fmt::format("action {:2} after", id));
    return at == std::string::npos ? std::string()
                                   : progress.substr(at, progress.find('\n', at) - at);
  };
  EXPECT_NE(action_line(4).find("(from journal)"), std::string::npos) << progress;
  EXPECT_FALSE(action_line(5).empty()) << progress;
  EXPECT_EQ(action_line(5).find("(from journal)"), std::string::npos) << action_line(5);
}

TEST_F(AdaptAlgorithmsTest, ResumedLocalSearchGivesTheUninterruptedResult) {
  AdaptOptions o = options("local-search", "whole");
  o.set("--trials", 4);
  const AdaptOutcome whole = run_adapt(o, quiet());
  o.out = (root_ / "stopped").string();
  AdaptHooks crash = quiet();
  crash.decorate_robot = [](adaptation::Robot& inner) {
    return std::make_unique<CrashingRobot>(inner, 2);
  };
  EXPECT_THROW(run_adapt(o, crash), std::runtime_error);
  EXPECT_EQ(line_count(root_ / "stopped" / "trials.jsonl"), 2u);
  AdaptOptions resume;
  resume.resume = (root_ / "stopped").string();
  const AdaptOutcome resumed = run_adapt(resume, quiet());
  EXPECT_EQ(resumed.replayed, 2u);
  EXPECT_EQ(resumed.recorded, 2u);
  EXPECT_EQ(without_timing(resumed.result), without_timing(whole.result));
}

TEST_F(AdaptAlgorithmsTest, BadOptionsAreClearErrors) {
  auto refused = [&](AdaptOptions o, const std::string& expected) {
    try {
      run_adapt(o, quiet());
      ADD_FAILURE() << "accepted; expected an error about " << expected;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused(options("map-elites", "bad"), "--algorithm 'map-elites' is not an algorithm");
  AdaptOptions o = options("local-search", "bad");
  o.budget = "fast";
  refused(o, "--budget 'fast'");
  o = options("local-search", "bad");
  o.set("--population", 20);
  refused(o,
          "--population applies to --algorithm t-resilience, t-resilience-gp, "
          "t-resilience-chosen, t-resilience-lost, t-resilience-stop, t-resilience-loss, "
          "t-resilience-update, t-resilience-ite, t-resilience-loss-update only");
  o = options("t-resilience-update", "bad");
  o.set("--map", std::string("data/ite-map-hexapod.json"));
  refused(o, "--map applies to --algorithm ite, t-resilience-ite only");
  o = options("t-resilience", "bad");
  o.set("--trials", 20);
  refused(o, "--trials applies to --algorithm local-search only");
  o = options("local-search", "bad");
  o.set("--trials", 0);
  refused(o, "--trials must be at least 1");
  o = options("policy-gradient", "bad");
  o.set("--perturbations", 0);
  refused(o, "--perturbations");
  o = options("predefined", "bad");
  o.set("--controllers", (root_ / "missing.json").string());
  refused(o, "tres predefined learn");
  std::ofstream(root_ / "broken.json") << R"({"controllers": [{"controller": [0.5, 2]}]})";
  o.set("--controllers", (root_ / "broken.json").string());
  refused(o, "controller 1");
  o = options("self-modeling", "bad");
  o.set("--trials", 5);
  refused(o, "--trials applies to --algorithm local-search only");
  o = options("self-modeling", "bad");
  o.set("--preset", "slow");
  refused(o, "--preset 'slow' is not a preset");
  o = options("ite", "bad");
  o.set("--map", (root_ / "no-map.json").string());
  refused(o, "make it with: tres ite-map");
  EXPECT_FALSE(fs::exists(root_ / "bad")) << "a refused run created its directory";
}

TEST_F(AdaptAlgorithmsTest, PredefinedLearningIsDeterministicAndFeedsTheAlgorithm) {
  PredefinedLearnOptions o;
  o.population = 4;
  o.generations = 2;
  o.transfer_every = 2;
  o.count = 2;
  const nlohmann::ordered_json file = learn_predefined(o, nullptr);
  EXPECT_EQ(file["learned_on"], "lose:1+lose:4");
  ASSERT_EQ(file["controllers"].size(), 2u);
  EXPECT_NE(file["controllers"][0]["seed"], file["controllers"][1]["seed"]);
  for (const auto& entry : file["controllers"]) {
    EXPECT_EQ(entry["controller"].size(), 24u);
    EXPECT_TRUE(entry.contains("true_displacement"));
  }
  const fs::path path = root_ / "learned.json";
  std::ofstream(path) << file.dump(2);
  EXPECT_EQ(read_controllers_file(hexapod::hexapod_platform(), path.string()).size(), 2u);
  o.count = 0;
  EXPECT_THROW(learn_predefined(o, nullptr), core::InputError);
}

TEST_F(AdaptAlgorithmsTest, AppendixEWritesItsTableAndKeepsFinishedRuns) {
  EXPECT_EQ(appendix_e_checkpoints(100000),
            (std::vector<long long>{25, 30, 50, 60, 1000, 20000, 100000}));
  EXPECT_EQ(appendix_e_checkpoints(40), (std::vector<long long>{25, 30, 40}));
  AppendixEOptions o;
  o.runs = 1;
  o.evaluations = 30;
  o.out = (root_ / "e").string();
  run_appendix_e(o, nullptr);
  const fs::path run = root_ / "e" / "runs" / "local-search-001.json";
  ASSERT_TRUE(fs::exists(run));
  ASSERT_TRUE(fs::exists(root_ / "e" / "runs" / "policy-gradient-001.json"));
  const json curve = read_json(run)["best_so_far"];
  EXPECT_LE(curve["25"].get<double>(), curve["30"].get<double>());  // best so far never drops
  EXPECT_EQ(read_json(run)["current"], curve) << "the local search's c is its best so far";
  const std::string before = read_text(run);
  run_appendix_e(o, nullptr);  // nothing left to run: the finished run is kept as it is
  EXPECT_EQ(read_text(run), before);
  const std::string csv = read_text(root_ / "e" / "appendix-e.csv");
  EXPECT_NE(csv.find("local-search,current,25,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("local-search,best_so_far,25,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("policy-gradient,current,30,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("policy-gradient,best_so_far,30,1,"), std::string::npos) << csv;
  o.evaluations = 31;  // other settings in the same directory are refused
  EXPECT_THROW(run_appendix_e(o, nullptr), core::InputError);
}

// A self-model whose prediction is a known linear function of six parameters.
class LinearModel final : public adaptation::SelfModel {
 public:
  std::size_t parameter_count() const override { return 6; }
  std::optional<adaptation::Prediction> predict(std::span<const double> p) const override {
    double f = 0;
    for (std::size_t j = 0; j < p.size(); ++j) f += (j % 2 == 0 ? 1.0 : -0.5) * p[j];
    return adaptation::Prediction{.performance = f};
  }
};

double performance(const adaptation::SelfModel& model, const adaptation::Parameters& c) {
  return model.predict(c)->performance;
}
double best_of_first(const baselines::Result& run, long long k) {
  double best = -1e9;
  for (long long i = 0; i < k; ++i)
    best = std::max(best, *run.trials[static_cast<std::size_t>(i)].measurement.performance);
  return best;
}

TEST(AppendixECurve, PolicyGradientsCurrentIsThePolicyAfterItsWholeIterations) {
  const LinearModel model;
  const std::vector<long long> checkpoints = {14, 15, 25, 30, 50, 60};
  const AppendixECurve curve = appendix_e_curve("policy-gradient", 60, 11, model, checkpoints);
  // The same run by hand: 4 iterations of 15 from the same seed.
  adaptation::SelfModelRobot robot(model);
  baselines::PolicyGradientParams params;
  params.iterations = 4;
  const baselines::PolicyGradientResult run = baselines::policy_gradient(params, 6, robot, 11);
  const auto& it = run.iterations;
  EXPECT_DOUBLE_EQ(*curve.current.at(14), performance(model, it[0].controller));  // random c
  EXPECT_DOUBLE_EQ(*curve.current.at(15), performance(model, it[0].updated));
  EXPECT_DOUBLE_EQ(*curve.current.at(25), performance(model, it[0].updated));
  EXPECT_DOUBLE_EQ(*curve.current.at(30), performance(model, it[1].updated));
  EXPECT_DOUBLE_EQ(*curve.current.at(50), performance(model, it[2].updated));
  EXPECT_DOUBLE_EQ(*curve.current.at(60), performance(model, it[3].updated));
  for (long long k : checkpoints)
    EXPECT_DOUBLE_EQ(*curve.best_so_far.at(k), best_of_first(run, k)) << k;
  // The two quantities differ here, both ways: neither can stand in for the other.
  EXPECT_LT(*curve.current.at(25), *curve.best_so_far.at(25));  // 1.625 < 2.25
  EXPECT_GT(*curve.current.at(15), *curve.best_so_far.at(15));  // 1.625 > 1.375
}

TEST(AppendixECurve, LocalSearchsCurrentIsItsBestSoFar) {
  const LinearModel model;
  const std::vector<long long> checkpoints = {1, 25, 30, 50};
  const AppendixECurve curve = appendix_e_curve("local-search", 50, 3, model, checkpoints);
  adaptation::SelfModelRobot robot(model);
  baselines::LocalSearchParams params;
  params.trials = 50;
  const baselines::LocalSearchResult run = baselines::local_search(params, 6, robot, 3);
  for (long long k : checkpoints) {
    EXPECT_DOUBLE_EQ(*curve.best_so_far.at(k), best_of_first(run, k)) << k;
    EXPECT_EQ(curve.current.at(k), curve.best_so_far.at(k)) << k;
  }
  EXPECT_THROW(appendix_e_curve("random-search", 50, 3, model, checkpoints), core::InputError);
}

}  // namespace
}  // namespace tres::harness
