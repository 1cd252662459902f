#pragma once
// MAP-Elites (Mouret & Clune 2015): a grid over a behaviour space keeps, in each cell, the
// best genome whose behaviour falls in it. First `initial` random genomes, then batches of
// mutated copies of elites picked uniformly among the filled cells, until `evaluations`
// genomes have been evaluated.
//
// Generic: a genome is anything copyable; the problem evaluates one genome to a fitness and a
// descriptor in [0, 1]^d (in parallel with oneTBB). Every random number is drawn in order on
// one thread before a batch is evaluated, and results are inserted in batch order, so the seed
// fixes the map whatever the number of threads.
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace tres::optimizer {

struct MapElitesParams {
  // Per descriptor dimension, how many evenly spaced values it takes: a value d in [0, 1]
  // falls in the cell of the nearest of {0, 1/(b-1), ..., 1} (5 bins: 0, 0.25, ..., 1, as in
  // Cully et al. 2015).
  std::vector<std::size_t> bins;
  std::size_t evaluations = 0;  // in all, random ones included
  std::size_t initial = 0;      // random genomes first (at most `evaluations`)
  std::size_t batch = 1;        // genomes bred and evaluated together
};

inline void validate(const MapElitesParams& p) {
  auto refuse = [](const std::string& what) { throw core::InputError("MAP-Elites: " + what); };
  if (p.bins.empty()) refuse("the descriptor has no dimension");
  for (std::size_t b : p.bins)
    if (b < 2) refuse("every dimension needs at least 2 bins");
  if (p.initial < 1) refuse("at least one random genome is needed to start the map");
  if (p.evaluations < p.initial)
    refuse("the evaluations must be at least the random genomes that start the map");
  if (p.batch < 1) refuse("the batch size must be at least 1");
}

struct Behaviour {
  double fitness = 0;
  std::vector<double> descriptor;  // in [0, 1]^d
};

template <class Genome>
struct MapElitesProblem {
  // Thread-safe; empty when the genome cannot be evaluated (it then fills no cell).
  std::function<std::optional<Behaviour>(const Genome&)> evaluate;
  std::function<Genome(core::Rng&)> random;
  std::function<void(Genome&, core::Rng&)> mutate;
};

template <class Genome>
struct Elite {
  Genome genome;
  Behaviour behaviour;
};

struct MapProgress {
  std::size_t evaluations = 0, planned = 0, filled = 0, cells = 0;
  double best_fitness = 0;  // of the filled cells (none filled: 0)
};

// The grid: cells in row-major order of the dimensions (the last one varies fastest).
template <class Genome>
class BehaviourMap {
 public:
  explicit BehaviourMap(std::vector<std::size_t> bins) : bins_(std::move(bins)) {
    std::size_t cells = 1;
    for (std::size_t b : bins_) cells *= b;
    cells_.resize(cells);
  }

  const std::vector<std::size_t>& bins() const { return bins_; }
  std::size_t cell_count() const { return cells_.size(); }

  // The cell of a descriptor (values outside [0, 1] are clamped into it).
  std::size_t cell_of(const std::vector<double>& descriptor) const {
    if (descriptor.size() != bins_.size())
      throw std::invalid_argument("MAP-Elites: a descriptor of the wrong dimension");
    std::size_t cell = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      const double d = std::min(1.0, std::max(0.0, descriptor[i]));
      const auto bin = static_cast<std::size_t>(std::lround(d * static_cast<double>(bins_[i] - 1)));
      cell = cell * bins_[i] + bin;
    }
    return cell;
  }

  // Keeps the elite if its cell is empty or holds a lower fitness; returns whether it did.
  bool offer(Elite<Genome> elite) {
    std::optional<Elite<Genome>>& slot = cells_[cell_of(elite.behaviour.descriptor)];
    if (slot && slot->behaviour.fitness >= elite.behaviour.fitness) return false;
    slot = std::move(elite);
    return true;
  }

  const std::optional<Elite<Genome>>& cell(std::size_t index) const { return cells_[index]; }
  std::vector<std::size_t> filled() const {
    std::vector<std::size_t> indices;
    for (std::size_t i = 0; i < cells_.size(); ++i)
      if (cells_[i]) indices.push_back(i);
    return indices;
  }

 private:
  std::vector<std::size_t> bins_;
  std::vector<std::optional<Elite<Genome>>> cells_;
};

template <class Genome>
BehaviourMap<Genome> map_elites(const MapElitesParams& params,
                                const MapElitesProblem<Genome>& problem, std::uint64_t seed,
                                const std::function<void(const MapProgress&)>& progress = {}) {
  validate(params);
  core::Rng rng(seed);
  BehaviourMap<Genome> map(params.bins);
  std::size_t done = 0;
  std::vector<std::size_t> filled;
  while (done < params.evaluations) {
    const bool random_phase = done < params.initial || filled.empty();
    const std::size_t limit =
        random_phase && done < params.initial ? params.initial : params.evaluations;
    const std::size_t count = std::min(params.batch, limit - done);
    std::vector<Genome> batch;
    for (std::size_t i = 0; i < count; ++i) {
      if (random_phase) {
        batch.push_back(problem.random(rng));
      } else {
        Genome child = map.cell(filled[rng.below(filled.size())])->genome;
        problem.mutate(child, rng);
        batch.push_back(std::move(child));
      }
    }
    std::vector<std::optional<Behaviour>> results(batch.size());
    tbb::parallel_for(std::size_t{0}, batch.size(),
                      [&](std::size_t i) { results[i] = problem.evaluate(batch[i]); });
    for (std::size_t i = 0; i < batch.size(); ++i)
      if (results[i]) map.offer({std::move(batch[i]), std::move(*results[i])});
    done += count;
    filled = map.filled();
    if (progress) {
      MapProgress p{done, params.evaluations, filled.size(), map.cell_count(), 0};
      for (std::size_t k = 0; k < filled.size(); ++k)
        p.best_fitness = std::max(k ? p.best_fitness : map.cell(filled[k])->behaviour.fitness,
                                  map.cell(filled[k])->behaviour.fitness);
      progress(p);
    }
  }
  return map;
}

}  // namespace tres::optimizer
