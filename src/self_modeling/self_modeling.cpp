#include "self_modeling/self_modeling.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "optimizer/diversity.hpp"
#include "optimizer/evaluation_cache.hpp"
#include "optimizer/nsga2.hpp"
#include "optimizer/variation.hpp"

namespace tres::self_modeling {

Params paper_params(Budget budget) {
  Params p;
  p.actions = budget == Budget::tests ? 25 : 11;
  return p;
}

void validate(const Params& p) {
  auto refuse = [](const std::string& what) { throw core::InputError("self-modeling: " + what); };
  if (p.actions < 1) refuse("at least one action is needed");
  if (p.model_population < 2) refuse("the model population must be at least 2");
  if (p.generations_per_action < 1) refuse("generations per action must be at least 1");
  if (p.controller_population < 4) refuse("the controller population must be at least 4");
  if (p.controller_generations < 1) refuse("controller generations must be at least 1");
  if (p.controller_levels < 2) refuse("controller levels must be at least 2");
  for (double m : {p.model_mutation, p.controller_mutation})
    if (!(m >= 0 && m <= 1)) refuse("mutation probabilities must be in [0, 1]");
}

double unpredicted_action_error() {
  return 2 * std::numbers::pi * std::numbers::pi;
}

namespace {

using adaptation::Orientation;
using optimizer::ObjectiveVector;

// Each gene has its own number of levels; a mutated gene takes another of its levels, drawn
// uniformly, so that a length can go to 0 (the part deleted) in one mutation. Mutation only.
class LevelMutation {
 public:
  LevelMutation(std::vector<int> levels, double gene_probability)
      : levels_(std::move(levels)), p_(gene_probability) {}
  std::pair<ModelGenome, ModelGenome> crossover(const ModelGenome& a, const ModelGenome& b,
                                                core::Rng&) const {
    return {a, b};
  }
  void mutate(ModelGenome& genome, core::Rng& rng) const {
    for (std::size_t g = 0; g < genome.size(); ++g) {
      if (levels_[g] < 2 || !rng.chance(p_)) continue;
      const int other = static_cast<int>(rng.below(levels_[g] - 1));
      genome[g] = other < genome[g] ? other : other + 1;
    }
  }
  std::vector<double> unit(const ModelGenome& genome) const {
    std::vector<double> u;
    for (std::size_t g = 0; g < genome.size(); ++g)
      u.push_back(levels_[g] > 1 ? double(genome[g]) / (levels_[g] - 1) : 0.0);
    return u;
  }

 private:
  std::vector<int> levels_;
  double p_;
};

using ModelOptimizer = optimizer::Nsga2<ModelGenome, LevelMutation>;
using ControllerOptimizer =
    optimizer::Nsga2<optimizer::DiscreteGenome, optimizer::DiscreteMutation>;
// Key: the canonical model genome followed by the action.
using PredictionCache = optimizer::EvaluationCache<int, std::optional<Orientation>>;

double squared_error(const Orientation& predicted, const Orientation& measured) {
  const double roll = std::remainder(predicted.roll - measured.roll, 2 * std::numbers::pi);
  const double pitch = predicted.pitch - measured.pitch;
  return roll * roll + pitch * pitch;
}

class SelfModeling {
 public:
  SelfModeling(const Params& params, const ModelFamily& family, adaptation::ActionRobot& actions,
               adaptation::Robot& gait, std::uint64_t seed, Observer* observer)
      : params_(params),
        family_(family),
        action_robot_(actions),
        gait_robot_(gait),
        seed_(seed),
        observer_(observer),
        variation_(family.gene_levels(), params.model_mutation),
        models_({params.model_population}, variation_, model_problem(), core::derive_seed(seed, 0)),
        ties_(core::derive_seed(seed, 1)) {}

