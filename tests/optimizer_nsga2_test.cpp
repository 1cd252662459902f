// NSGA-II pieces on small cases worked out by hand, and the optimizer's contracts: same seed,
// same run on 1 or 2 threads; population objectives replaced, not accumulated; invalid
// individuals dominated; re-scoring re-sorts.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "optimizer/diversity.hpp"
#include "optimizer/nsga2.hpp"
#include "optimizer/pareto.hpp"
#include "optimizer/variation.hpp"

namespace tres::optimizer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Front = std::vector<std::size_t>;

TEST(Dominance, NeedsNoWorseEverywhereAndBetterSomewhere) {
  EXPECT_TRUE(dominates({2, 1}, {1, 1}));
  EXPECT_FALSE(dominates({1, 1}, {1, 1}));  // equal: neither dominates
  EXPECT_FALSE(dominates({2, 0}, {1, 1}));  // a trade-off
  EXPECT_FALSE(dominates({1, 1}, {2, 1}));  // maximization: larger is better
}

TEST(NonDominatedSorting, SplitsSixPointsIntoThreeFronts) {
  // Maximized. A(4,1) B(3,3) C(1,4): nobody has both objectives at least as large, so front 0.
  // D(2,2) is dominated by B only, F(3,1) by A and B; D and F trade off: front 1.
  // E(1,1) is dominated by everyone else; with A B C D F removed it is alone: front 2.
  const std::vector<ObjectiveVector> points = {{4, 1}, {3, 3}, {1, 4}, {2, 2}, {1, 1}, {3, 1}};
  const auto fronts = non_dominated_fronts(points);
  ASSERT_EQ(fronts.size(), 3u);
  EXPECT_EQ(fronts[0], (Front{0, 1, 2}));
  EXPECT_EQ(fronts[1], (Front{3, 5}));
  EXPECT_EQ(fronts[2], (Front{4}));
}

TEST(NonDominatedSorting, DuplicatesShareAFrontAndAChainGivesOneFrontEach) {
  EXPECT_EQ(non_dominated_fronts({{1, 1}, {1, 1}}), (std::vector<Front>{{0, 1}}));
  // (3,3) > (2,2) > (1,1) on every objective: three fronts, in that order.
  EXPECT_EQ(non_dominated_fronts({{1, 1}, {3, 3}, {2, 2}}), (std::vector<Front>{{1}, {2}, {0}}));
  EXPECT_TRUE(non_dominated_fronts({}).empty());
}

TEST(CrowdingDistance, FourPointFrontByHand) {
  // P0(0,10) P1(2,7) P2(5,5) P3(10,0); both objectives range over 10.
  // Objective 0, order P0 P1 P2 P3: P1 gets (5-0)/10 = 0.5, P2 gets (10-2)/10 = 0.8.
  // Objective 1, order P3 P2 P1 P0: P2 gets (7-0)/10 = 0.7, P1 gets (10-5)/10 = 0.5.
  // Totals: P1 = 1.0, P2 = 1.5, the extremes P0 and P3 are infinite.
  const auto d = crowding_distances({{0, 10}, {2, 7}, {5, 5}, {10, 0}});
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0], kInf);
  EXPECT_DOUBLE_EQ(d[1], 1.0);
  EXPECT_DOUBLE_EQ(d[2], 1.5);
  EXPECT_EQ(d[3], kInf);
}

TEST(CrowdingDistance, ConstantObjectiveAddsNothingAndSmallFrontsAreInfinite) {
  // Objective 0 ranges over 3: the middle point gets (3-0)/3 = 1. Objective 1 is constant: it
  // adds nothing (no division by zero), though its sort still marks the ends infinite.
  const auto d = crowding_distances({{0, 1}, {1, 1}, {3, 1}});
  EXPECT_EQ(d[0], kInf);
  EXPECT_DOUBLE_EQ(d[1], 1.0);
  EXPECT_EQ(d[2], kInf);
  EXPECT_EQ(crowding_distances({{1, 2}}), (std::vector<double>{kInf}));
  EXPECT_EQ(crowding_distances({{1, 2}, {2, 1}}), (std::vector<double>{kInf, kInf}));
}

