// The self-model update (resilience/damage_inference.hpp): a trial's evidence by hand, the prior
// split, the scoring that picks the true candidate on a robot made of one of the candidates,
// and T-Resilience moving to that candidate; the loss model learning what the robot loses.
#include <cmath>
#include <numbers>
#include <numeric>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "regression/gaussian_process.hpp"
#include "resilience/damage_inference.hpp"
#include "resilience/t_resilience.hpp"

namespace tres::resilience {
namespace {

constexpr std::size_t kParameters = 6;

// A toy robot whose damage is parameter `broken`: the parameter gives no progress and, when
// pushed past 0.5, makes the robot lose track. Broken -1: undamaged.
class ToyModel final : public adaptation::SelfModel {
 public:
  explicit ToyModel(int broken) : broken_(broken) {}
  std::size_t parameter_count() const override { return kParameters; }
  std::optional<adaptation::Prediction> predict(std::span<const double> p) const override {
    double f = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (static_cast<int>(i) != broken_) f += 0.1 * p[i];
    const bool tracked = broken_ < 0 || p[broken_] <= 0.5;
    return adaptation::Prediction{f, {p.begin(), p.end()}, tracked};
  }

 private:
  int broken_;
};

// The robot that is candidate `broken`, with its sensors' noise.
class ToyRobot final : public adaptation::Robot {
 public:
  explicit ToyRobot(int broken) : model_(broken) {}
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    const adaptation::Prediction truth = *model_.predict(p);
    if (!truth.tracked) return {std::nullopt, "lost", 13};
    core::Rng noise(id);
    return {truth.performance + noise.normal(0.0, 0.02), "", 13};
  }

 private:
  ToyModel model_;
};

TEST(DamageInference, TrialEvidenceByHand) {
  InferenceParams p;
  p.gap_sd = 0.05;
  p.lost_if_predicted_lost = 0.8;
  p.lost_if_predicted_tracked = 0.1;
  const adaptation::Prediction tracked{0.3, {}, true}, lost{0.3, {}, false};
  const double normal = std::log(0.05 * std::sqrt(2 * std::numbers::pi));
  // Measured 0.4 where 0.3 was predicted: z = 2.
  EXPECT_NEAR(trial_log_likelihood(tracked, {{}, 0.4}, p), std::log(0.9) - 2 - normal, 1e-12);
  EXPECT_NEAR(trial_log_likelihood(lost, {{}, 0.4}, p), std::log(0.2) - 2 - normal, 1e-12);
  EXPECT_NEAR(trial_log_likelihood(tracked, {{}, std::nullopt}, p), std::log(0.1), 1e-12);
  EXPECT_NEAR(trial_log_likelihood(lost, {{}, std::nullopt}, p), std::log(0.8), 1e-12);
  // A diverged prediction is a predicted loss of no displacement.
  EXPECT_NEAR(trial_log_likelihood(std::nullopt, {{}, 0.1}, p), std::log(0.2) - 2 - normal, 1e-12);
}

TEST(DamageInference, PriorHalfOnTheModelInUse) {
  InferenceParams p;
  const std::vector<double> flat = posterior(std::vector<double>{-3.0, -3.0, -3.0}, p);
  ASSERT_EQ(flat.size(), 3u);
  EXPECT_NEAR(flat[0], 0.5, 1e-12);
  EXPECT_NEAR(flat[1], 0.25, 1e-12);
  EXPECT_FALSE(candidate_to_move_to(flat, p));
  const std::vector<double> clear = posterior(std::vector<double>{-50.0, -60.0, -10.0}, p);
  EXPECT_EQ(candidate_to_move_to(clear, p), std::optional<std::size_t>(1));
}

TEST(DamageInference, ScoringPicksTheTrueCandidate) {
  const InferenceParams p;
  for (int truth = 0; truth < static_cast<int>(kParameters); ++truth) {
    ToyRobot robot(truth);
    std::vector<ToyModel> models = {ToyModel(-1)};
    for (int k = 0; k < static_cast<int>(kParameters); ++k) models.emplace_back(k);
    std::vector<double> log_likelihoods(models.size(), 0.0);
    core::Rng rng(truth + 1);
    for (std::uint64_t trial = 1; trial <= 12; ++trial) {
      adaptation::Parameters c(kParameters);
      for (double& v : c) v = 0.25 * rng.below(5);
      const adaptation::Measurement m = robot.trial(c, trial);
      for (std::size_t k = 0; k < models.size(); ++k)
        log_likelihoods[k] += trial_log_likelihood(models[k].predict(c), {c, m.performance}, p);
    }
    const std::vector<double> post = posterior(log_likelihoods, p);
    EXPECT_EQ(candidate_to_move_to(post, p), std::optional<std::size_t>(truth)) << truth;
  }
}

Params small() {
  Params p;
  p.population = 20;
  p.generations = 60;
  p.transfer_every = 5;  // 12 + 1 trials
  return p;
}

// Candidates: the model in use with one more broken parameter (names "p0".."p5"); the toy
// models one broken parameter at most, the last one named.
CandidateSource toy_candidates() {
  return [](const std::vector<std::string>& items) {
    std::vector<CandidateModel> out;
    for (std::size_t k = 0; k < kParameters; ++k) {
      std::vector<std::string> extended = items;
      extended.push_back(fmt::format("p{}", k));
      out.push_back({extended, std::make_shared<ToyModel>(static_cast<int>(k))});
    }
    return out;
  };
}

TEST(DamageInference, TResilienceMovesToTheRobotsOwnModel) {
  Variant v;
  v.chosen_transfers = true;
  v.learn_lost_trials = true;
  v.self_model_update = InferenceParams{};
  v.self_model_update->max_moves = 1;
  ToyModel undamaged(-1);
  ToyRobot robot(3);
  regression::GaussianProcess gp;
  const Result r = run_variant(small(), v, undamaged, robot, gp, 5, nullptr, toy_candidates());
  ASSERT_EQ(r.model_updates.size(), 1u);
  EXPECT_EQ(r.model_updates[0].items, std::vector<std::string>{"p3"});
  EXPECT_GE(r.model_updates[0].posterior, 0.95);
  // In the right model, the search no longer pushes the broken parameter.
  ASSERT_TRUE(r.best_measured);
  EXPECT_GT(*r.best_measured, 0.4);
}

TEST(DamageInference, AnUndamagedRobotKeepsItsModel) {
  Variant v;
  v.chosen_transfers = true;
  v.learn_lost_trials = true;
  v.self_model_update = InferenceParams{};
  ToyModel undamaged(-1);
  ToyRobot robot(-1);
  regression::GaussianProcess gp;
  const Result r = run_variant(small(), v, undamaged, robot, gp, 5, nullptr, toy_candidates());
  EXPECT_TRUE(r.model_updates.empty());
}

TEST(DamageInference, LossModelTriesFewerLostGaits) {
  // Lost trials over five seeds, with and without the loss model (measured: 17 and 22 of 65).
  auto lost_share = [](bool loss_model) {
    std::size_t lost = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      Variant v;
      v.chosen_transfers = true;
      v.learn_lost_trials = true;
      v.loss_model = loss_model;
      ToyModel undamaged(-1);
      ToyRobot robot(2);
      regression::GaussianProcess gp;
      const Result r = run_variant(small(), v, undamaged, robot, gp, seed);
      for (const Transfer& t : r.transfers) lost += !t.measurement.performance;
    }
    return lost;
  };
  EXPECT_LT(lost_share(true), lost_share(false));
}

}  // namespace
}  // namespace tres::resilience
