// The report's trials-to-quality curves: the best measured controller's ground truth after k
// trials, by hand on three runs per algorithm, and the trials another algorithm needs to reach
// the paper's T-Resilience median after 25.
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
  EXPECT_FALSE(curve("local-search").trials_to_tresilience);
}

}  // namespace
}  // namespace tres::report
