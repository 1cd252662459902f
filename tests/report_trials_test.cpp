// The report's trials-to-quality curves: the best measured controller's ground truth after k
// trials, by hand on three runs per algorithm, and the trials another algorithm needs to reach
// the paper's T-Resilience median after 25; and the table of every algorithm against the
// paper's T-Resilience, with its lost trials and the damage it inferred.
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "report/analysis.hpp"

namespace tres::report {
namespace {

const std::string kGroup = "C", kDamage = "shorten:0.tibia:0.5";

RunRecord run(const std::string& algorithm, std::uint64_t seed, std::vector<BestSoFar> best) {
  RunRecord r;
  r.variant = {algorithm, std::nullopt};
  r.group = kGroup;
  r.damage = kDamage;
  r.seed = seed;
  r.best_so_far = std::move(best);
  return r;
}

TEST(TrialCurves, MedianOfTheBestSoFarAndTrialsToThePapersMedian) {
  Campaign campaign;
  campaign.runs = {
      run("t-resilience", 1, {{1, 0.1}, {10, 0.3}}),
      run("t-resilience", 2, {{3, 0.2}}),
      run("t-resilience", 3, {{2, std::nullopt}, {20, 0.5}}),  // diverged: 0 m until trial 20
      run("ite", 1, {{1, 0.35}}),
      run("ite", 2, {{2, 0.3}}),
      run("ite", 3, {{5, 0.4}}),
      run("local-search", 1, {}),  // every trial lost: 0 m throughout
  };
  const Analysis a = analyze(campaign);
  ASSERT_EQ(a.trial_curves.size(), 3u);
  auto curve = [&](const std::string& algorithm) {
    for (const TrialCurve& c : a.trial_curves)
      if (c.variant.algorithm == algorithm) return c;
    throw std::logic_error("no curve");
  };
  const TrialCurve paper = curve("t-resilience"), ite = curve("ite");
  ASSERT_EQ(paper.after.size(), 25u);
  EXPECT_EQ(paper.runs, 3u);
  EXPECT_DOUBLE_EQ(paper.after[0].median, 0.0);   // {0.1, 0, 0}
  EXPECT_DOUBLE_EQ(paper.after[2].median, 0.1);   // {0.1, 0.2, 0}
  EXPECT_DOUBLE_EQ(paper.after[9].median, 0.2);   // {0.3, 0.2, 0}
  EXPECT_DOUBLE_EQ(paper.after[24].median, 0.3);  // {0.3, 0.2, 0.5}
  EXPECT_EQ(paper.trials_to_tresilience, 20);
  EXPECT_DOUBLE_EQ(ite.after[0].median, 0.0);    // {0.35, 0, 0}
  EXPECT_DOUBLE_EQ(ite.after[1].median, 0.3);    // {0.35, 0.3, 0}: reaches 0.3 at 2 trials
  EXPECT_DOUBLE_EQ(ite.after[24].median, 0.35);  // stopped runs keep their result
  EXPECT_EQ(ite.trials_to_tresilience, 2);
  EXPECT_DOUBLE_EQ(*ite.tresilience_target, 0.3);
  EXPECT_FALSE(curve("local-search").trials_to_tresilience);
}

// The resampled fewest trials, by hand. Runs that all reach the target at trial 2: every
// resample does, so the range is one number. One run of two reaching it at trial 1 and one
// never: a resample's median reaches the target only when it draws the first run twice, a
// quarter of the time, so the 5% quantile is 1 and the 95% not within 25 trials.
TEST(TrialCurves, ResampledTrialsToThePapersMedian) {
  Campaign campaign;
  campaign.runs = {
      run("t-resilience", 1, {{1, 0.3}}),  // the target: 0.3
      run("ite", 1, {{2, 0.3}}),           run("ite", 2, {{2, 0.4}}),
      run("ite", 3, {{1, 0.1}, {2, 0.5}}), run("local-search", 1, {{1, 0.4}}),
      run("local-search", 2, {}),
  };
  const Analysis a = analyze(campaign);
  for (const TrialCurve& c : a.trial_curves) {
    ASSERT_TRUE(c.trials_to_spread) << c.variant.algorithm;
    const TrialsToSpread& s = *c.trials_to_spread;
    if (c.variant.algorithm == "ite") {
      EXPECT_EQ(s.low, 2);
      EXPECT_EQ(s.high, 2);
      EXPECT_DOUBLE_EQ(s.within_early, 1.0);
    } else if (c.variant.algorithm == "local-search") {
      EXPECT_EQ(c.trials_to_tresilience, std::nullopt);  // the median of 0.4 and 0 is 0.2
      EXPECT_EQ(s.low, 1);
      EXPECT_EQ(s.high, std::nullopt);
      EXPECT_NEAR(s.within_early, 0.25, 0.04);
    }
  }
}

// Where every trial of the paper's T-Resilience was lost, its median is 0 m, which every curve
// starts at: there is no target to reach, rather than one reached after a single trial.
TEST(TrialCurves, NoTargetWhereThePapersTrialsMeasuredNothing) {
  Campaign campaign;
  campaign.runs = {run("t-resilience", 1, {}), run("t-resilience", 2, {}),
                   run("ite", 1, {{1, 0.2}})};
  const Analysis a = analyze(campaign);
  ASSERT_EQ(a.trial_curves.size(), 2u);
  for (const TrialCurve& c : a.trial_curves) {
    EXPECT_FALSE(c.tresilience_target) << c.variant.algorithm;
    EXPECT_FALSE(c.trials_to_tresilience) << c.variant.algorithm;
    EXPECT_FALSE(c.trials_to_spread) << c.variant.algorithm;
  }
}

RunRecord scored(const std::string& algorithm, std::uint64_t seed, double distance,
                 std::size_t lost, std::optional<std::string> inferred = std::nullopt) {
  RunRecord r = run(algorithm, seed, {});
  r.true_distance = distance;
  r.reference_distance = 0.1;
  r.trials = 10;
  r.lost_trials = lost;
  r.inferred_damage = std::move(inferred);
  return r;
}

TEST(AgainstTResilience, MediansLostTrialsAndInferredDamageByHand) {
  Campaign campaign;
  campaign.runs = {
      scored("t-resilience", 1, 0.20, 6),
      scored("t-resilience", 2, 0.25, 5),
      scored("t-resilience", 3, 0.30, 4),
      scored("t-resilience-update", 1, 0.50, 2, kDamage),
      scored("t-resilience-update", 2, 0.60, 1, "lose:2"),
      scored("t-resilience-update", 3, 0.70, 0, kDamage),
  };
  const Analysis a = analyze(campaign);
  ASSERT_EQ(a.against_tresilience.size(), 2u);
  const AgainstTResilienceRow& paper = a.against_tresilience[0];
  const AgainstTResilienceRow& update = a.against_tresilience[1];
  EXPECT_EQ(paper.variant.algorithm, "t-resilience");
  EXPECT_FALSE(paper.p_value);  // not against itself
  EXPECT_EQ(paper.lost_trials, 15u);
  EXPECT_EQ(paper.trials, 30u);
  EXPECT_EQ(update.variant.algorithm, "t-resilience-update");
  EXPECT_DOUBLE_EQ(update.median, 0.60);
  EXPECT_DOUBLE_EQ(*update.tresilience_median, 0.25);
  EXPECT_DOUBLE_EQ(*update.reference, 0.1);
  // Every update run beats every paper run: exact two-sided rank-sum p of 3 against 3 with no
  // ties, 2 / C(6, 3).
  ASSERT_TRUE(update.p_value);
  EXPECT_DOUBLE_EQ(*update.p_value, 0.1);
  EXPECT_EQ(update.lost_trials, 3u);
  EXPECT_EQ(update.inferring_runs, 3u);
  EXPECT_EQ(update.inferred_true, 2u);
}

TEST(AgainstTResilience, NoTableWithoutAnAlgorithmAfterThePaper) {
  Campaign campaign;
  campaign.runs = {scored("t-resilience", 1, 0.2, 0), scored("local-search", 1, 0.1, 0)};
  EXPECT_TRUE(analyze(campaign).against_tresilience.empty());
}

}  // namespace
}  // namespace tres::report
