#include "resilience/t_resilience.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <set>
#include <string>

#include <tbb/parallel_for.h>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "optimizer/diversity.hpp"
#include "optimizer/evaluation_cache.hpp"
#include "optimizer/nsga2.hpp"
#include "optimizer/pareto.hpp"
#include "optimizer/variation.hpp"
#include "regression/gp_classifier.hpp"
#include "resilience/acquisition.hpp"

namespace tres::resilience {

std::size_t planned_trials(const Params& p) {
  return (p.generations + p.transfer_every - 1) / p.transfer_every + 1;
}

void validate(const Params& p) {
  auto refuse = [](const std::string& what) { throw core::InputError("T-Resilience: " + what); };
  if (p.population < 4)
    refuse(fmt::format("population is {}; it must be at least 4", p.population));
  if (p.generations < 1) refuse("generations must be at least 1");
  if (p.transfer_every < 1 || p.transfer_every > p.generations)
    refuse(
        fmt::format("transfer-every is {}; it must be between 1 and the number of generations ({})",
                    p.transfer_every, p.generations));
  if (p.levels < 2) refuse(fmt::format("levels is {}; it must be at least 2", p.levels));
  if (!(p.mutation_probability >= 0 && p.mutation_probability <= 1))
    refuse("mutation probability must be in [0, 1]");
  if (!std::isfinite(p.transferable_threshold))
    refuse("the transferability threshold must be finite");
}

namespace {

using optimizer::DiscreteGenome;
using optimizer::DiscreteMutation;
using optimizer::ObjectiveVector;
using Optimizer = optimizer::Nsga2<DiscreteGenome, DiscreteMutation>;
using Cache = optimizer::EvaluationCache<int, std::optional<adaptation::Prediction>>;

// Objectives, all maximized: F_self, minus the predicted discrepancy, then diversity (added
// by the population hook).
constexpr std::size_t kSelfPerformance = 0, kNegatedDiscrepancy = 1;

class TResilience {
 public:
  // `uncertain` is the same regressor when a variant needs its variance, else nullptr.
  TResilience(const Params& params, const Variant& variant, const adaptation::SelfModel& self_model,
              adaptation::Robot& robot, regression::Regressor& regression,
              const regression::UncertainRegressor* uncertain, std::uint64_t seed,
              Observer* observer, const CandidateSource& candidates, Opening* opening)
      : params_(params),
        variant_(variant),
        uncertain_(uncertain),
        self_model_(&self_model),
        candidate_source_(candidates),
        robot_(robot),
        regression_(regression),
        observer_(observer),
        opening_(opening),
        variation_({self_model.parameter_count(), params.levels, params.mutation_probability}),
        optimizer_({params.population}, variation_, problem(), core::derive_seed(seed, 0)),
        pick_(core::derive_seed(seed, 1)) {}

  Result run() {
    if (variant_.self_model_update) use_candidates(candidate_source_({}));
    optimizer_.initialize([this](core::Rng& rng) { return variation_.random(rng); });
    keep_only_population_in_cache();
    for (std::size_t generation = 0; generation < params_.generations; ++generation) {
      if (generation % params_.transfer_every == 0) {
        if (pending_) complete_transfer();
        if (stopped_early_) break;
        const auto [genome, from_opening] = next_transfer();
        start_transfer(genome, false, from_opening);
        if (stopped_early_) break;  // completed at once (not overlapping)
      }
      optimizer_.step();
      keep_only_population_in_cache();
      report_generation();
    }
    if (pending_) complete_transfer();
    return finish();
  }

 private:
  optimizer::Problem<DiscreteGenome> problem() {
    optimizer::Problem<DiscreteGenome> p;
    p.evaluate = [this](const DiscreteGenome& genome) -> std::optional<ObjectiveVector> {
      const std::optional<adaptation::Prediction> prediction = predict(genome);
      if (!prediction) return std::nullopt;
      return ObjectiveVector{prediction->performance,
                             -predicted_discrepancy(*prediction).value_or(0.0)};
    };
    // Mean distance to the current population, recomputed for everyone every generation.
    p.population_objectives = [this](const Optimizer::Population& population) {
      std::vector<std::vector<double>> points;
      for (const auto& individual : population)
        points.push_back(variation_.to_unit_interval(individual.genome));
      std::vector<ObjectiveVector> rows;
      for (double d : optimizer::mean_distance_to_others(points)) rows.push_back({d});
      return rows;
    };
    return p;
  }