  Result run() {
    // Every model starts as the initial (undamaged) one, as the paper does after damage.
    std::vector<ModelGenome> population(params_.model_population, family_.initial_model());
    for (std::size_t i = 0; i < params_.actions; ++i) {
      perform(select_action(population));
      if (i == 0)
        models_.initialize(population);
      else
        models_.rescore([this](const ModelGenome& g, std::span<double> objectives) {
          objectives[0] = -error_of(g);
        });
      for (std::size_t g = 0; g < params_.generations_per_action; ++g) {
        models_.step();
        keep_only_population_in_cache();
        report_model_generation();
      }
      population.clear();
      for (const auto& individual : models_.population()) population.push_back(individual.genome);
    }
    return optimize_controllers(best_model());
  }

 private:
  optimizer::Problem<ModelGenome> model_problem() {
    optimizer::Problem<ModelGenome> p;
    p.evaluate = [this](const ModelGenome& g) -> std::optional<ObjectiveVector> {
      return ObjectiveVector{-error_of(g), -double(changes_of(g))};
    };
    p.population_objectives = [this](const ModelOptimizer::Population& population) {
      std::vector<std::vector<double>> points;
      for (const auto& individual : population)
        points.push_back(variation_.unit(individual.genome));
      std::vector<ObjectiveVector> rows;
      for (double d : optimizer::mean_distance_to_others(points)) rows.push_back({d});
      return rows;
    };
    return p;
  }

  // Predictions of `actions` by the model, from the cache where possible; the rest is
  // simulated in one go (one settling for all of them).
  std::vector<std::optional<Orientation>> predictions(const ModelGenome& genome,
                                                      std::span<const std::size_t> actions) {
    const ModelGenome canonical = family_.canonical(genome);
    std::vector<std::optional<Orientation>> out(actions.size());
    std::vector<std::size_t> missing, where;
    for (std::size_t k = 0; k < actions.size(); ++k) {
      if (auto hit = cache_->find(key(canonical, actions[k])))
        out[k] = *hit;
      else
        missing.push_back(actions[k]), where.push_back(k);
    }
    predictions_asked_.fetch_add(actions.size(), std::memory_order_relaxed);
    if (missing.empty()) return out;
    simulated_.fetch_add(missing.size(), std::memory_order_relaxed);
    const auto computed = family_.predict(canonical, missing);
    for (std::size_t k = 0; k < missing.size(); ++k) {
      out[where[k]] = computed[k];
      cache_->insert(key(canonical, missing[k]), computed[k]);
    }
    return out;
  }

  static ModelGenome key(ModelGenome canonical, std::size_t action) {
    canonical.push_back(static_cast<int>(action));
    return canonical;
  }

  // Mean squared error on the recorded actions (an unpredictable action counts the most).
  double error_of(const ModelGenome& genome) {
    if (recorded_actions_.empty()) return 0.0;
    const auto predicted = predictions(genome, recorded_actions_);
    double sum = 0;
    for (std::size_t k = 0; k < predicted.size(); ++k)
      sum += predicted[k] ? squared_error(*predicted[k], recorded_readings_[k])
                          : unpredicted_action_error();
    return sum / predicted.size();
  }

  // Parsimony: how many genes of the canonical model differ from the initial model's.
  std::size_t changes_of(const ModelGenome& genome) const {
    const ModelGenome canonical = family_.canonical(genome);
    std::size_t changes = 0;
    for (std::size_t g = 0; g < canonical.size(); ++g) changes += canonical[g] != initial_[g];
    return changes;
  }

  struct Choice {
    std::size_t action;
    double disagreement;
  };

