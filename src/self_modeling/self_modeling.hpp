#pragma once
// Bongard's self-modeling (Bongard, Zykov & Lipson 2006) as the T-Resilience paper ran it
// (appendix D.3, Algorithm 4): a population of candidate models of the robot is evolved to
// predict the robot's orientation after the actions done so far; every
// `generations_per_action` generations the robot performs the action on which the models
// disagree most (largest variance of their predictions) and its reading joins the training
// set. After the last action, controllers are optimized in the best model with NSGA-II and
// the best of the front (largest displacement in that model) is tried once on the robot.
//
// The models are evolved by NSGA-II on three objectives: the prediction error, the number of
// genes changed from the initial model (parsimony: without it, genes no action has tested yet
// drift at random and the chosen model is changed everywhere), and diversity (mean distance
// to the others, which keeps the models disagreeing where no action has looked yet). The
// chosen model has the lowest error, the fewest changes among equals.
//
// Generic: it knows a ModelFamily, an ActionRobot and a Robot, nothing of legs. It writes
// nothing: progress goes to an Observer, the outcome is the returned Result.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "adaptation/robot.hpp"

namespace tres::self_modeling {

// A candidate model: one level index per gene.
using ModelGenome = std::vector<int>;

// The family of candidate models an algorithm searches.
class ModelFamily {
 public:
  virtual ~ModelFamily() = default;
  virtual std::vector<int> gene_levels() const = 0;  // number of levels of each gene
  virtual ModelGenome initial_model() const = 0;     // e.g. the undamaged robot
  // Models that behave identically map to one genome (for caching); identity by default.
  // Genes that do not matter should take the initial model's values: parsimony counts the
  // canonical genes that differ from the initial model's.
  virtual ModelGenome canonical(const ModelGenome& genome) const { return genome; }
  virtual std::size_t action_count() const = 0;
  // The orientation the model predicts after each action, empty where its simulation failed.
  // Deterministic and thread-safe.
  virtual std::vector<std::optional<adaptation::Orientation>> predict(
      const ModelGenome& genome, std::span<const std::size_t> actions) const = 0;
  // The model as a simulator of controllers, for the controller optimization.
  virtual std::unique_ptr<adaptation::SelfModel> controller_model(
      const ModelGenome& genome) const = 0;
};

enum class Budget { tests, time };

// Defaults are the paper's `tests` variant (appendix D.3); the controller optimization's
// sizes are not given by the paper: T-Resilience's (population 100, 1000 generations).
struct Params {
  std::size_t actions = 25;  // robot actions (`time` variant: 11)
  std::size_t model_population = 36;
  std::size_t generations_per_action = 80;  // 25 x 80 = 2000 model generations
  double model_mutation = 0.10;             // per gene and offspring: another level
  std::size_t controller_population = 100;
  std::size_t controller_generations = 1000;
  int controller_levels = 5;  // each controller parameter in {0, 0.25, ..., 1}
  double controller_mutation = 0.10;
};

// The paper's settings for a budget: `tests` 25 actions, `time` 11 (the model reached after
// 25 minutes of self-modeling in the paper's runs).
Params paper_params(Budget budget);
// Throws core::InputError naming the bad parameter.
void validate(const Params& params);

struct ActionRecord {
  std::uint64_t trial_id = 0;  // 1..actions, in order
  std::size_t action = 0;
  std::size_t generation = 0;  // model generations completed before it
  double disagreement = 0;     // variance of the models' predictions (roll + pitch) [rad^2]
  adaptation::ActionMeasurement measurement;
};

struct ModelGenerationReport {
  std::size_t generation = 0, generations = 0;  // completed, planned
  std::size_t actions = 0;                      // done so far
  double best_error = 0;        // smallest mean squared prediction error in the population [rad^2]
  std::size_t predictions = 0;  // model predictions (model x action) asked so far
  std::size_t simulated = 0;    // of those, simulated (the rest came from the cache)
};

struct ControllerGenerationReport {
  std::size_t generation = 0, generations = 0;
  double best_self_performance = 0;  // in the chosen model
  std::size_t evaluations = 0;
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_model_generation(const ModelGenerationReport&) {}
  virtual void on_action(const ActionRecord&) {}
  virtual void on_controller_generation(const ControllerGenerationReport&) {}
  virtual void on_gait_trial(std::uint64_t /*trial_id*/, const adaptation::Measurement&) {}
};

struct Result {
  ModelGenome model;       // the chosen model (lowest prediction error), canonical form
  double model_error = 0;  // its mean squared prediction error on the recorded actions [rad^2]
  std::vector<ActionRecord> actions;    // every action done, in order
  adaptation::Parameters controller;    // the best of the final front, tried on the robot
  double self_performance = 0;          // its performance in the chosen model
  std::uint64_t gait_trial_id = 0;      // actions + 1
  adaptation::Measurement measurement;  // what the robot reported of it
  std::size_t action_trials = 0, gait_trials = 0;
  double robot_time = 0;  // actions and the gait trial [s]
  std::size_t model_predictions = 0, model_simulations = 0, controller_evaluations = 0;
};

// The squared error a model scores on an action it cannot predict: the largest possible
// (roll and pitch each off by pi).
double unpredicted_action_error();

// Runs Algorithm 4. Robot trial ids: actions 1..actions, then the gait trial. The seed fixes
// the run whatever the number of threads.
Result run(const Params& params, const ModelFamily& models, adaptation::ActionRobot& action_robot,
           adaptation::Robot& gait_robot, std::uint64_t seed, Observer* observer = nullptr);

}  // namespace tres::self_modeling