  std::optional<adaptation::Prediction> predict(const DiscreteGenome& genome) {
    return cache_->get_or_compute(genome, [this](const DiscreteGenome& key) {
      simulations_.fetch_add(1, std::memory_order_relaxed);
      return self_model_->predict(variation_.to_unit_interval(key));
    });
  }

  // Whether the regression has learned from trials in the model in use: after a move to a
  // model that can simulate none of the trials made, the earlier fit (in the descriptors of the
  // model left) no longer holds.
  bool discrepancy_learned() const { return !rows_.empty() && regression_.fitted(); }

  // Empty until the regression has data: before any measurement nothing is known.
  std::optional<double> predicted_discrepancy(const adaptation::Prediction& prediction) const {
    if (!discrepancy_learned()) return std::nullopt;
    return regression_.predict(prediction.descriptor);
  }

  // Self-model results are deterministic, so forgetting them changes no answer; keeping only
  // the population's bounds memory (a descriptor is 600 numbers) while clones, the common
  // case of mutation-only breeding, still hit.
  void keep_only_population_in_cache() {
    auto kept = std::make_unique<Cache>();
    for (const auto& individual : optimizer_.population())
      if (auto value = cache_->find(individual.genome)) kept->insert(individual.genome, *value);
    cache_ = std::move(kept);
  }

  const optimizer::Individual<DiscreteGenome>& random_valid_individual() {
    std::vector<std::size_t> valid;
    const auto& population = optimizer_.population();
    for (std::size_t i = 0; i < population.size(); ++i)
      if (population[i].valid) valid.push_back(i);
    if (valid.empty())
      throw std::runtime_error(
          "T-Resilience: every self-model simulation of the population failed");
    return population[valid[pick_.below(valid.size())]];
  }

  // The next trial's controller and whether the opening chose it.
  std::pair<DiscreteGenome, bool> next_transfer() {
    if (std::optional<DiscreteGenome> genome = opening_transfer())
      return {std::move(*genome), true};
    return {(variant_.chosen_transfers ? chosen_individual() : random_valid_individual()).genome,
            false};
  }

  // The opening's next controller, while it goes on. One the model in use cannot simulate ends
  // it: such a trial would teach the discrepancy nothing.
  std::optional<DiscreteGenome> opening_transfer() {
    if (!opening_) return std::nullopt;
    std::optional<adaptation::Parameters> parameters = opening_->next();
    std::optional<DiscreteGenome> genome;
    if (parameters) genome = on_the_grid(*parameters);
    if (!genome || !predict(*genome)) {
      opening_ = nullptr;
      return std::nullopt;
    }
    return genome;
  }

  DiscreteGenome on_the_grid(const adaptation::Parameters& parameters) const {
    const double steps = params_.levels - 1;
    const auto off_grid = [&](double value) {
      const double level = std::round(value * steps);
      return std::abs(level - value * steps) > 1e-9 || level < 0 || level > steps;
    };
    if (parameters.size() != variation_.params().genes ||
        std::any_of(parameters.begin(), parameters.end(), off_grid))
      throw core::InputError(fmt::format(
          "T-Resilience: the opening's controller ({} parameters) is not on the grid of {} "
          "parameters of {} levels; make its map with the same levels",
          parameters.size(), variation_.params().genes, params_.levels));
    DiscreteGenome genome;
    for (double value : parameters) genome.push_back(static_cast<int>(std::round(value * steps)));
    return genome;
  }

  // Chosen transfers: the untried valid individual of largest UCB (acquisition.hpp); when every
  // one has been tried, a random one.
  const optimizer::Individual<DiscreteGenome>& chosen_individual() {
    const auto& population = optimizer_.population();
    std::vector<std::size_t> valid;
    std::vector<TransferCandidate> candidates;
    for (std::size_t i = 0; i < population.size(); ++i) {
      if (!population[i].valid) continue;
      valid.push_back(i);
      TransferCandidate c;
      c.self_performance = population[i].objectives[kSelfPerformance];
      if (discrepancy_learned())
        c.discrepancy = uncertain_->posterior(predict(population[i].genome)->descriptor);
      c.tried = tried_.contains(population[i].genome);
      if (variant_.loss_model && !tracking_rows_.empty() && tracking_.fitted())
        c.tracked_probability = tracking_.probability(predict(population[i].genome)->descriptor);
      candidates.push_back(c);
    }
    const std::optional<std::size_t> best = best_transfer(candidates, variant_.kappa);
    return best ? population[valid[*best]] : random_valid_individual();
  }

