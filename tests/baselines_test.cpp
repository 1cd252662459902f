// The compared algorithms of appendix D on fake robots: exact trial budgets (lost trials
// included), Algorithm 2's and Algorithm 3's step rules checked by hand, convergence on small
// functions with a known optimum, and the robot interface as their only way to a robot.
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "adaptation/robot.hpp"
#include "adaptation/self_model_robot.hpp"
#include "baselines/local_search.hpp"
#include "baselines/policy_gradient.hpp"
#include "baselines/trials.hpp"
#include "core/error.hpp"
#include "stats/descriptive.hpp"

namespace tres::baselines {
namespace {

using adaptation::Parameters;

// The algorithms take the generic robot: they cannot ask it for more than a Measurement.
static_assert(std::is_same_v<decltype(&local_search),
                             LocalSearchResult (*)(const LocalSearchParams&, std::size_t,
                                                   adaptation::Robot&, std::uint64_t, Observer*)>);
static_assert(
    std::is_same_v<decltype(&policy_gradient),
                   PolicyGradientResult (*)(const PolicyGradientParams&, std::size_t,
                                            adaptation::Robot&, std::uint64_t, Observer*)>);

// A robot whose performance is a known function; `lose` says which trial ids lose track.
class FunctionRobot final : public adaptation::Robot {
 public:
  FunctionRobot(std::function<double(std::span<const double>)> f,
                std::function<bool(std::uint64_t)> lose = {})
      : f_(std::move(f)), lose_(std::move(lose)) {}
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    EXPECT_EQ(id, ids.size() + 1) << "trial ids run 1, 2, ... in order";
    ids.push_back(id);
    adaptation::Measurement m;
    m.duration = 13;
    if (lose_ && lose_(id))
      m.lost_reason = "tilted";
    else
      m.performance = f_(p);
    return m;
  }
  std::vector<std::uint64_t> ids;