  // Every action on every model; the action with the largest variance of the predictions
  // (roll variance + pitch variance) wins, ties broken at random.
  Choice select_action(const std::vector<ModelGenome>& population) {
    std::vector<std::size_t> all(family_.action_count());
    for (std::size_t a = 0; a < all.size(); ++a) all[a] = a;
    std::vector<std::vector<std::optional<Orientation>>> table(population.size());
    tbb::parallel_for(std::size_t{0}, population.size(),
                      [&](std::size_t m) { table[m] = predictions(population[m], all); });
    std::vector<double> variance(all.size(), 0.0);
    for (std::size_t a = 0; a < all.size(); ++a) {
      std::vector<Orientation> values;
      for (const auto& row : table)
        if (row[a]) values.push_back(*row[a]);
      if (values.size() < 2) continue;
      double roll = 0, pitch = 0;
      for (const auto& v : values) roll += v.roll, pitch += v.pitch;
      roll /= values.size(), pitch /= values.size();
      for (const auto& v : values)
        variance[a] += ((v.roll - roll) * (v.roll - roll) + (v.pitch - pitch) * (v.pitch - pitch)) /
                       (values.size() - 1);
    }
    const double most = *std::max_element(variance.begin(), variance.end());
    std::vector<std::size_t> best;
    for (std::size_t a = 0; a < all.size(); ++a)
      if (variance[a] >= most * (1 - 1e-9)) best.push_back(a);
    const std::size_t chosen = best[ties_.below(best.size())];
    return {chosen, variance[chosen]};
  }

  void perform(const Choice& choice) {
    ActionRecord record;
    record.trial_id = actions_done_.size() + 1;
    record.action = choice.action;
    record.generation = models_.generation();
    record.disagreement = choice.disagreement;
    record.measurement = action_robot_.act(choice.action, record.trial_id);
    robot_time_ += record.measurement.duration;
    if (record.measurement.orientation) {
      recorded_actions_.push_back(choice.action);
      recorded_readings_.push_back(*record.measurement.orientation);
    }
    actions_done_.push_back(record);
    if (observer_) observer_->on_action(record);
  }

  // Model predictions are deterministic: forgetting them changes no answer. Keeping only the
  // population's bounds memory while clones and survivors still hit.
  void keep_only_population_in_cache() {
    auto kept = std::make_unique<PredictionCache>();
    for (const auto& individual : models_.population()) {
      const ModelGenome canonical = family_.canonical(individual.genome);
      for (std::size_t a = 0; a < family_.action_count(); ++a) {
        const ModelGenome k = key(canonical, a);
        if (auto value = cache_->find(k)) kept->insert(k, *value);
      }
    }
    cache_ = std::move(kept);
  }

  void report_model_generation() {
    if (!observer_) return;
    ModelGenerationReport r;
    r.generation = models_.generation();
    r.generations = params_.actions * params_.generations_per_action;
    r.actions = actions_done_.size();
    r.best_error = best_individual().second;
    r.predictions = predictions_asked_.load();
    r.simulated = simulated_.load();
    observer_->on_model_generation(r);
  }

  // The lowest error; among equals the fewest changes, then the first in population order.
  std::pair<ModelGenome, double> best_individual() const {
    std::optional<std::pair<ModelGenome, double>> best;
    double best_changes = 0;
    for (const auto& individual : models_.population()) {
      if (!individual.valid) continue;
      const double error = -individual.objectives[0], changes = -individual.objectives[1];
      if (!best || error < best->second || (error == best->second && changes < best_changes))
        best = {individual.genome, error}, best_changes = changes;
    }
    if (!best) throw std::runtime_error("self-modeling: no model of the population is valid");
    return *best;
  }

  std::pair<ModelGenome, double> best_model() const {
    auto [genome, error] = best_individual();
    return {family_.canonical(genome), error};
  }