TEST(RankPopulation, InvalidPointsFormTheLastFront) {
  // Valid: (1,1) and (2,0) trade off (rank 0), (0,0) is dominated by both (rank 1). The two
  // invalid points come last (rank 2) with crowding 0, whatever their stored values.
  const std::vector<ObjectiveVector> points = {{1, 1}, {99, 99}, {2, 0}, {0, 0}, {}};
  const Ranking r = rank_population(points, {true, false, true, true, false});
  EXPECT_EQ(r.fronts, (std::vector<Front>{{0, 2}, {3}, {1, 4}}));
  EXPECT_EQ(r.rank, (std::vector<std::size_t>{0, 2, 0, 1, 2}));
  EXPECT_EQ(r.crowding[1], 0.0);
  EXPECT_EQ(r.crowding[4], 0.0);
  EXPECT_EQ(r.crowding[3], kInf);  // alone in its front
}

TEST(Diversity, MeanDistanceToTheOthersByHand) {
  // |p0 p1| = 5, |p0 p2| = 8, |p1 p2| = sqrt(9 + 16) = 5.
  const auto d = mean_distance_to_others({{0, 0}, {3, 4}, {0, 8}});
  EXPECT_DOUBLE_EQ(d[0], 6.5);
  EXPECT_DOUBLE_EQ(d[1], 5.0);
  EXPECT_DOUBLE_EQ(d[2], 6.5);
  EXPECT_EQ(mean_distance_to_others({{1, 2}}), (std::vector<double>{0.0}));
}

TEST(DiscreteMutation, StaysInBoundsAndMovesExactlyOneStep) {
  const DiscreteMutation mutation({.genes = 2000, .levels = 5, .gene_probability = 1.0});
  core::Rng rng(7);
  int interior = 0, up = 0, stayed_at_bound = 0;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const DiscreteGenome parent = mutation.random(rng);
    DiscreteGenome child = parent;
    mutation.mutate(child, rng);
    for (std::size_t i = 0; i < parent.size(); ++i) {
      ASSERT_GE(child[i], 0);
      ASSERT_LE(child[i], 4);
      const int step = child[i] - parent[i];
      if (parent[i] == 0 || parent[i] == 4) {
        // A step past the bound leaves the gene at the bound.
        ASSERT_TRUE(step == 0 || std::abs(step) == 1) << "gene " << i;
        if (step == 0) ++stayed_at_bound;
      } else {
        ASSERT_EQ(std::abs(step), 1) << "gene " << i << " from " << parent[i];
        ++interior;
        if (step == 1) ++up;
      }
    }
  }
  // Up and down equally likely: 6000 interior genes give 50% +- 2% (over 3 sd).
  EXPECT_NEAR(static_cast<double>(up) / interior, 0.5, 0.02);
  EXPECT_GT(stayed_at_bound, 0);
}