 private:
  std::function<double(std::span<const double>)> f_;
  std::function<bool(std::uint64_t)> lose_;
};

// Peak at `target`: minus the squared distance.
std::function<double(std::span<const double>)> peak(Parameters target) {
  return [target](std::span<const double> p) {
    double d = 0;
    for (std::size_t i = 0; i < p.size(); ++i) d += (p[i] - target[i]) * (p[i] - target[i]);
    return -d;
  };
}

bool on_grid(double v) {
  return v >= 0 && v <= 1 && std::abs(v * 4 - std::round(v * 4)) < 1e-12;
}

// Each value of `next` is `from`'s plus one of {-0.25, 0, +0.25}, clamped.
void expect_perturbation_of(const Parameters& next, const Parameters& from) {
  ASSERT_EQ(next.size(), from.size());
  for (std::size_t j = 0; j < next.size(); ++j) {
    const double d = next[j] - from[j];
    const bool step = std::abs(d) < 1e-12 || std::abs(std::abs(d) - 0.25) < 1e-12;
    EXPECT_TRUE(step) << "parameter " << j << ": " << from[j] << " -> " << next[j];
    EXPECT_TRUE(on_grid(next[j])) << next[j];
  }
}

TEST(Baselines, RandomControllersAndPerturbationsStayOnTheGrid) {
  core::Rng rng(3);
  std::vector<int> seen(5, 0);
  for (int i = 0; i < 200; ++i) {
    const Parameters c = random_controller(24, 5, rng);
    ASSERT_EQ(c.size(), 24u);
    for (double v : c) {
      ASSERT_TRUE(on_grid(v)) << v;
      ++seen[static_cast<int>(std::lround(v * 4))];
    }
    const Parameters p = perturbation(c, 0.25, rng);
    expect_perturbation_of(p, c);
  }
  for (int count : seen) EXPECT_GT(count, 800);  // 4800 draws, about 960 per level
  // Clamped at the bounds: 1 + 0.25 stays 1, 0 - 0.25 stays 0; all three deviations occur.
  std::vector<int> deviations(3, 0);
  for (int i = 0; i < 300; ++i) {
    const Parameters p = perturbation(Parameters{0.0, 1.0, 0.5}, 0.25, rng);
    EXPECT_TRUE(p[0] == 0.0 || p[0] == 0.25);
    EXPECT_TRUE(p[1] == 1.0 || p[1] == 0.75);
    ++deviations[static_cast<int>(std::lround((p[2] - 0.5) / 0.25)) + 1];
  }
  for (int count : deviations) EXPECT_GT(count, 70);
}

TEST(Baselines, ALostTrialIsWorseThanAnyMeasuredOne) {
  EXPECT_TRUE(better(-5.0, std::nullopt));
  EXPECT_FALSE(better(std::nullopt, -5.0));
  EXPECT_FALSE(better(std::nullopt, std::nullopt));
  EXPECT_FALSE(better(0.3, 0.3));
  EXPECT_TRUE(better(0.31, 0.3));
}

TEST(LocalSearch, FollowsAlgorithm2StepByStep) {
  const Parameters target = {0.75, 0.25, 1.0};
  FunctionRobot robot(peak(target));
  LocalSearchParams params;
  params.trials = 100;
  const LocalSearchResult result = local_search(params, 3, robot, 7);
  ASSERT_EQ(result.trials.size(), 100u);
  EXPECT_EQ(robot.ids.size(), 100u);
  // Trial 1 is the random initial controller, drawn first from the seed's stream.
  core::Rng rng(7);
  EXPECT_EQ(result.trials[0].parameters, random_controller(3, 5, rng));
  // Replay by hand: every later trial perturbs the current controller; it becomes current iff
  // strictly better.
  Parameters current = result.trials[0].parameters;
  double current_f = *result.trials[0].measurement.performance;
  std::vector<std::uint64_t> accepted = {1};
  for (std::size_t k = 1; k < result.trials.size(); ++k) {
    const Trial& t = result.trials[k];
    expect_perturbation_of(t.parameters, current);
    if (*t.measurement.performance > current_f) {
      current = t.parameters;
      current_f = *t.measurement.performance;
      accepted.push_back(t.trial_id);
    }
  }
  EXPECT_EQ(result.accepted, accepted);
  EXPECT_EQ(result.best, current);
  EXPECT_DOUBLE_EQ(*result.best_measured, current_f);
  EXPECT_EQ(result.trials[result.best_trial - 1].parameters, result.best);
  EXPECT_DOUBLE_EQ(result.robot_time, 100 * 13.0);
  // A three-parameter peak on the grid (27 neighbours per step) is found within 100 trials.
  EXPECT_EQ(result.best, target);
  EXPECT_GT(result.accepted.size(), 1u);
}

TEST(LocalSearch, BudgetIsExactAndLostTrialsAreNeverAccepted) {
  // Trial 1 and every third trial lose track.
  FunctionRobot robot(peak({0.5, 0.5}), [](std::uint64_t id) { return id == 1 || id % 3 == 0; });
  LocalSearchParams params;
  params.trials = 25;
  const LocalSearchResult result = local_search(params, 2, robot, 11);
  EXPECT_EQ(result.trials.size(), 25u);
  EXPECT_EQ(robot.ids.size(), 25u);
  ASSERT_GE(result.accepted.size(), 2u);
  EXPECT_EQ(result.accepted[0], 1u);
  EXPECT_EQ(result.accepted[1], 2u) << "any measured trial replaces a lost initial controller";
  for (std::uint64_t id : result.accepted) {
    if (id > 1) {
      EXPECT_TRUE(result.trials[id - 1].measurement.performance) << id;
    }
  }
  ASSERT_TRUE(result.best_measured);
  double best = -1e9;
  for (const Trial& t : result.trials)
    if (t.measurement.performance) best = std::max(best, *t.measurement.performance);
  EXPECT_DOUBLE_EQ(*result.best_measured, best);

  // Everything lost: the trials are still all made; the result is the first, unmeasured.
  FunctionRobot blind(peak({0.5, 0.5}), [](std::uint64_t) { return true; });
  const LocalSearchResult none = local_search(params, 2, blind, 11);
  EXPECT_EQ(none.trials.size(), 25u);
  EXPECT_FALSE(none.best_measured);
  EXPECT_EQ(none.best_trial, 1u);
  EXPECT_EQ(none.accepted, std::vector<std::uint64_t>{1});

  params.trials = 0;
  EXPECT_THROW(local_search(params, 2, robot, 1), core::InputError);
}

TEST(PolicyGradient, UpdateRuleOfAlgorithm3ByHand) {
  // A0 > max(A+, A-): unchanged.
  EXPECT_EQ(updated_value(0.5, {0.2, 0.3, 0.1}, 0.25), 0.5);
  // Otherwise towards the better side, by 0.25, clamped.
  EXPECT_EQ(updated_value(0.5, {0.4, 0.3, 0.1}, 0.25), 0.75);
  EXPECT_EQ(updated_value(0.5, {0.1, 0.3, 0.4}, 0.25), 0.25);
  EXPECT_EQ(updated_value(1.0, {0.4, 0.3, 0.1}, 0.25), 1.0);
  EXPECT_EQ(updated_value(0.0, {0.1, 0.3, 0.4}, 0.25), 0.0);
  // A0 equal to the best side is not greater: the step is taken.
  EXPECT_EQ(updated_value(0.5, {0.3, 0.3, 0.1}, 0.25), 0.75);
  // A+ = A- (and A0 not greater): unchanged.
  EXPECT_EQ(updated_value(0.5, {0.3, 0.1, 0.3}, 0.25), 0.5);
  // Missing groups (no measured perturbation there).
  EXPECT_EQ(updated_value(1.0, {std::nullopt, 0.3, 0.4}, 0.25), 0.75);  // c = 1: no A+
  EXPECT_EQ(updated_value(1.0, {std::nullopt, 0.5, 0.4}, 0.25), 1.0);
  EXPECT_EQ(updated_value(0.5, {std::nullopt, 0.5, std::nullopt}, 0.25), 0.5);
  EXPECT_EQ(updated_value(0.5, {0.1, std::nullopt, std::nullopt}, 0.25), 0.75);
  EXPECT_EQ(updated_value(0.5, {0.1, std::nullopt, 0.2}, 0.25), 0.25);
  EXPECT_EQ(updated_value(0.5, {std::nullopt, std::nullopt, std::nullopt}, 0.25), 0.5);
}

TEST(PolicyGradient, AveragesPerParameterByHand) {
  const Parameters c = {0.5, 1.0};
  auto trial = [](Parameters p, std::optional<double> f) {
    Trial t;
    t.parameters = std::move(p);
    t.measurement.performance = f;
    return t;
  };
  const std::vector<Trial> tried = {trial({0.75, 1.0}, 0.4), trial({0.75, 0.75}, 0.2),
                                    trial({0.5, 1.0}, 0.3), trial({0.25, 0.75}, 0.1),
                                    trial({0.25, 1.0}, std::nullopt)};  // lost: in no average
  const ParameterAverages a0 = averages_of(0, c, tried);
  EXPECT_DOUBLE_EQ(*a0.plus, 0.3);   // (0.4 + 0.2) / 2
  EXPECT_DOUBLE_EQ(*a0.zero, 0.3);   // 0.3
  EXPECT_DOUBLE_EQ(*a0.minus, 0.1);  // 0.1; the lost 0.25 adds nothing
  const ParameterAverages a1 = averages_of(1, c, tried);
  EXPECT_FALSE(a1.plus);                           // 1 + 0.25 is clamped to 1
  EXPECT_DOUBLE_EQ(*a1.zero, (0.4 + 0.3) / 2);     // 0.35
  EXPECT_DOUBLE_EQ(*a1.minus, (0.2 + 0.1) / 2);    // 0.15
  EXPECT_EQ(updated_value(c[0], a0, 0.25), 0.75);  // A0 = A+ is not greater: up
  EXPECT_EQ(updated_value(c[1], a1, 0.25), 1.0);   // A0 > A-: unchanged
}

TEST(PolicyGradient, FollowsAlgorithm3AndClimbsALinearSlope) {
  // f = p0 - p1 + p2: the optimum of the unit cube is (1, 0, 1).
  FunctionRobot robot([](std::span<const double> p) { return p[0] - p[1] + p[2]; });
  PolicyGradientParams params;
  params.iterations = 8;
  const PolicyGradientResult result = policy_gradient(params, 3, robot, 5);
  ASSERT_EQ(result.trials.size(), 8u * 15u);
  EXPECT_EQ(planned_trials(params), 120u);
  ASSERT_EQ(result.iterations.size(), 8u);
  core::Rng rng(5);
  EXPECT_EQ(result.iterations[0].controller, random_controller(3, 5, rng));
  for (std::size_t i = 0; i < result.iterations.size(); ++i) {
    const PolicyIteration& it = result.iterations[i];
    ASSERT_EQ(it.trials.size(), 15u);
    std::vector<Trial> tried;
    for (std::uint64_t id : it.trials) {
      EXPECT_EQ(id, i * 15 + tried.size() + 1);
      tried.push_back(result.trials[id - 1]);
      expect_perturbation_of(tried.back().parameters, it.controller);
    }
    for (std::size_t j = 0; j < 3; ++j)
      EXPECT_EQ(it.updated[j],
                updated_value(it.controller[j], averages_of(j, it.controller, tried), 0.25))
          << "iteration " << i << " parameter " << j;
    if (i + 1 < result.iterations.size()) {
      EXPECT_EQ(result.iterations[i + 1].controller, it.updated);
    }
  }
  EXPECT_EQ(result.final_controller, result.iterations.back().updated);
  EXPECT_EQ(result.final_controller, (Parameters{1.0, 0.0, 1.0}));
  EXPECT_DOUBLE_EQ(*result.best_measured, 2.0);
  EXPECT_EQ(result.best, (Parameters{1.0, 0.0, 1.0}));
}

TEST(PolicyGradient, BudgetIsExactWithLostTrials) {
  FunctionRobot robot(peak({0.5, 0.5, 0.5}), [](std::uint64_t id) { return id % 2 == 0; });
  PolicyGradientParams params;
  params.iterations = 2;
  const PolicyGradientResult result = policy_gradient(params, 3, robot, 9);
  EXPECT_EQ(result.trials.size(), 30u);
  EXPECT_EQ(robot.ids.size(), 30u);
  ASSERT_TRUE(result.best_measured);
  EXPECT_TRUE(result.trials[result.best_trial - 1].measurement.performance);
  params.perturbations = 0;
  EXPECT_THROW(policy_gradient(params, 3, robot, 9), core::InputError);
}

// What an observer sees of the algorithm's current controller, and when.
class CurrentLog final : public Observer {
 public:
  struct Event {
    std::size_t trials_seen;  // trials reported before this event
    Parameters controller;
    std::optional<std::uint64_t> measured_by;
  };
  void on_trial(const Trial&) override { ++trials_; }
  void on_current(const Parameters& c, const Trial* measured) override {
    events.push_back({trials_, c, measured ? std::optional(measured->trial_id) : std::nullopt});
  }
  std::vector<Event> events;

