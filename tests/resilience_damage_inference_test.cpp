// The self-model update (resilience/damage_inference.hpp): a trial's evidence by hand, the prior
// split, the scoring that picks the true candidate on a robot made of one of the candidates,
// and T-Resilience moving to that candidate; the loss model learning what the robot loses.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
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
    return adaptation::Prediction{
        .performance = f, .descriptor = {p.begin(), p.end()}, .tracked = tracked};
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
    if (!truth.tracked) return {.lost_reason = "lost", .duration = 13};
    core::Rng noise(id);
    return {.performance = truth.performance + noise.normal(0.0, 0.02), .duration = 13};
  }

 private:
  ToyModel model_;
};

// The toy robot's gap is noise drawn afresh in each trial, nothing shared between trials, so
// its evidence is weighed fully (a real robot's is discounted: evidence_weight).
InferenceParams independent_trials() {
  InferenceParams p;
  p.evidence_weight = 1;
  return p;
}

// Student's t of one degree of freedom is Cauchy's: log density -log(pi scale (1 + z^2)).
double log_cauchy(double x, double scale) {
  return -std::log(std::numbers::pi * scale * (1 + (x / scale) * (x / scale)));
}

TEST(DamageInference, StudentTByHand) {
  EXPECT_NEAR(log_student_t(0.1, 0.05, 1), log_cauchy(0.1, 0.05), 1e-12);
  // Two degrees of freedom: (2 + z^2)^(-3/2) / scale.
  EXPECT_NEAR(log_student_t(0.1, 0.05, 2), -1.5 * std::log(2 + 4.0) - std::log(0.05), 1e-12);
  // Many degrees of freedom: the normal density.
  EXPECT_NEAR(log_student_t(0.1, 0.05, 1e7), -2 - std::log(0.05 * std::sqrt(2 * std::numbers::pi)),
              1e-5);
}

TEST(DamageInference, TrialEvidenceByHand) {
  InferenceParams p;
  p.gap_scale = 0.05;
  p.gap_dof = 1;
  p.lost_if_predicted_lost = 0.8;
  p.lost_if_predicted_tracked = 0.1;
  const adaptation::Prediction tracked{.performance = 0.3, .tracked = true},
      lost{.performance = 0.3, .tracked = false};
  const double gap = log_cauchy(0.1, 0.05);  // measured 0.4 where 0.3 was predicted
  EXPECT_NEAR(trial_log_likelihood(tracked, {.measured = 0.4}, p), std::log(0.9) + gap, 1e-12);
  EXPECT_NEAR(trial_log_likelihood(lost, {.measured = 0.4}, p), std::log(0.2) + gap, 1e-12);
  EXPECT_NEAR(trial_log_likelihood(tracked, {}, p), std::log(0.1), 1e-12);
  EXPECT_NEAR(trial_log_likelihood(lost, {}, p), std::log(0.8), 1e-12);
  // A diverged prediction is a predicted loss of no displacement.
  EXPECT_NEAR(trial_log_likelihood(std::nullopt, {.measured = 0.1}, p),
              std::log(0.2) + log_cauchy(0.1, 0.05), 1e-12);
}

TEST(DamageInference, AttitudeEvidenceByHand) {
  InferenceParams p;
  p.tracked_attitude_scale = 0.01;
  p.tracked_attitude_dof = 1;
  p.lost_attitude_scale = 0.1;
  p.lost_attitude_dof = 1;
  const adaptation::Attitude leaning{.forward = 0.0, .left = 0.5, .up = 0.8};
  const adaptation::Prediction lost{.performance = 0.3, .tracked = false, .attitude = leaning};
  const Observation observed{.attitude = adaptation::Attitude{0.1, 0.5, 0.8}};
  // A lost trial: the loss, times the lost trials' attitude density of each component.
  EXPECT_NEAR(trial_log_likelihood(lost, observed, p),
              std::log(p.lost_if_predicted_lost) + log_cauchy(0.1, 0.1) + 2 * log_cauchy(0, 0.1),
              1e-12);
  // A model that predicts no attitude (or diverged) predicts the body level.
  const adaptation::Prediction tracked_level{.performance = 0.3, .tracked = true};
  EXPECT_NEAR(trial_log_likelihood(tracked_level, {.measured = 0.3, .attitude = leaning}, p),
              std::log(1 - p.lost_if_predicted_tracked) + log_student_t(0, p.gap_scale, p.gap_dof) +
                  log_cauchy(0, 0.01) + log_cauchy(0.5, 0.01) + log_cauchy(-0.2, 0.01),
              1e-12);
  // No attitude reported: no attitude term.
  EXPECT_NEAR(trial_log_likelihood(lost, {}, p), std::log(p.lost_if_predicted_lost), 1e-12);
}

