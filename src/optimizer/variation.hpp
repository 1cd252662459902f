#pragma once
// Genomes and the variation policies NSGA-II uses to breed them.
//
// A variation policy V for a genome G provides
//   std::pair<G, G> crossover(const G& a, const G& b, core::Rng& rng) const;
//   void mutate(G& child, core::Rng& rng) const;
// NSGA-II calls crossover on two tournament winners, then mutate on each child. Every random
// number comes from `rng`, which the optimizer owns, so a seed fixes the offspring.
#include <concepts>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "core/rng.hpp"

namespace tres::optimizer {

template <class V, class Genome>
concept VariationFor = requires(const V& variation, const Genome& parent, Genome& child,
                                core::Rng& rng) {
  { variation.crossover(parent, parent, rng) } -> std::same_as<std::pair<Genome, Genome>>;
  variation.mutate(child, rng);
};

// Genes that each take one of `levels` ordered values, stored as level indices 0..levels-1.
using DiscreteGenome = std::vector<int>;

struct DiscreteMutationParams {
  std::size_t genes = 24;
  int levels = 5;                  // e.g. {0, 0.25, 0.5, 0.75, 1}
  double gene_probability = 0.10;  // chance that each gene moves one level
};

// Mutation only (crossover returns the parents unchanged). A gene picked for mutation moves one
// level up or down with equal probability; a move past the lowest or highest level leaves the
// gene where it is (as sferes2's gen::Sampled does), so a gene at a bound moves inwards with
// probability gene_probability / 2.
class DiscreteMutation {
 public:
  explicit DiscreteMutation(DiscreteMutationParams params = {});

  std::pair<DiscreteGenome, DiscreteGenome> crossover(const DiscreteGenome& a,
                                                      const DiscreteGenome& b,
                                                      core::Rng& rng) const;
  void mutate(DiscreteGenome& genome, core::Rng& rng) const;
  // Every gene uniform over its levels.
  DiscreteGenome random(core::Rng& rng) const;
  // Level i of K mapped to i / (K - 1), so 5 levels give {0, 0.25, 0.5, 0.75, 1}.
  std::vector<double> to_unit_interval(const DiscreteGenome& genome) const;

  const DiscreteMutationParams& params() const { return params_; }

 private:
  DiscreteMutationParams params_;
};

// Real-valued genes, each within its own [lower, upper].
using RealGenome = std::vector<double>;

struct SbxPolynomialParams {
  double crossover_probability = 0.9;  // p_c: chance that a pair is crossed at all
  double crossover_eta = 20;           // eta_c: larger keeps children closer to parents
  double mutation_eta = 20;            // eta_m
  // p_m: chance that each gene is mutated; unset means 1 / (number of genes).
  std::optional<double> mutation_probability;
};

// Simulated binary crossover and polynomial mutation, both bounded, as in Deb's reference NSGA-II
// code: when a pair is crossed each gene is crossed with probability 1/2, and children are
// clamped to the bounds.
class SbxPolynomialVariation {
 public:
  SbxPolynomialVariation(std::vector<double> lower, std::vector<double> upper,
                         SbxPolynomialParams params = {});

  std::pair<RealGenome, RealGenome> crossover(const RealGenome& a, const RealGenome& b,
                                              core::Rng& rng) const;
  void mutate(RealGenome& genome, core::Rng& rng) const;
  // Every gene uniform in its bounds.
  RealGenome random(core::Rng& rng) const;

 private:
  std::pair<double, double> cross_gene(double a, double b, std::size_t gene, core::Rng& rng) const;
  double mutate_gene(double value, std::size_t gene, core::Rng& rng) const;
  void check_size(const RealGenome& genome) const;

  std::vector<double> lower_, upper_;
  SbxPolynomialParams params_;
  double mutation_probability_;
};

}  // namespace tres::optimizer