 private:
  std::size_t trials_ = 0;
};

TEST(LocalSearch, ReportsItsCurrentControllerWhenItIsAccepted) {
  FunctionRobot robot(peak({0.75, 0.25, 1.0}), [](std::uint64_t id) { return id % 4 == 0; });
  LocalSearchParams params;
  params.trials = 60;
  CurrentLog log;
  const LocalSearchResult result = local_search(params, 3, robot, 7, &log);
  ASSERT_EQ(log.events.size(), result.accepted.size());
  for (std::size_t i = 0; i < log.events.size(); ++i) {
    const CurrentLog::Event& e = log.events[i];
    ASSERT_TRUE(e.measured_by) << "the local search's c is always a tried controller";
    EXPECT_EQ(*e.measured_by, result.accepted[i]);
    EXPECT_EQ(e.trials_seen, *e.measured_by) << "reported right after its own trial";
    EXPECT_EQ(e.controller, result.trials[*e.measured_by - 1].parameters);
  }
  EXPECT_EQ(log.events.back().controller, result.best);
}

TEST(PolicyGradient, ReportsThePolicyNotThePerturbationsAsItsCurrentController) {
  FunctionRobot robot([](std::span<const double> p) { return p[0] - p[1] + p[2]; });
  PolicyGradientParams params;
  params.iterations = 4;
  CurrentLog log;
  const PolicyGradientResult result = policy_gradient(params, 3, robot, 5, &log);
  // The random c before any trial, then c after each iteration's update, never a tried one.
  ASSERT_EQ(log.events.size(), params.iterations + 1);
  EXPECT_EQ(log.events[0].trials_seen, 0u);
  EXPECT_EQ(log.events[0].controller, result.iterations[0].controller);
  for (std::size_t i = 0; i < params.iterations; ++i) {
    const CurrentLog::Event& e = log.events[i + 1];
    EXPECT_EQ(e.trials_seen, (i + 1) * params.perturbations) << "after the iteration's last trial";
    EXPECT_EQ(e.controller, result.iterations[i].updated);
    EXPECT_FALSE(e.measured_by) << "c itself is never tried";
  }
  EXPECT_EQ(log.events.back().controller, result.final_controller);
}

TEST(Baselines, TryControllersKeepsTheBestMeasured) {
  FunctionRobot robot(peak({1.0}), [](std::uint64_t id) { return id == 3; });
  const Result result = try_controllers(robot, {{0.0}, {0.5}, {1.0}, {0.75}});
  EXPECT_EQ(result.trials.size(), 4u);
  EXPECT_EQ(result.best_trial, 4u);  // trial 3 (the optimum) was lost
  EXPECT_EQ(result.best, Parameters{0.75});
  EXPECT_DOUBLE_EQ(*result.best_measured, -0.0625);
}

TEST(Baselines, SelfModelRobotIsTheNoiseFreeModel) {
  class Model final : public adaptation::SelfModel {
   public:
    std::size_t parameter_count() const override { return 1; }
    std::optional<adaptation::Prediction> predict(std::span<const double> p) const override {
      if (p[0] > 0.9) return std::nullopt;
      return adaptation::Prediction{.performance = 2 * p[0]};
    }
  } model;
  adaptation::SelfModelRobot robot(model);
  EXPECT_DOUBLE_EQ(*robot.trial(Parameters{0.25}, 1).performance, 0.5);
  EXPECT_FALSE(robot.trial(Parameters{1.0}, 2).performance);
}

TEST(Stats, Quantile) {
  const std::vector<double> xs = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(stats::quantile(xs, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(stats::quantile(xs, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(stats::quantile(xs, 0), 1);
  EXPECT_DOUBLE_EQ(stats::quantile(xs, 1), 4);
  EXPECT_THROW(stats::quantile({}, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace tres::baselines