  // The population's best predicted robot performance, max(F_self - predicted discrepancy).
  double best_predicted_robot_performance() const {
    double best = -INFINITY;
    for (const auto& individual : optimizer_.population())
      if (individual.valid)
        best = std::max(best, individual.objectives[kSelfPerformance] +
                                  individual.objectives[kNegatedDiscrepancy]);
    return best;
  }

  // Starts a trial of `genome`: on another thread when overlapping (but never the final
  // choice, which nothing follows), otherwise completed at once.
  void start_transfer(const DiscreteGenome& genome, bool final_choice, bool from_opening) {
    Pending p;
    p.prediction = *predict(genome);
    tried_.insert(genome);
    Transfer& t = p.transfer;
    t.trial_id = transfers_.size() + 1;
    t.generation = optimizer_.generation();
    t.parameters = variation_.to_unit_interval(genome);
    t.self_performance = p.prediction.performance;
    t.predicted_discrepancy = predicted_discrepancy(p.prediction);
    t.final_choice = final_choice;
    t.opening = from_opening;
    const bool in_background = params_.overlap && !final_choice;
    p.measurement = std::async(in_background ? std::launch::async : std::launch::deferred,
                               [this, parameters = t.parameters, id = t.trial_id] {
                                 return robot_.trial(parameters, id);
                               });
    pending_ = std::move(p);
    if (!in_background) complete_transfer();
  }

  // Waits for the started trial's measurement and learns from it.
  void complete_transfer() {
    Pending p = std::move(*pending_);
    pending_.reset();
    Transfer& t = p.transfer;
    const auto waiting = std::chrono::steady_clock::now();
    t.measurement = p.measurement.get();
    robot_wait_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - waiting).count();
    t.learned_at = optimizer_.generation();
    if (t.measurement.performance)
      t.discrepancy = std::abs(t.self_performance - *t.measurement.performance);
    if (t.opening && opening_) opening_->learn(t.measurement);
    if (!t.final_choice) {
      observations_.push_back({t.parameters, t.measurement.performance, t.measurement.attitude});
      predictions_in_use_.push_back(p.prediction);
      learn(p.prediction, t.measurement.performance);
      if (variant_.self_model_update) weigh_evidence(p.prediction, t.trial_id);
    }
    if (!t.final_choice && variant_.stop_fraction && t.measurement.performance &&
        *t.measurement.performance >= *variant_.stop_fraction * best_predicted_robot_performance())
      stopped_early_ = true;
    transfers_.push_back(t);
    if (observer_) observer_->on_transfer(t);
  }

  // Learns one trial's discrepancy (a lost trial's only in a variant that learns them) and, with
  // a loss model, whether it was tracked; then re-predicts the population.
  void learn(const adaptation::Prediction& prediction, const std::optional<double>& measured) {
    // Until the robot's first measurement, which losses an inferred model leaves out depends on
    // its whole population (trusting_model_while_blind): every trial is learned again.
    if (blind_with_inferred_model(measured ? 1 : 0)) {
      relearn(predictions_in_use_);
      rescore();
      return;
    }
    if (variant_.loss_model) {
      tracking_rows_.push_back(prediction.descriptor);
      tracked_.push_back(measured.has_value());
      tracking_.fit(tracking_rows_, tracked_);
    }
    // Past the blind phase no model is trusted blind (learns_loss): a loss is learned if the
    // variant learns losses.
    if (!measured && !variant_.learn_lost_trials) return;
    rows_.push_back(prediction.descriptor);
    // A lost trial: the robot measured no progress.
    targets_.push_back(std::abs(prediction.performance - measured.value_or(0.0)));
    regression_.fit(rows_, targets_);
    rescore();
  }

  // Whether a lost trial predicted as `prediction` is learned (as no progress): always, but for
  // a loss the model in use predicted while it is `trusted` (trusting_model_while_blind).
  bool learns_loss(const adaptation::Prediction& prediction, bool trusted) const {
    return variant_.learn_lost_trials && (prediction.tracked || !trusted);
  }