TEST(DiscreteMutation, MutatesAboutTheRequestedFractionOfGenesAndDoesNotCross) {
  const DiscreteMutation mutation({.genes = 20000, .levels = 5, .gene_probability = 0.1});
  core::Rng rng(11);
  const DiscreteGenome parent(20000, 2);  // all interior: every mutation moves
  auto [child, twin] = mutation.crossover(parent, DiscreteGenome(20000, 3), rng);
  EXPECT_EQ(child, parent);  // mutation only: crossover copies
  EXPECT_EQ(twin, DiscreteGenome(20000, 3));
  mutation.mutate(child, rng);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < child.size(); ++i) moved += child[i] != parent[i];
  EXPECT_NEAR(static_cast<double>(moved) / child.size(), 0.1, 0.007);  // sd 0.002
  EXPECT_EQ(mutation.to_unit_interval({0, 1, 2, 3, 4}),
            (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
}

TEST(SbxPolynomialVariation, ChildrenStayInBounds) {
  const std::vector<double> lower = {-1, 0, 10}, upper = {2, 1e-3, 11};
  const SbxPolynomialVariation variation(lower, upper, {.mutation_probability = 1.0});
  core::Rng rng(3);
  for (int i = 0; i < 5000; ++i) {
    auto [a, b] = variation.crossover(variation.random(rng), variation.random(rng), rng);
    variation.mutate(a, rng);
    variation.mutate(b, rng);
    for (std::size_t k = 0; k < lower.size(); ++k) {
      ASSERT_GE(a[k], lower[k]);
      ASSERT_LE(a[k], upper[k]);
      ASSERT_GE(b[k], lower[k]);
      ASSERT_LE(b[k], upper[k]);
    }
  }
}

TEST(SbxPolynomialVariation, ZeroProbabilitiesChangeNothing) {
  const SbxPolynomialVariation variation({0, 0}, {1, 1},
                                         {.crossover_probability = 0, .mutation_probability = 0.0});
  core::Rng rng(5);
  auto [a, b] = variation.crossover({0.2, 0.3}, {0.7, 0.9}, rng);
  variation.mutate(a, rng);
  EXPECT_EQ(a, (RealGenome{0.2, 0.3}));
  EXPECT_EQ(b, (RealGenome{0.7, 0.9}));
}

// A toy problem on discrete genomes: maximize the mean level and the level spread, unless the
// first two genes are both at the top (then the "simulation diverges"); diversity is appended
// by the population hook.
Problem<DiscreteGenome> toy_problem(const DiscreteMutation& mutation) {
  Problem<DiscreteGenome> problem;
  problem.evaluate = [&mutation](const DiscreteGenome& g) -> std::optional<ObjectiveVector> {
    if (g[0] == 4 && g[1] == 4) return std::nullopt;
    const auto x = mutation.to_unit_interval(g);
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
    double spread = 0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) spread += std::abs(x[i + 1] - x[i]);
    return ObjectiveVector{mean, spread};
  };
  problem.population_objectives = [&mutation](const std::vector<Individual<DiscreteGenome>>& p) {
    std::vector<std::vector<double>> points;
    for (const auto& individual : p) points.push_back(mutation.to_unit_interval(individual.genome));
    std::vector<ObjectiveVector> rows;
    for (double d : mean_distance_to_others(points)) rows.push_back({d});
    return rows;
  };
  return problem;
}

using DiscreteNsga2 = Nsga2<DiscreteGenome, DiscreteMutation>;

struct ToyRun {
  DiscreteNsga2::Population population;
  std::size_t evaluation_threads = 0;  // distinct threads that ran evaluate
};

ToyRun run_toy(std::uint64_t seed, int threads) {
  const DiscreteMutation mutation;
  Problem<DiscreteGenome> problem = toy_problem(mutation);
  std::mutex mutex;
  std::set<std::thread::id> evaluation_threads;
  // About 20 us of waiting per evaluation, so that a second thread finds work to steal (a
  // cheap evaluation would run on one thread and prove nothing).
  problem.evaluate = [toy = problem.evaluate, &mutex, &evaluation_threads](const auto& genome) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(20);
    while (std::chrono::steady_clock::now() < until) {
    }
    std::lock_guard lock(mutex);
    evaluation_threads.insert(std::this_thread::get_id());
    return toy(genome);
  };
  DiscreteNsga2 optimizer({.population_size = 40}, mutation, problem, seed);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    optimizer.initialize([&](core::Rng& rng) { return mutation.random(rng); });
    optimizer.run(30);
  });
  return {optimizer.population(), evaluation_threads.size()};
}