// Heavy tails: a trial explained twice as badly (1 m off rather than 0.5 m) weighs little more
// against the model, about 2.7 nats at the default scale and degrees of freedom, where a normal
// density of the same scale would add 150: a few trials the model cannot explain do not
// outweigh all the others.
TEST(DamageInference, ATrialExplainedTwiceAsBadlyWeighsLittleMore) {
  const InferenceParams p;
  const adaptation::Prediction in_use{.performance = 0.0};
  const double half = trial_log_likelihood(in_use, {.measured = 0.5}, p);
  const double one = trial_log_likelihood(in_use, {.measured = 1.0}, p);
  EXPECT_LT(half - one, 3.0);
  const double z_half = 0.5 / p.gap_scale, z_one = 1.0 / p.gap_scale;
  EXPECT_GT(0.5 * (z_one * z_one - z_half * z_half), 100.0);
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

// The weight multiplies each model's summed log-likelihood: the same posterior as a full weight
// on log-likelihoods so many times smaller, so 5 trials weighed 0.2 count as 1 trial weighed 1.
TEST(DamageInference, TheEvidenceWeightScalesTheLogLikelihoods) {
  InferenceParams weighted, full;
  weighted.evidence_weight = 0.2;
  full.evidence_weight = 1;
  const std::vector<double> log_likelihoods = {-50.0, -60.0, -40.0};
  const std::vector<double> a = posterior(log_likelihoods, weighted),
                            b = posterior(std::vector<double>{-10.0, -12.0, -8.0}, full);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-12) << k;
  // A difference of 10 nats moves at full weight, not at a fifth of it.
  EXPECT_EQ(candidate_to_move_to(posterior(log_likelihoods, full), full),
            std::optional<std::size_t>(1));
  EXPECT_FALSE(candidate_to_move_to(a, weighted));
  for (double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    weighted.evidence_weight = bad;
    EXPECT_THROW(validate(weighted), core::InputError) << bad;
  }
}

TEST(DamageInference, ScoringPicksTheTrueCandidate) {
  const InferenceParams p = independent_trials();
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
        log_likelihoods[k] +=
            trial_log_likelihood(models[k].predict(c), {c, m.performance, m.attitude}, p);
    }
    const std::vector<double> post = posterior(log_likelihoods, p);
    EXPECT_EQ(candidate_to_move_to(post, p), std::optional<std::size_t>(truth)) << truth;
  }
}

// Every trial lost, as on a quadruped with a leg lost: the body leans toward the broken
// parameter's side, by how hard that parameter drives it.
class LeaningModel final : public adaptation::SelfModel {
 public:
  explicit LeaningModel(int broken) : broken_(broken) {}
  std::size_t parameter_count() const override { return kParameters; }
  std::optional<adaptation::Prediction> predict(std::span<const double> p) const override {
    const double side = broken_ % 2 ? 1.0 : -1.0, lean = 0.3 + 0.2 * p[broken_];
    return adaptation::Prediction{
        .performance = 0.1,
        .tracked = false,
        .attitude = adaptation::Attitude{0.1 * (broken_ / 2 - 1.0), side * lean, 0.9}};
  }

 private:
  int broken_;
};