  // Whether the model in use is trusted while the robot is blind (variants.hpp): it was
  // inferred from the trials (the undamaged one is known wrong, the robot being damaged), no
  // trial has been measured, and it predicts every gait of the population lost.
  bool trusting_model_while_blind() {
    return blind_with_inferred_model() && population_predicted_lost();
  }

  // A variant that trusts inferred models blind has one in use, and the robot has measured no
  // trial but `just_measured` (the one being learned): where that trust may apply.
  bool blind_with_inferred_model(std::size_t just_measured = 0) const {
    return variant_.model_trusted_while_blind && !model_updates_.empty() &&
           measured_trials() == just_measured;
  }

  bool population_predicted_lost() {
    for (const auto& individual : optimizer_.population()) {
      if (!individual.valid) continue;
      const std::optional<adaptation::Prediction> prediction = predict(individual.genome);
      if (prediction && prediction->tracked) return false;
    }
    return true;
  }

  std::size_t measured_trials() const {
    return std::count_if(observations_.begin(), observations_.end(),
                         [](const Observation& o) { return o.measured.has_value(); });
  }

  // Learns every trial made again, predicted as `predictions` (one per trial; empty: the model
  // cannot simulate it, and it teaches nothing).
  void relearn(const std::vector<std::optional<adaptation::Prediction>>& predictions) {
    rows_.clear();
    targets_.clear();
    tracking_rows_.clear();
    tracked_.clear();
    const bool trusted = trusting_model_while_blind();
    for (std::size_t i = 0; i < observations_.size(); ++i) {
      const std::optional<adaptation::Prediction>& prediction = predictions[i];
      if (!prediction) continue;
      const std::optional<double>& measured = observations_[i].measured;
      if (variant_.loss_model) {
        tracking_rows_.push_back(prediction->descriptor);
        tracked_.push_back(measured.has_value());
      }
      if (!measured && !learns_loss(*prediction, trusted)) continue;
      rows_.push_back(prediction->descriptor);
      targets_.push_back(std::abs(prediction->performance - measured.value_or(0.0)));
    }
    if (!rows_.empty()) regression_.fit(rows_, targets_);
    if (!tracking_rows_.empty()) tracking_.fit(tracking_rows_, tracked_);
  }

  void rescore() {
    optimizer_.rescore([this](const DiscreteGenome& genome, std::span<double> objectives) {
      objectives[kNegatedDiscrepancy] = -predicted_discrepancy(*predict(genome)).value_or(0.0);
    });
  }

  // ---- the self-model update (damage_inference.hpp)

  // The candidates beyond the model in use, with their evidence from the trials made so far.
  void use_candidates(std::vector<CandidateModel> candidates) {
    candidates_ = std::move(candidates);
    evidence_.assign(candidates_.size(), {});
    tbb::parallel_for(std::size_t{0}, candidates_.size(), [this](std::size_t k) {
      for (const Observation& o : observations_) add_evidence(k, o);
    });
  }

  void add_evidence(std::size_t k, const Observation& o) {
    Evidence& e = evidence_[k];
    e.predictions.push_back(candidates_[k].model->predict(o.parameters));
    e.log_likelihood += trial_log_likelihood(e.predictions.back(), o, *variant_.self_model_update);
  }

  // Adds the last trial (predicted as `prediction` by the model in use) to the evidence, and
  // moves to a candidate when it is clear.
  void weigh_evidence(const adaptation::Prediction& prediction, std::uint64_t trial_id) {
    const InferenceParams& inference = *variant_.self_model_update;
    const Observation& o = observations_.back();
    current_log_likelihood_ += trial_log_likelihood(prediction, o, inference);
    if (candidates_.empty()) return;  // the model in use has its last item: nothing to move to
    tbb::parallel_for(std::size_t{0}, candidates_.size(),
                      [&](std::size_t k) { add_evidence(k, o); });
    std::vector<double> log_likelihoods = {current_log_likelihood_};
    for (const Evidence& e : evidence_) log_likelihoods.push_back(e.log_likelihood);
    const std::vector<double> p = posterior(log_likelihoods, inference);
    if (const std::optional<std::size_t> k = candidate_to_move_to(p, inference))
      move_to(*k, trial_id, p[*k + 1]);
  }

