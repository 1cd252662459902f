#pragma once
// NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002): fast non-dominated sorting, crowding distance,
// binary tournament on (rank, crowding) and elitist (mu + lambda) survival.
//
// Every objective is MAXIMIZED: negate the ones you want to minimize.
//
// The genome type and its variation policy are template parameters (see variation.hpp); what a
// genome is worth comes from a Problem: `evaluate` (one genome, run in parallel with oneTBB) and
// optionally `population_objectives` (objectives that depend on the whole population, such as
// diversity). All random numbers are drawn on the calling thread from one generator seeded by
// the constructor, so a seed fixes the run whatever the number of threads, provided `evaluate`
// itself is deterministic.
//
// Step by step use, so that an outer algorithm can do its own work between generations:
//   Nsga2<RealGenome, SbxPolynomialVariation> opt(params, variation, problem, seed);
//   opt.initialize([&](core::Rng& rng) { return variation.random(rng); });
//   for (...) { opt.step(); ...opt.pareto_front()...; opt.rescore(...); }
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "optimizer/pareto.hpp"
#include "optimizer/variation.hpp"

namespace tres::optimizer {

template <class Genome>
struct Individual {
  Genome genome;
  // The evaluation's objectives, then the population objectives; empty when invalid.
  ObjectiveVector objectives;
  // False when the evaluation gave no result (e.g. a simulation diverged): an invalid individual
  // is dominated by every valid one.
  bool valid = false;
  std::size_t rank = 0;  // 0 = on the Pareto front of the population it was last sorted in
  double crowding = 0;   // crowding distance within its front (+infinity at the extremes)
};

template <class Genome>
struct Problem {
  // Objectives of one genome, or nullopt when it cannot be evaluated. Called concurrently from
  // several threads: it must be thread-safe. A result containing a non-finite value counts as
  // invalid. All valid results must have the same number of objectives.
  std::function<std::optional<ObjectiveVector>(const Genome&)> evaluate;
  // Optional. Given a whole population (parents and offspring together, before each sort),
  // returns one row of extra objectives per individual, appended after the evaluation's. They
  // are recomputed every generation and replace the previous ones (never accumulate). Rows of
  // invalid individuals are ignored. Called on the calling thread.
  std::function<std::vector<ObjectiveVector>(const std::vector<Individual<Genome>>&)>
      population_objectives;
};

struct Nsga2Params {
  std::size_t population_size = 100;  // mu = lambda; at least 2
};

template <class Genome, class Variation>
requires VariationFor<Variation, Genome>
class Nsga2 {
 public:
  using Population = std::vector<Individual<Genome>>;

  Nsga2(Nsga2Params params, Variation variation, Problem<Genome> problem, std::uint64_t seed)
      : params_(params),
        variation_(std::move(variation)),
        problem_(std::move(problem)),
        rng_(seed) {
    if (params_.population_size < 2)
      throw core::InputError("NSGA-II: population size must be at least 2, got " +
                             std::to_string(params_.population_size));
    if (!problem_.evaluate) throw std::invalid_argument("NSGA-II: the problem has no evaluate");
  }

  // Starts from population_size genomes drawn by `random_genome` (on the calling thread).
  void initialize(const std::function<Genome(core::Rng&)>& random_genome) {
    std::vector<Genome> genomes;
    for (std::size_t i = 0; i < params_.population_size; ++i)
      genomes.push_back(random_genome(rng_));
    initialize(std::move(genomes));
  }

  // Starts from the given genomes (exactly population_size of them).
  void initialize(std::vector<Genome> genomes) {
    if (genomes.size() != params_.population_size)
      throw core::InputError("NSGA-II: initial population has " + std::to_string(genomes.size()) +
                             " genomes, expected " + std::to_string(params_.population_size));
    Population population = evaluate(std::move(genomes));
    add_population_objectives(population);
    population_ = std::move(population);
    sort_population();
    generation_ = 0;
  }

  // One generation: breed population_size offspring, evaluate them, keep the best
  // population_size of parents + offspring.
  void step() {
    if (population_.empty()) throw std::logic_error("NSGA-II: step() called before initialize()");
    Population merged = population_;
    for (auto& child : evaluate(breed())) merged.push_back(std::move(child));
    add_population_objectives(merged);
    population_ = survivors(merged);
    sort_population();
    ++generation_;
  }

  void run(std::size_t generations) {
    for (std::size_t g = 0; g < generations; ++g) step();
  }

  // Recomputes some of the evaluation's objectives of the current population in place, e.g.
  // after a surrogate model was retrained: `update` receives each valid individual's genome and
  // its evaluation objectives (without the population ones, which keep their values until the
  // next step) and may overwrite them. Runs in parallel (`update` must be thread-safe); the
  // population is re-sorted afterwards, so population() and pareto_front() reflect the update.
  void rescore(const std::function<void(const Genome&, std::span<double>)>& update) {
    tbb::parallel_for(std::size_t{0}, population_.size(), [&](std::size_t i) {
      auto& individual = population_[i];
      if (individual.valid)
        update(individual.genome, std::span(individual.objectives).first(*evaluated_objectives_));
    });
    for (const auto& individual : population_)
      if (individual.valid) check_finite(individual.objectives, "rescore");
    sort_population();
  }

