#pragma once
// The self-model updated when the damage is strong (the paper's discussion, section 6): a
// variant of T-Resilience keeps candidate self-models of the damaged robot, each the model in
// use with one more damage item (a leg lost, a joint unpowered, a joint blocked: whatever the
// platform's description allows), scores them against the trials already made, and moves the
// search to the most likely one once the evidence is clear. It never reads the damage: the
// candidates come from the description, the evidence from the robot's own sensors.
//
// Evidence of one trial under a model that predicts displacement F, whether the robot's
// sensors would keep track, and the body's mean attitude A:
//   tracked, measured m:  P(tracked | prediction) t(m - F; gap)
//   lost:                 P(lost | prediction)
// with P(lost | predicted lost) = lost_if_predicted_lost and P(lost | predicted tracked) =
// lost_if_predicted_tracked; times, when the robot reported an attitude a (tracked or lost),
// t(a - A; tracked_attitude or lost_attitude, as the model predicted) for each of its three
// components. t is Student's density of a scale and degrees of freedom: its heavy tails keep a
// trial the model explains very badly from weighing much more than one it explains badly. An
// inertial sensor keeps reading when the
// odometry is lost, so a lost trial still says where the body leaned. A prediction that
// diverged counts as predicted lost, with no F and a level attitude (a tracked trial then has
// the density of a displacement of 0). The model in use has prior
// mass `current_prior`, the candidates share the rest equally; a candidate whose posterior,
// with each model's summed log-likelihood multiplied by `evidence_weight`, reaches
// `move_posterior` becomes the model in use.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "adaptation/robot.hpp"

namespace tres::resilience {

// The log of Student's t density of x (a difference measured - predicted), of `scale` and
// `dof` degrees of freedom.
double log_student_t(double x, double scale, double dof);

// The defaults were measured where the self-model is right, on the trials a search makes: the
// 130 trials of five T-Resilience runs on the undamaged hexapod (scripts/calibrate-inference.py;
// each Student t fitted by maximum likelihood): 36 of the 38 trials the model predicted lost were
// lost, 3 of the 92 it predicted tracked (Laplace's rule: 37/40 and 4/94).
struct InferenceParams {
  // Measured - predicted displacement of the tracked trials [m].
  double gap_scale = 0.050, gap_dof = 3;
  // Each component of the mean up vector, on the trials the model predicts tracked, and lost.
  double tracked_attitude_scale = 0.006, tracked_attitude_dof = 2;
  double lost_attitude_scale = 0.021, lost_attitude_dof = 1;
  double lost_if_predicted_lost = 0.925;     // in (0, 1)
  double lost_if_predicted_tracked = 0.043;  // in (0, 1)
  double current_prior = 0.5;                // in (0, 1): a damage is not yet evidence
  double move_posterior = 0.95;              // in (0, 1)
  // In (0, 1]: what the summed log-likelihoods are multiplied by. The densities treat trials
  // as independent, but the reality gap is the same robot's in every trial, so a wrong extra
  // item that absorbs part of it gains in all of them. The value: the largest of 1, 0.5, 0.33,
  // 0.25, 0.2 with which no development journal, replayed from its right model, moved away from
  // it (scripts/calibrate-tempering.py; docs/loss-and-damage-models.md).
  double evidence_weight = 0.2;
  std::size_t max_moves = 2;  // damage items at most in the model in use
};
// core::InputError naming the bad field.
void validate(const InferenceParams& params);

// A self-model of the robot with a damage: the items of its damage (the platform's text of
// each, e.g. "lose:2") and the model.
struct CandidateModel {
  std::vector<std::string> items;
  std::shared_ptr<const adaptation::SelfModel> model;
};
std::string damage_text(const std::vector<std::string>& items);  // "lose:2+block:4", or "none"

// The candidate models one item beyond `items` (the damage of the model in use; empty: the
// undamaged self-model). Deterministic; may be called from any thread, never concurrently.
using CandidateSource =
    std::function<std::vector<CandidateModel>(const std::vector<std::string>& items)>;

// One trial as the robot reported it.
struct Observation {
  adaptation::Parameters parameters{};
  std::optional<double> measured{};                // empty when the robot's sensors lost track
  std::optional<adaptation::Attitude> attitude{};  // empty when the robot reported none
};

double trial_log_likelihood(const std::optional<adaptation::Prediction>& prediction,
                            const Observation& observed, const InferenceParams& params);

// The posterior probability of each model: [0] the model in use, then the candidates, from
// each model's summed log-likelihood of the same trials.
std::vector<double> posterior(std::span<const double> log_likelihoods,
                              const InferenceParams& params);

// The index (into the candidates) of the candidate to move to, if one's posterior reaches
// move_posterior.
std::optional<std::size_t> candidate_to_move_to(std::span<const double> posterior,
                                                const InferenceParams& params);

}  // namespace tres::resilience