  // The candidate becomes the model in use: the population, the discrepancies and the loss
  // model are computed again in it, from the trials already made.
  void move_to(std::size_t k, std::uint64_t trial_id, double probability) {
    CandidateModel chosen = std::move(candidates_[k]);
    Evidence evidence = std::move(evidence_[k]);
    model_in_use_ = chosen.model;
    self_model_ = model_in_use_.get();
    current_log_likelihood_ = evidence.log_likelihood;
    cache_ = std::make_unique<Cache>();
    const ModelUpdate update{trial_id, optimizer_.generation(), chosen.items, probability};
    model_updates_.push_back(update);  // before learning again: the model is now an inferred one
    predictions_in_use_ = std::move(evidence.predictions);
    relearn(predictions_in_use_);
    optimizer_.reevaluate();
    keep_only_population_in_cache();
    if (observer_) observer_->on_model_update(update);
    if (model_updates_.size() < variant_.self_model_update->max_moves)
      use_candidates(candidate_source_(chosen.items));
    else
      use_candidates({});
  }

  void report_generation() {
    if (!observer_) return;
    GenerationReport r;
    r.generation = optimizer_.generation();
    r.generations = params_.generations;
    r.trials = transfers_.size();
    r.best_self_performance = -INFINITY;
    for (const auto& individual : optimizer_.population()) {
      if (!individual.valid) continue;
      r.best_self_performance =
          std::max(r.best_self_performance, individual.objectives[kSelfPerformance]);
      if (discrepancy_learned()) {
        const double predicted = -individual.objectives[kNegatedDiscrepancy];
        r.best_predicted_discrepancy =
            std::min(r.best_predicted_discrepancy.value_or(predicted), predicted);
      }
    }
    r.evaluations = optimizer_.evaluations();
    r.cache_hits = r.evaluations - simulations_.load();
    observer_->on_generation(r);
  }

  // The final population's non-dominated set on (F_self, predicted discrepancy), without
  // diversity, one entry per distinct controller; indices into the population.
  std::vector<std::size_t> final_front() const {
    const auto& population = optimizer_.population();
    std::vector<std::size_t> valid;
    std::vector<ObjectiveVector> points;
    for (std::size_t i = 0; i < population.size(); ++i) {
      if (!population[i].valid) continue;
      valid.push_back(i);
      points.push_back({population[i].objectives[kSelfPerformance],
                        population[i].objectives[kNegatedDiscrepancy]});
    }
    std::vector<std::size_t> front;
    std::set<DiscreteGenome> seen;
    const std::vector<std::vector<std::size_t>> fronts = optimizer::non_dominated_fronts(points);
    for (std::size_t k : fronts.front())
      if (seen.insert(population[valid[k]].genome).second) front.push_back(valid[k]);
    return front;
  }

  // Among the front's solutions predicted to transfer (discrepancy <= threshold), the best
  // F_self; when none is predicted to transfer, the one predicted to transfer best. The best
  // F_self, whatever the discrepancies, while the model in use is trusted blind.
  std::size_t final_choice(const std::vector<std::size_t>& front) {
    const auto& population = optimizer_.population();
    auto self = [&](std::size_t i) { return population[i].objectives[kSelfPerformance]; };
    auto discrepancy = [&](std::size_t i) {
      return -population[i].objectives[kNegatedDiscrepancy];
    };
    if (trusting_model_while_blind())
      return *std::max_element(front.begin(), front.end(),
                               [&](std::size_t a, std::size_t b) { return self(a) < self(b); });
    std::optional<std::size_t> best;
    for (std::size_t i : front)
      if (discrepancy(i) <= params_.transferable_threshold && (!best || self(i) > self(*best)))
        best = i;
    if (best) return *best;
    return *std::min_element(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
      return discrepancy(a) < discrepancy(b);
    });
  }