  // Evaluates the current population's genomes again, e.g. after the problem's model changed;
  // the generation count is kept.
  void reevaluate() {
    std::vector<Genome> genomes;
    for (const auto& individual : population_) genomes.push_back(individual.genome);
    Population population = evaluate(std::move(genomes));
    add_population_objectives(population);
    population_ = std::move(population);
    sort_population();
  }

  // The current population, sorted: rank and crowding are up to date.
  const Population& population() const { return population_; }

  // The valid individuals of rank 0.
  Population pareto_front() const {
    Population front;
    for (const auto& individual : population_)
      if (individual.valid && individual.rank == 0) front.push_back(individual);
    return front;
  }

  std::size_t generation() const { return generation_; }
  std::size_t evaluations() const { return evaluations_; }
  const Variation& variation() const { return variation_; }

 private:
  std::vector<Genome> breed() {
    std::vector<Genome> offspring;
    while (offspring.size() < params_.population_size) {
      const Genome& mother = population_[tournament()].genome;
      const Genome& father = population_[tournament()].genome;
      auto children = variation_.crossover(mother, father, rng_);
      variation_.mutate(children.first, rng_);
      variation_.mutate(children.second, rng_);
      offspring.push_back(std::move(children.first));
      if (offspring.size() < params_.population_size)
        offspring.push_back(std::move(children.second));
    }
    return offspring;
  }

  // Binary tournament between two distinct individuals: lower rank wins, then larger crowding,
  // then a coin flip.
  std::size_t tournament() {
    const std::size_t n = population_.size();
    const std::size_t a = rng_.below(n);
    std::size_t b = rng_.below(n - 1);
    if (b >= a) ++b;
    const auto &ia = population_[a], &ib = population_[b];
    if (ia.rank != ib.rank) return ia.rank < ib.rank ? a : b;
    if (ia.crowding != ib.crowding) return ia.crowding > ib.crowding ? a : b;
    return rng_.chance(0.5) ? a : b;
  }

  // Evaluates in parallel; each result goes to its own slot, so the order is fixed.
  Population evaluate(std::vector<Genome> genomes) {
    std::vector<std::optional<ObjectiveVector>> results(genomes.size());
    tbb::parallel_for(std::size_t{0}, genomes.size(),
                      [&](std::size_t i) { results[i] = problem_.evaluate(genomes[i]); });
    evaluations_ += genomes.size();
    Population population(genomes.size());
    for (std::size_t i = 0; i < genomes.size(); ++i) {
      population[i].genome = std::move(genomes[i]);
      if (results[i] && all_finite(*results[i])) {
        check_objective_count(results[i]->size());
        population[i].objectives = std::move(*results[i]);
        population[i].valid = true;
      }
    }
    return population;
  }

  void check_objective_count(std::size_t count) {
    if (!evaluated_objectives_) evaluated_objectives_ = count;
    if (count != *evaluated_objectives_)
      throw std::runtime_error("NSGA-II: evaluate returned " + std::to_string(count) +
                               " objectives, earlier results had " +
                               std::to_string(*evaluated_objectives_));
  }

  void add_population_objectives(Population& population) const {
    if (!problem_.population_objectives) return;
    const std::vector<ObjectiveVector> rows = problem_.population_objectives(population);
    if (rows.size() != population.size())
      throw std::runtime_error("NSGA-II: population_objectives returned " +
                               std::to_string(rows.size()) + " rows for " +
                               std::to_string(population.size()) + " individuals");
    for (std::size_t i = 0; i < population.size(); ++i) {
      auto& individual = population[i];
      if (!individual.valid) continue;
      check_finite(rows[i], "population_objectives");
      individual.objectives.resize(*evaluated_objectives_);  // drop last generation's values
      individual.objectives.insert(individual.objectives.end(), rows[i].begin(), rows[i].end());
    }
  }

  // Elitist survival: whole fronts while they fit, then the least crowded of the next front.
  Population survivors(const Population& merged) const {
    const Ranking ranking = rank_of(merged);
    Population kept;
    for (std::vector<std::size_t> front : ranking.fronts) {
      const std::size_t room = params_.population_size - kept.size();
      if (front.size() > room) {
        std::stable_sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
          return ranking.crowding[a] > ranking.crowding[b];
        });
        front.resize(room);
      }
      for (std::size_t i : front) kept.push_back(merged[i]);
      if (kept.size() == params_.population_size) break;
    }
    return kept;
  }

  void sort_population() {
    const Ranking ranking = rank_of(population_);
    for (std::size_t i = 0; i < population_.size(); ++i) {
      population_[i].rank = ranking.rank[i];
      population_[i].crowding = ranking.crowding[i];
    }
  }

  static Ranking rank_of(const Population& population) {
    std::vector<ObjectiveVector> points;
    std::vector<bool> valid;
    for (const auto& individual : population) {
      points.push_back(individual.objectives);
      valid.push_back(individual.valid);
    }
    return rank_population(points, valid);
  }

  static bool all_finite(std::span<const double> values) {
    for (double v : values)
      if (!std::isfinite(v)) return false;
    return true;
  }
  static void check_finite(std::span<const double> values, const char* source) {
    if (!all_finite(values))
      throw std::runtime_error(std::string("NSGA-II: ") + source + " produced a non-finite value");
  }

  Nsga2Params params_;
  Variation variation_;
  Problem<Genome> problem_;
  core::Rng rng_;
  Population population_;
  std::optional<std::size_t> evaluated_objectives_;  // known from the first valid result
  std::size_t generation_ = 0;
  std::size_t evaluations_ = 0;
};

}  // namespace tres::optimizer