  Result optimize_controllers(const std::pair<ModelGenome, double>& model) {
    const std::unique_ptr<adaptation::SelfModel> simulator = family_.controller_model(model.first);
    const optimizer::DiscreteMutation variation(
        {simulator->parameter_count(), params_.controller_levels, params_.controller_mutation});
    auto cache = std::make_unique<optimizer::EvaluationCache<int, std::optional<double>>>();
    optimizer::Problem<optimizer::DiscreteGenome> problem;
    problem.evaluate = [&](const optimizer::DiscreteGenome& g) -> std::optional<ObjectiveVector> {
      const auto performance = cache->get_or_compute(g, [&](const optimizer::DiscreteGenome& k) {
        const auto prediction = simulator->predict(variation.to_unit_interval(k));
        return prediction ? std::optional(prediction->performance) : std::nullopt;
      });
      if (!performance) return std::nullopt;
      return ObjectiveVector{*performance};
    };
    problem.population_objectives = [&](const ControllerOptimizer::Population& population) {
      std::vector<std::vector<double>> points;
      for (const auto& individual : population)
        points.push_back(variation.to_unit_interval(individual.genome));
      std::vector<ObjectiveVector> rows;
      for (double d : optimizer::mean_distance_to_others(points)) rows.push_back({d});
      return rows;
    };
    ControllerOptimizer controllers({params_.controller_population}, variation, problem,
                                    core::derive_seed(seed_, 2));
    controllers.initialize([&](core::Rng& rng) { return variation.random(rng); });
    for (std::size_t g = 0; g < params_.controller_generations; ++g) {
      controllers.step();
      auto kept = std::make_unique<optimizer::EvaluationCache<int, std::optional<double>>>();
      for (const auto& individual : controllers.population())
        if (auto v = cache->find(individual.genome)) kept->insert(individual.genome, *v);
      cache = std::move(kept);
      if (observer_) {
        ControllerGenerationReport r{controllers.generation(), params_.controller_generations,
                                     best_on_front(controllers).objectives[0],
                                     controllers.evaluations()};
        observer_->on_controller_generation(r);
      }
    }

    Result result;
    result.model = model.first;
    result.model_error = model.second;
    result.actions = actions_done_;
    const auto& chosen = best_on_front(controllers);
    result.controller = variation.to_unit_interval(chosen.genome);
    result.self_performance = chosen.objectives[0];
    result.gait_trial_id = actions_done_.size() + 1;
    result.measurement = gait_robot_.trial(result.controller, result.gait_trial_id);
    if (observer_) observer_->on_gait_trial(result.gait_trial_id, result.measurement);
    result.action_trials = actions_done_.size();
    result.gait_trials = 1;
    result.robot_time = robot_time_ + result.measurement.duration;
    result.model_predictions = predictions_asked_.load();
    result.model_simulations = simulated_.load();
    result.controller_evaluations = controllers.evaluations();
    return result;
  }

  // The front's individual with the largest performance in the model (first among equals).
  static const optimizer::Individual<optimizer::DiscreteGenome>& best_on_front(
      const ControllerOptimizer& controllers) {
    const optimizer::Individual<optimizer::DiscreteGenome>* best = nullptr;
    for (const auto& individual : controllers.population())
      if (individual.valid && individual.rank == 0 &&
          (!best || individual.objectives[0] > best->objectives[0]))
        best = &individual;
    if (!best) throw std::runtime_error("self-modeling: every controller simulation failed");
    return *best;
  }

  const Params& params_;
  const ModelFamily& family_;
  adaptation::ActionRobot& action_robot_;
  adaptation::Robot& gait_robot_;
  std::uint64_t seed_;
  Observer* observer_;
  LevelMutation variation_;
  ModelGenome initial_ = family_.canonical(family_.initial_model());
  std::unique_ptr<PredictionCache> cache_ = std::make_unique<PredictionCache>();
  ModelOptimizer models_;
  core::Rng ties_;  // which of equally disputed actions: a stream of its own
  std::vector<std::size_t> recorded_actions_;  // actions with a reading, in order
  std::vector<Orientation> recorded_readings_;
  std::vector<ActionRecord> actions_done_;
  double robot_time_ = 0;
  std::atomic<std::size_t> predictions_asked_{0}, simulated_{0};
};

}  // namespace

Result run(const Params& params, const ModelFamily& models, adaptation::ActionRobot& action_robot,
           adaptation::Robot& gait_robot, std::uint64_t seed, Observer* observer) {
  validate(params);
  if (models.action_count() == 0)
    throw core::InputError("self-modeling: the family has no actions");
  if (models.gene_levels().size() != models.initial_model().size())
    throw core::InputError("self-modeling: the initial model does not fit the family's genes");
  return SelfModeling(params, models, action_robot, gait_robot, seed, observer).run();
}

}  // namespace tres::self_modeling