  Result finish() {
    Result result;
    const std::vector<std::size_t> front = final_front();
    for (std::size_t i : front) {
      const auto& individual = optimizer_.population()[i];
      result.pareto.push_back(
          {variation_.to_unit_interval(individual.genome), individual.objectives[kSelfPerformance],
           discrepancy_learned() ? std::optional(-individual.objectives[kNegatedDiscrepancy])
                                 : std::nullopt});
    }
    if (!stopped_early_)
      start_transfer(optimizer_.population()[final_choice(front)].genome, true, false);
    result.stopped_early = stopped_early_;
    result.model_updates = model_updates_;
    result.transfers = transfers_;
    for (const Transfer& t : transfers_) {
      result.robot_time += t.measurement.duration;
      const auto& measured = t.measurement.performance;
      if (measured && (!result.best_measured || *measured > *result.best_measured)) {
        result.best_measured = measured;
        result.best = t.parameters;
        result.best_trial = t.trial_id;
      }
    }
    if (!result.best_measured) {  // the robot lost track every time: keep the final choice
      result.best = transfers_.back().parameters;
      result.best_trial = transfers_.back().trial_id;
    }
    result.robot_wait = robot_wait_;
    result.evaluations = optimizer_.evaluations();
    result.cache_hits = result.evaluations - simulations_.load();
    return result;
  }

  const Params& params_;
  const Variant& variant_;
  const regression::UncertainRegressor* uncertain_;
  const adaptation::SelfModel* self_model_;  // the model in use
  CandidateSource candidate_source_;
  adaptation::Robot& robot_;
  regression::Regressor& regression_;
  Observer* observer_;
  Opening* opening_;  // until it is over (null: none, or over)
  DiscreteMutation variation_;
  std::unique_ptr<Cache> cache_ = std::make_unique<Cache>();
  std::atomic<std::size_t> simulations_{0};
  Optimizer optimizer_;
  core::Rng pick_;  // which individual to transfer: a stream of its own
  std::vector<std::vector<double>> rows_;
  std::vector<double> targets_;
  std::vector<Transfer> transfers_;
  double robot_wait_ = 0;  // [s] wall time waited for the robot's answers
  // The trial started and not yet learned from (at most one: the robot runs one at a time).
  struct Pending {
    Transfer transfer;
    adaptation::Prediction prediction;
    std::future<adaptation::Measurement> measurement;
  };
  std::optional<Pending> pending_;
  std::set<DiscreteGenome> tried_;  // controllers already tried (or under way) on the robot
  bool stopped_early_ = false;
  std::vector<Observation> observations_;  // the trials learned from (not the final choice)
  // Each of them as the model in use predicts it (empty: it cannot simulate it).
  std::vector<std::optional<adaptation::Prediction>> predictions_in_use_;
  // The loss model and its data.
  regression::GpClassifier tracking_;
  std::vector<std::vector<double>> tracking_rows_;
  std::vector<bool> tracked_;
  // The self-model update: the candidates beyond the model in use and their evidence.
  struct Evidence {
    std::vector<std::optional<adaptation::Prediction>> predictions;  // per observation
    double log_likelihood = 0;
  };
  std::shared_ptr<const adaptation::SelfModel> model_in_use_;  // once a candidate was moved to
  std::vector<CandidateModel> candidates_;
  std::vector<Evidence> evidence_;
  double current_log_likelihood_ = 0;
  std::vector<ModelUpdate> model_updates_;
};

}  // namespace

Result run(const Params& params, const adaptation::SelfModel& self_model, adaptation::Robot& robot,
           regression::Regressor& regression, std::uint64_t seed, Observer* observer) {
  validate(params);
  if (self_model.parameter_count() == 0)
    throw core::InputError("T-Resilience: the self-model has no parameters");
  return TResilience(params, Variant{}, self_model, robot, regression, nullptr, seed, observer, {},
                     nullptr)
      .run();
}

Result run_variant(const Params& params, const Variant& variant,
                   const adaptation::SelfModel& self_model, adaptation::Robot& robot,
                   regression::UncertainRegressor& regression, std::uint64_t seed,
                   Observer* observer, const CandidateSource& candidates, Opening* opening) {
  validate(params);
  validate(variant);
  if (self_model.parameter_count() == 0)
    throw core::InputError("T-Resilience: the self-model has no parameters");
  if (variant.self_model_update && !candidates)
    throw std::invalid_argument("T-Resilience: a self-model update needs candidate models");
  return TResilience(params, variant, self_model, robot, regression, &regression, seed, observer,
                     candidates, opening)
      .run();
}

}  // namespace tres::resilience