// How the scoring ranks the candidates after 12 lost trials of the robot that is candidate
// `truth`, its attitude read with noise (or not read at all).
std::optional<std::size_t> scored_leaning_candidate(int truth, bool reads_attitude) {
  const InferenceParams p;
  const LeaningModel robot(truth);
  std::vector<double> log_likelihoods(1 + kParameters, 0.0);
  core::Rng rng(truth + 1);
  for (int trial = 1; trial <= 12; ++trial) {
    adaptation::Parameters c(kParameters);
    for (double& v : c) v = 0.25 * rng.below(5);
    Observation o{c, std::nullopt, robot.predict(c)->attitude};
    o.attitude->left += rng.normal(0.0, 0.02);
    if (!reads_attitude) o.attitude.reset();
    log_likelihoods[0] += trial_log_likelihood(ToyModel(-1).predict(c), o, p);
    for (std::size_t k = 0; k < kParameters; ++k)
      log_likelihoods[k + 1] +=
          trial_log_likelihood(LeaningModel(static_cast<int>(k)).predict(c), o, p);
  }
  return candidate_to_move_to(posterior(log_likelihoods, p), p);
}

TEST(DamageInference, TheAttitudeOfLostTrialsTellsTheCandidatesApart) {
  for (int truth = 0; truth < static_cast<int>(kParameters); ++truth) {
    EXPECT_EQ(scored_leaning_candidate(truth, true), std::optional<std::size_t>(truth)) << truth;
    // The losses alone cannot: every candidate predicts every one.
    EXPECT_FALSE(scored_leaning_candidate(truth, false)) << truth;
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
  v.self_model_update = independent_trials();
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
  v.self_model_update = independent_trials();
  ToyModel undamaged(-1);
  ToyRobot robot(-1);
  regression::GaussianProcess gp;
  const Result r = run_variant(small(), v, undamaged, robot, gp, 5, nullptr, toy_candidates());
  EXPECT_TRUE(r.model_updates.empty());
}

// A walker that every trial loses, as a quadruped with a leg lost: parameter `broken` gives no
// progress, and the body leans toward its side, by how hard that parameter drives it. As a
// model it may say instead that a gait sparing the broken parameter (at 0) is tracked.
class LeaningWalker final : public adaptation::SelfModel {
 public:
  LeaningWalker(int broken, bool tracks_spared) : broken_(broken), tracks_spared_(tracks_spared) {}
  std::size_t parameter_count() const override { return kParameters; }
  std::optional<adaptation::Prediction> predict(std::span<const double> p) const override {
    std::optional<adaptation::Prediction> prediction = ToyModel(broken_).predict(p);
    prediction->tracked = tracks_spared_ && p[broken_] == 0;
    prediction->attitude = LeaningModel(broken_).predict(p)->attitude;
    return prediction;
  }

 private:
  int broken_;
  bool tracks_spared_;
};

class LeaningRobot final : public adaptation::Robot {
 public:
  explicit LeaningRobot(int broken) : model_(broken, false) {}
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    adaptation::Attitude a = *model_.predict(p)->attitude;
    a.left += core::Rng(id).normal(0.0, 0.02);
    return {.lost_reason = "lost", .duration = 13, .attitude = a};
  }

 private:
  LeaningWalker model_;
};

CandidateSource leaning_candidates(bool track_spared) {
  return [track_spared](const std::vector<std::string>& items) {
    std::vector<CandidateModel> out;
    if (!items.empty()) return out;
    for (std::size_t k = 0; k < kParameters; ++k)
      out.push_back({{fmt::format("p{}", k)},
                     std::make_shared<LeaningWalker>(static_cast<int>(k), track_spared)});
    return out;
  };
}