TEST(Nsga2, SameSeedSameRunOnOneOrTwoThreads) {
  const ToyRun one = run_toy(42, 1), two = run_toy(42, 2);
  EXPECT_EQ(one.evaluation_threads, 1u);
  if (std::thread::hardware_concurrency() >= 2) {
    EXPECT_GE(two.evaluation_threads, 2u);
  }
  ASSERT_EQ(one.population.size(), two.population.size());
  for (std::size_t i = 0; i < one.population.size(); ++i) {
    const auto &a = one.population[i], &b = two.population[i];
    EXPECT_EQ(a.genome, b.genome) << "individual " << i;
    EXPECT_EQ(a.objectives, b.objectives) << "individual " << i;
    EXPECT_EQ(a.valid, b.valid);
    EXPECT_EQ(a.rank, b.rank);
    EXPECT_EQ(a.crowding, b.crowding);
  }
  const ToyRun other_seed = run_toy(43, 2);
  bool differs = false;
  for (std::size_t i = 0; i < one.population.size(); ++i)
    differs |= one.population[i].genome != other_seed.population[i].genome;
  EXPECT_TRUE(differs) << "another seed should give another run";
}

TEST(Nsga2, ImprovesTheToyObjectivesAndKeepsThreeObjectives) {
  const DiscreteMutation mutation;
  DiscreteNsga2 optimizer({.population_size = 40}, mutation, toy_problem(mutation), 1);
  optimizer.initialize([&](core::Rng& rng) { return mutation.random(rng); });
  auto best_mean = [&] {
    double best = 0;
    for (const auto& individual : optimizer.pareto_front())
      best = std::max(best, individual.objectives[0]);
    return best;
  };
  const double initial = best_mean();
  optimizer.run(200);
  EXPECT_GT(best_mean(), initial);
  // The best valid mean: every gene at the top level (4) except gene 0 or 1 one level lower,
  // since both at the top is invalid: (23 * 4 + 3) / (24 * 4) = 95 / 96.
  EXPECT_DOUBLE_EQ(best_mean(), 95.0 / 96.0);
  EXPECT_EQ(optimizer.generation(), 200u);
  EXPECT_EQ(optimizer.evaluations(), 40u * 201u);
  for (const auto& individual : optimizer.population()) {
    if (individual.valid) {
      EXPECT_EQ(individual.objectives.size(), 3u);
    }
  }
}

TEST(Nsga2, PopulationObjectivesAreReplacedEveryGenerationNotAccumulated) {
  const DiscreteMutation mutation;
  std::vector<std::size_t> hook_sizes;
  Problem<DiscreteGenome> problem;
  problem.evaluate = [](const DiscreteGenome& g) -> std::optional<ObjectiveVector> {
    return ObjectiveVector{static_cast<double>(g[0])};
  };
  // Every call returns the call number: a stored value can only be the latest call's.
  problem.population_objectives = [&](const std::vector<Individual<DiscreteGenome>>& p) {
    hook_sizes.push_back(p.size());
    return std::vector<ObjectiveVector>(p.size(), {static_cast<double>(hook_sizes.size())});
  };
  DiscreteNsga2 optimizer({.population_size = 10}, mutation, problem, 9);
  optimizer.initialize([&](core::Rng& rng) { return mutation.random(rng); });
  optimizer.run(5);
  // Called on the initial population, then on parents + offspring before every sort.
  EXPECT_EQ(hook_sizes, (std::vector<std::size_t>{10, 20, 20, 20, 20, 20}));
  for (const auto& individual : optimizer.population()) {
    ASSERT_EQ(individual.objectives.size(), 2u);
    EXPECT_EQ(individual.objectives[1], 6.0);
  }
}

