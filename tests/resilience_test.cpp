// T-Resilience on a toy problem whose answer is known: the self-model believes that every
// parameter helps, but on the "damaged" robot parameter 0 hurts. Only by learning the
// discrepancy can the algorithm find the controllers that work on the robot. Values are of
// the hexapod's scale (tenths of metres), for which libsvm's default parameters are made.
#include <chrono>
#include <numeric>
#include <thread>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/error.hpp"
#include "regression/linear_nu_svr.hpp"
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

// On the robot, parameter 0 loses twice what the self-model says it gains.
class ToyRobot : public adaptation::Robot {
 public:
  bool always_lost = false;
  std::vector<std::uint64_t> ids;
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    ids.push_back(id);
    if (always_lost) return {.lost_reason = "lost", .duration = 13.0};
    return {.performance = 0.1 * (std::accumulate(p.begin(), p.end(), 0.0) - 3.0 * p[0]),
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

Result run_toy(ToyRobot& robot, std::uint64_t seed = 3) {
  ToySelfModel self_model;
  regression::LinearNuSvr svr;
  return run(small(), self_model, robot, svr, seed);
}

TEST(TResilience, PaperSettingsMakeTwentyFivePlusOneTrials) {
  EXPECT_EQ(planned_trials(Params{}), 26u);
  EXPECT_EQ(planned_trials(small()), 13u);
}

TEST(TResilience, TrialBudgetIsExactAndIdsAreInOrder) {
  ToyRobot robot;
  const Result result = run_toy(robot);
  ASSERT_EQ(result.transfers.size(), planned_trials(small()));
  for (std::size_t i = 0; i < robot.ids.size(); ++i) EXPECT_EQ(robot.ids[i], i + 1);
  EXPECT_TRUE(result.transfers.back().final_choice);
  EXPECT_DOUBLE_EQ(result.robot_time, 13.0 * planned_trials(small()));
}

TEST(TResilience, LearnsToAvoidWhatDoesNotTransfer) {
  ToyRobot robot;
  const Result result = run_toy(robot);
  // The self-model's own optimum (all ones) gives 0.3 on the robot; the robot's optimum
  // (parameter 0 at zero, the rest at one) gives 0.5.
  ASSERT_TRUE(result.best_measured.has_value());
  EXPECT_GT(*result.best_measured, 0.35);  // seeds 1-10 give 0.375 to 0.5
  EXPECT_LE(result.best[0], 0.25);
  // The final choice was predicted to transfer and was tried last.
  const Transfer& last = result.transfers.back();
  ASSERT_TRUE(last.predicted_discrepancy.has_value());
  EXPECT_LE(*last.predicted_discrepancy, Params{}.transferable_threshold);
}

TEST(TResilience, SameSeedSameRunWithOneOrTwoThreads) {
  auto run_with = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    ToyRobot robot;
    return run_toy(robot, 11);
  };
  const Result one = run_with(1), two = run_with(2);
  ASSERT_EQ(one.transfers.size(), two.transfers.size());
  for (std::size_t i = 0; i < one.transfers.size(); ++i)
    EXPECT_EQ(one.transfers[i].parameters, two.transfers[i].parameters);
  EXPECT_EQ(one.best, two.best);
  EXPECT_EQ(one.evaluations, two.evaluations);
}

TEST(TResilience, LostTrialsAddNoDataAndStillEndWithAChoice) {
  ToyRobot robot;
  robot.always_lost = true;
  const Result result = run_toy(robot);
  EXPECT_EQ(result.transfers.size(), planned_trials(small()));
  EXPECT_FALSE(result.best_measured.has_value());
  for (const Transfer& t : result.transfers) {
    EXPECT_FALSE(t.discrepancy.has_value());
    EXPECT_FALSE(t.predicted_discrepancy.has_value());  // nothing was ever learned
  }
  EXPECT_EQ(result.best, result.transfers.back().parameters);
}

// Overlapping trials: the robot runs while evolution goes on, each measurement learned at the
// next transfer. However slowly the robot answers, the run is the same, trial for trial.
class SlowToyRobot final : public ToyRobot {
 public:
  explicit SlowToyRobot(std::chrono::milliseconds delay) : delay_(delay) {}
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    std::this_thread::sleep_for(delay_ * (id % 3));  // uneven, as a real robot's trials are
    return ToyRobot::trial(p, id);
  }

