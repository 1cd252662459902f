#pragma once
// Named variants of T-Resilience (not the paper's; its Algorithm 1 is the default, unchanged):
// each switch below changes one thing, and `tres adapt --algorithm` names the ladder of them
// (harness/algorithms/t_resilience_variants.cpp). They need a regressor with a predictive
// variance.
#include <optional>
#include <string>

#include "resilience/damage_inference.hpp"

namespace tres::resilience {

struct Variant {
  // The next trial is the population member of largest UCB (acquisition.hpp) instead of a
  // random one.
  bool chosen_transfers = false;
  double kappa = 1.0;  // the UCB's weight of the discrepancy's standard deviation
  // A trial whose tracking was lost is learned as a discrepancy of |F_self| (the robot
  // measured no progress) instead of being discarded: the robot paid for it.
  bool learn_lost_trials = false;
  // Stop (without the final choice) once a measured performance reaches this fraction of the
  // best predicted robot performance in the population, max(F_self - predicted discrepancy).
  std::optional<double> stop_fraction;
  // A loss model: a Gaussian-process classifier (regression/gp_classifier.hpp) learns from the
  // trials made whether the robot's sensors keep track of a behaviour descriptor, and chosen
  // transfers weight each candidate's bound by that probability (acquisition.hpp).
  bool loss_model = false;
  // The self-model updated when the evidence for a damage is clear (damage_inference.hpp);
  // needs the candidate models of the robot.
  std::optional<InferenceParams> self_model_update;
  // A model inferred by the self-model update trusted while the robot is blind, when it says
  // the robot must be: while no trial has been measured and the model predicts every gait of
  // the population lost, a loss it predicted is not learned (it agrees with the model, and
  // says nothing of the distance), and a run that measures nothing makes its final choice by
  // the model's F_self alone. Where a damage makes every gait lost (a leg lost on a four-legged
  // robot), the discrepancies learned from losses would otherwise choose the gait that goes
  // least far. Where some gait is predicted tracked, losses are learned as no progress, which
  // steers the search to gaits the robot can measure: a self-model's best gaits are often ones
  // it predicts lost (the hexapod's slide on its belly or tilt), and trusting it there chose
  // gaits that did not transfer. The undamaged model is never trusted so: the robot is
  // damaged. Needs the self-model update.
  bool model_trusted_while_blind = false;
};

// core::InputError naming the bad field.
void validate(const Variant& variant);

}  // namespace tres::resilience