// Every trial lost: once the update has inferred the damage from how they lean, the model's
// choice when blind takes the inferred model's best F_self; choosing by the discrepancies
// learned (no progress in every trial) takes a gait that goes less far. An inferred model that
// predicts some gaits tracked is not trusted so: its losses are learned.
TEST(DamageInference, WhenEveryTrialIsLostTheInferredModelChooses) {
  auto final_choice = [](bool model_trusted_while_blind, bool tracks_spared = false) {
    Variant v;
    v.chosen_transfers = true;
    v.learn_lost_trials = true;
    v.self_model_update = independent_trials();
    v.model_trusted_while_blind = model_trusted_while_blind;
    ToyModel undamaged(-1);
    LeaningRobot robot(3);
    regression::GaussianProcess gp;
    const Result r = run_variant(small(), v, undamaged, robot, gp, 5, nullptr,
                                 leaning_candidates(tracks_spared));
    EXPECT_FALSE(r.best_measured);
    EXPECT_EQ(r.model_updates.size(), 1u);
    if (!r.model_updates.empty()) {
      EXPECT_EQ(r.model_updates[0].items, std::vector<std::string>{"p3"});
    }
    // After the move, the losses the inferred model predicts are not learned when it is
    // trusted: nothing is left to predict a discrepancy from.
    for (const Transfer& t : r.transfers)
      if (!r.model_updates.empty() && t.trial_id > r.model_updates[0].after_trial) {
        EXPECT_NE(t.predicted_discrepancy.has_value(), model_trusted_while_blind && !tracks_spared)
            << t.trial_id;
      }
    double best_self = -INFINITY;  // the inferred model's best on the final front
    for (const ParetoEntry& e : r.pareto) best_self = std::max(best_self, e.self_performance);
    EXPECT_TRUE(r.transfers.back().final_choice);
    return std::pair(r.transfers.back().self_performance, best_self);
  };
  const auto [chosen, best] = final_choice(true);
  EXPECT_EQ(chosen, best);
  EXPECT_GT(chosen, 0.4);  // of 0.5, all parameters but the broken one at 1
  EXPECT_LT(final_choice(false).first, chosen - 0.1);
  final_choice(true, true);  // its losses learned after the move (checked inside)
  Variant without_update;
  without_update.model_trusted_while_blind = true;
  EXPECT_THROW(validate(without_update), core::InputError);
}

// A model that says parameter 2 drives the robot most and loses its tracking past 0.5 (as a
// hexapod's self-model's best gaits slide on its belly); the robot is that model, measured with
// noise when tracked.
class TiltingModel final : public adaptation::SelfModel {
 public:
  std::size_t parameter_count() const override { return kParameters; }
  std::optional<adaptation::Prediction> predict(std::span<const double> p) const override {
    return adaptation::Prediction{
        .performance = 0.1 * std::accumulate(p.begin(), p.end(), 0.0) + p[2],
        .descriptor = {p.begin(), p.end()},
        .tracked = p[2] <= 0.5};
  }
};

class TiltingRobot final : public adaptation::Robot {
 public:
  adaptation::Measurement trial(std::span<const double> p, std::uint64_t id) override {
    const adaptation::Prediction truth = *TiltingModel().predict(p);
    if (!truth.tracked) return {.lost_reason = "lost", .duration = 13};
    return {.performance = truth.performance + core::Rng(id).normal(0.0, 0.02), .duration = 13};
  }
};

// The undamaged model is never trusted so: its first trial (its best F_self) is lost as it
// predicts, and is learned (the next trial has a discrepancy predicted from it) with or without
// trust while blind, and the two runs are the same.
TEST(DamageInference, TheUndamagedModelsPredictedLossesAreLearned) {
  auto run_on = [](bool trusted) {
    Variant v;
    v.chosen_transfers = true;
    v.learn_lost_trials = true;
    v.self_model_update = independent_trials();
    v.model_trusted_while_blind = trusted;
    regression::GaussianProcess gp;
    const CandidateSource none = [](const std::vector<std::string>&) {
      return std::vector<CandidateModel>{};
    };
    const TiltingModel model;
    TiltingRobot robot;
    return run_variant(small(), v, model, robot, gp, 5, nullptr, none);
  };
  const Result trusted = run_on(true), learned = run_on(false);
  ASSERT_FALSE(trusted.transfers[0].measurement.performance);
  EXPECT_TRUE(trusted.transfers[1].predicted_discrepancy);
  ASSERT_EQ(trusted.transfers.size(), learned.transfers.size());
  for (std::size_t i = 0; i < trusted.transfers.size(); ++i)
    EXPECT_EQ(trusted.transfers[i].parameters, learned.transfers[i].parameters) << i;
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
