#include "optimizer/variation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include "core/error.hpp"

namespace tres::optimizer {

namespace {

void check_probability(const std::string& what, double p) {
  if (!(p >= 0 && p <= 1))
    throw core::InputError(what + " must be in [0, 1], got " + std::to_string(p));
}

}  // namespace

DiscreteMutation::DiscreteMutation(DiscreteMutationParams params) : params_(params) {
  if (params_.levels < 2)
    throw core::InputError("discrete genome: levels must be at least 2, got " +
                           std::to_string(params_.levels));
  check_probability("discrete genome: gene mutation probability", params_.gene_probability);
}

std::pair<DiscreteGenome, DiscreteGenome> DiscreteMutation::crossover(const DiscreteGenome& a,
                                                                      const DiscreteGenome& b,
                                                                      core::Rng&) const {
  return {a, b};
}

void DiscreteMutation::mutate(DiscreteGenome& genome, core::Rng& rng) const {
  const int top = params_.levels - 1;
  for (int& level : genome) {
    if (!rng.chance(params_.gene_probability)) continue;
    level = rng.chance(0.5) ? std::min(level + 1, top) : std::max(level - 1, 0);
  }
}

DiscreteGenome DiscreteMutation::random(core::Rng& rng) const {
  DiscreteGenome genome(params_.genes);
  for (int& level : genome) level = static_cast<int>(rng.below(params_.levels));
  return genome;
}

std::vector<double> DiscreteMutation::to_unit_interval(const DiscreteGenome& genome) const {
  std::vector<double> values(genome.size());
  const double top = params_.levels - 1;
  for (std::size_t i = 0; i < genome.size(); ++i) values[i] = genome[i] / top;
  return values;
}

SbxPolynomialVariation::SbxPolynomialVariation(std::vector<double> lower, std::vector<double> upper,
                                               SbxPolynomialParams params)
    : lower_(std::move(lower)),
      upper_(std::move(upper)),
      params_(params),
      mutation_probability_(
          params.mutation_probability.value_or(1.0 / std::max<std::size_t>(lower_.size(), 1))) {
  if (lower_.empty() || lower_.size() != upper_.size())
    throw core::InputError("real genome: need as many lower as upper bounds, and at least one");
  for (std::size_t i = 0; i < lower_.size(); ++i)
    if (!(lower_[i] < upper_[i]))
      throw core::InputError("real genome: gene " + std::to_string(i) +
                             " needs lower < upper, got [" + std::to_string(lower_[i]) + ", " +
                             std::to_string(upper_[i]) + "]");
  check_probability("crossover probability", params_.crossover_probability);
  check_probability("mutation probability", mutation_probability_);
  if (!(params_.crossover_eta >= 0 && params_.mutation_eta >= 0))
    throw core::InputError("real genome: distribution indices eta_c and eta_m must be >= 0");
}

std::pair<RealGenome, RealGenome> SbxPolynomialVariation::crossover(const RealGenome& a,
                                                                    const RealGenome& b,
                                                                    core::Rng& rng) const {
  check_size(a);
  check_size(b);
  std::pair<RealGenome, RealGenome> children{a, b};
  if (!rng.chance(params_.crossover_probability)) return children;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!rng.chance(0.5) || std::abs(a[i] - b[i]) <= 1e-14) continue;
    std::tie(children.first[i], children.second[i]) = cross_gene(a[i], b[i], i, rng);
  }
  return children;
}

// Deb & Agrawal's bounded SBX: the spread factor's distribution is truncated so that children
// fall within the bounds (beta accounts for the distance of each parent to its bound).
std::pair<double, double> SbxPolynomialVariation::cross_gene(double a, double b, std::size_t gene,
                                                             core::Rng& rng) const {
  const double y1 = std::min(a, b), y2 = std::max(a, b);
  const double lo = lower_[gene], hi = upper_[gene];
  const double exponent = 1.0 / (params_.crossover_eta + 1.0);
  const double u = rng.uniform();
  auto spread = [&](double beta) {
    const double alpha = 2.0 - std::pow(beta, -(params_.crossover_eta + 1.0));
    return u <= 1.0 / alpha ? std::pow(u * alpha, exponent)
                            : std::pow(1.0 / (2.0 - u * alpha), exponent);
  };
  const double low_child =
      0.5 * ((y1 + y2) - spread(1.0 + 2.0 * (y1 - lo) / (y2 - y1)) * (y2 - y1));
  const double high_child =
      0.5 * ((y1 + y2) + spread(1.0 + 2.0 * (hi - y2) / (y2 - y1)) * (y2 - y1));
  const double c1 = std::clamp(low_child, lo, hi), c2 = std::clamp(high_child, lo, hi);
  return rng.chance(0.5) ? std::pair{c2, c1} : std::pair{c1, c2};
}

void SbxPolynomialVariation::mutate(RealGenome& genome, core::Rng& rng) const {
  check_size(genome);
  for (std::size_t i = 0; i < genome.size(); ++i)
    if (rng.chance(mutation_probability_)) genome[i] = mutate_gene(genome[i], i, rng);
}

// Deb's bounded polynomial mutation: the perturbation shrinks near a bound so that it rarely
// needs clamping.
double SbxPolynomialVariation::mutate_gene(double value, std::size_t gene, core::Rng& rng) const {
  const double lo = lower_[gene], hi = upper_[gene];
  const double eta = params_.mutation_eta;
  const double u = rng.uniform();
  double delta;
  if (u < 0.5) {
    const double from_low = (value - lo) / (hi - lo);
    const double v = 2.0 * u + (1.0 - 2.0 * u) * std::pow(1.0 - from_low, eta + 1.0);
    delta = std::pow(v, 1.0 / (eta + 1.0)) - 1.0;
  } else {
    const double from_high = (hi - value) / (hi - lo);
    const double v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * std::pow(1.0 - from_high, eta + 1.0);
    delta = 1.0 - std::pow(v, 1.0 / (eta + 1.0));
  }
  return std::clamp(value + delta * (hi - lo), lo, hi);
}

void SbxPolynomialVariation::check_size(const RealGenome& genome) const {
  if (genome.size() != lower_.size())
    throw std::invalid_argument("real genome has " + std::to_string(genome.size()) +
                                " genes, the bounds have " + std::to_string(lower_.size()));
}

RealGenome SbxPolynomialVariation::random(core::Rng& rng) const {
  RealGenome genome(lower_.size());
  for (std::size_t i = 0; i < genome.size(); ++i) genome[i] = rng.uniform(lower_[i], upper_[i]);
  return genome;
}

}  // namespace tres::optimizer