 private:
  std::chrono::milliseconds delay_;
};

// The first generation whose population was scored with a learned discrepancy.
class FirstPrediction final : public Observer {
 public:
  std::optional<std::size_t> generation;
  void on_generation(const GenerationReport& r) override {
    if (!generation && r.best_predicted_discrepancy) generation = r.generation;
  }
};

Result run_overlapping(ToyRobot& robot, Observer* observer = nullptr) {
  Params params = small();
  params.overlap = true;
  ToySelfModel self_model;
  regression::LinearNuSvr svr;
  return run(params, self_model, robot, svr, 3, observer);
}

TEST(TResilience, OverlappingTrialsGiveTheSameRunWhateverTheRobotsSpeed) {
  SlowToyRobot fast(std::chrono::milliseconds(0)), slow(std::chrono::milliseconds(20));
  const Result a = run_overlapping(fast), b = run_overlapping(slow);
  ASSERT_EQ(a.transfers.size(), planned_trials(small()));
  ASSERT_EQ(b.transfers.size(), a.transfers.size());
  for (std::size_t i = 0; i < a.transfers.size(); ++i) {
    EXPECT_EQ(a.transfers[i].parameters, b.transfers[i].parameters) << "trial " << i + 1;
    EXPECT_EQ(a.transfers[i].predicted_discrepancy, b.transfers[i].predicted_discrepancy);
  }
  EXPECT_EQ(a.best, b.best);
  for (std::size_t i = 0; i < slow.ids.size(); ++i) EXPECT_EQ(slow.ids[i], i + 1);
}

TEST(TResilience, AnOverlappingTrialIsLearnedAtTheNextTransfer) {
  ToyRobot robot;
  FirstPrediction first;
  const Result overlapping = run_overlapping(robot, &first);
  for (const Transfer& t : overlapping.transfers) {
    if (t.final_choice)
      EXPECT_EQ(t.learned_at, t.generation);  // nothing follows it: waited for at once
    else
      EXPECT_EQ(t.learned_at, t.generation + small().transfer_every);
  }
  // Trial 1 (generation 0) is learned at the second transfer: evolution goes on without it.
  EXPECT_EQ(first.generation, small().transfer_every + 1);
  ToyRobot plain_robot;
  FirstPrediction plain_first;
  ToySelfModel self_model;
  regression::LinearNuSvr svr;
  const Result plain = run(small(), self_model, plain_robot, svr, 3, &plain_first);
  for (const Transfer& t : plain.transfers) EXPECT_EQ(t.learned_at, t.generation);
  EXPECT_EQ(plain_first.generation, 1u);
  // It still learns what does not transfer (the toy's bar of LearnsToAvoidWhatDoesNotTransfer).
  ASSERT_TRUE(overlapping.best_measured.has_value());
  EXPECT_GT(*overlapping.best_measured, 0.35);
}

TEST(TResilience, TheCacheAnswersClones) {
  ToyRobot robot;
  const Result result = run_toy(robot);
  EXPECT_EQ(result.evaluations, small().population * (small().generations + 1));
  EXPECT_GT(result.cache_hits, 0u);
  EXPECT_LT(result.cache_hits, result.evaluations);
}

TEST(TResilience, RefusesBadParameters) {
  ToyRobot robot;
  ToySelfModel self_model;
  regression::LinearNuSvr svr;
  Params p = small();
  p.transfer_every = 0;
  EXPECT_THROW(run(p, self_model, robot, svr, 1), core::InputError);
  p = small();
  p.population = 2;
  EXPECT_THROW(run(p, self_model, robot, svr, 1), core::InputError);
}

}  // namespace
}  // namespace tres::resilience