TEST(Nsga2, InvalidIndividualsAreDominatedByEveryValidOne) {
  const DiscreteMutation mutation({.genes = 4, .levels = 5, .gene_probability = 0.3});
  Problem<DiscreteGenome> problem;
  // Odd first genes fail, one way or another; the others score well on objective 0 exactly
  // when they are small, so invalid ones would win if they were compared by value.
  problem.evaluate = [](const DiscreteGenome& g) -> std::optional<ObjectiveVector> {
    if (g[0] == 1) return std::nullopt;
    if (g[0] == 3) return ObjectiveVector{std::nan(""), 0};
    return ObjectiveVector{-static_cast<double>(g[0]), static_cast<double>(g[1])};
  };
  DiscreteNsga2 optimizer({.population_size = 30}, mutation, problem, 4);
  optimizer.initialize([&](core::Rng& rng) { return mutation.random(rng); });
  std::size_t worst_valid_rank = 0, best_invalid_rank = 1000, invalid = 0;
  for (const auto& individual : optimizer.population()) {
    if (individual.valid) {
      worst_valid_rank = std::max(worst_valid_rank, individual.rank);
      EXPECT_TRUE(individual.genome[0] % 2 == 0);
    } else {
      ++invalid;
      best_invalid_rank = std::min(best_invalid_rank, individual.rank);
      EXPECT_TRUE(individual.objectives.empty());
    }
  }
  ASSERT_GT(invalid, 0u) << "the test needs some invalid individuals";
  EXPECT_GT(best_invalid_rank, worst_valid_rank);
  for (const auto& individual : optimizer.pareto_front()) EXPECT_TRUE(individual.valid);
  optimizer.run(10);  // and the optimizer keeps going
  for (const auto& individual : optimizer.pareto_front()) EXPECT_TRUE(individual.valid);
}

TEST(Nsga2, RescoreRewritesEvaluationObjectivesAndResorts) {
  const DiscreteMutation mutation({.genes = 6, .levels = 5, .gene_probability = 0.1});
  Problem<DiscreteGenome> problem;
  // sum and -sum trade off perfectly: every distinct sum is on the front.
  problem.evaluate = [](const DiscreteGenome& g) -> std::optional<ObjectiveVector> {
    const double sum = std::accumulate(g.begin(), g.end(), 0.0);
    return ObjectiveVector{sum, -sum};
  };
  problem.population_objectives = [](const std::vector<Individual<DiscreteGenome>>& p) {
    return std::vector<ObjectiveVector>(p.size(), {0.0});
  };
  DiscreteNsga2 optimizer({.population_size = 20}, mutation, problem, 8);
  optimizer.initialize([&](core::Rng& rng) { return mutation.random(rng); });
  ASSERT_EQ(optimizer.pareto_front().size(), 20u);
  // A retrained "model" now agrees with objective 0: only the largest sums are non-dominated.
  optimizer.rescore([](const DiscreteGenome&, std::span<double> objectives) {
    ASSERT_EQ(objectives.size(), 2u);  // the population objective is not offered
    objectives[1] = objectives[0];
  });
  double largest = 0;
  for (const auto& individual : optimizer.population())
    largest = std::max(largest, individual.objectives[0]);
  const auto front = optimizer.pareto_front();
  ASSERT_FALSE(front.empty());
  ASSERT_LT(front.size(), 20u);
  for (const auto& individual : front) {
    EXPECT_EQ(individual.objectives[0], largest);
    EXPECT_EQ(individual.objectives[1], largest);
    EXPECT_EQ(individual.objectives[2], 0.0);
  }
}

TEST(Nsga2, RejectsMisuseWithMessages) {
  const DiscreteMutation mutation;
  Problem<DiscreteGenome> problem;
  problem.evaluate = [](const DiscreteGenome&) -> std::optional<ObjectiveVector> {
    return ObjectiveVector{0.0};
  };
  EXPECT_THROW(DiscreteNsga2({.population_size = 1}, mutation, problem, 0), core::InputError);
  DiscreteNsga2 optimizer({.population_size = 4}, mutation, problem, 0);
  EXPECT_THROW(optimizer.step(), std::logic_error);
  EXPECT_THROW(optimizer.initialize(std::vector<DiscreteGenome>(3, DiscreteGenome(24, 0))),
               core::InputError);
}

}  // namespace
}  // namespace tres::optimizer
