#pragma once
// The numbers of the report, computed from a Campaign with src/stats (medians, quartiles,
// Wilcoxon tests): one struct per table or figure of the paper. Nothing here reads or
// writes a file; the markdown, the CSV tables and the figures' data are made from these.
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "report/campaign.hpp"
#include "stats/descriptive.hpp"

namespace tres::report {

inline const Variant kTResilience{"t-resilience", std::nullopt};
inline const Variant kReferenceGait{"reference", std::nullopt};
inline const Variant kPredefined{"predefined", std::nullopt};

// "Local search (tests)", "T-Resilience".
std::string variant_label(const Variant& variant);
// The compared variants in the paper's column order (Tables 3 and 6): local search tests,
// time; policy gradient tests, time; self-modeling time, tests. Then any other variant found.
std::vector<Variant> compared_variants(const Campaign& campaign);
// Every variant drawn in Fig. 10, in its order (tests before time), T-Resilience last.
std::vector<Variant> box_plot_variants(const Campaign& campaign);
std::vector<std::string> groups(const Campaign& campaign);  // report order

// A box as matplotlib draws it (Fig. 10 caption): hinges at the quartiles, whiskers at the
// most extreme points within 1.5 box lengths, the points beyond as fliers.
struct BoxStats {
  stats::Quartiles quartiles;
  double whisker_low = 0, whisker_high = 0;
  std::vector<double> fliers;
};
BoxStats box_stats(const std::vector<double>& sample);  // throws on an empty sample

// Ground-truth distances of the runs of one variant in one group.
struct Cell {
  std::vector<double> distances;  // runs with a ground truth
  std::size_t without_truth = 0;  // finished runs whose true_displacement is null
  std::size_t runs() const { return distances.size() + without_truth; }
};
std::map<std::pair<std::string, Variant>, Cell> cells(const Campaign& campaign);

// Table 2: the reference gait in one group.
struct ReferenceRow {
  std::string group;
  std::optional<double> true_distance;  // median over the group's reference-gait measurements
  std::optional<double> estimate;       // median on-board estimate (reference runs only)
  std::size_t reference_runs = 0, lost_estimates = 0;
};

// T-Resilience against one other variant (or the reference gait) in one group.
struct Comparison {
  std::size_t tresilience_runs = 0, other_runs = 0;
  double tresilience_median = 0, other_median = 0;
  std::optional<double> p_value;  // rank-sum; signed-rank against the reference gait
  // Ratio of medians; +infinity ("+++" in the paper) when the other's median is <= 0.
  double ratio() const;
  double difference() const { return tresilience_median - other_median; }
};

// Tables 3 and 6: columns are the compared variants, then the reference gait (no variant).
struct ComparisonTable {
  std::vector<std::string> groups;
  std::vector<std::optional<Variant>> columns;                      // nullopt: the reference gait
  std::map<std::pair<std::string, std::size_t>, Comparison> cells;  // absent: not run
  std::vector<std::optional<double>> global_ratio, global_difference;  // medians over groups
};

// Table 5 and Fig. 12: durations of one variant's runs (minutes). Duration is robot time
// plus compute time: what the run would take with a real robot.
struct DurationRow {
  Variant variant;
  std::size_t runs = 0;
  double duration_min = 0, robot_min = 0, compute_min = 0, wall_min = 0, trials = 0;
  double robot_share = 0;                    // median over runs of robot time / duration, in [0, 1]
  std::vector<double> robot_minutes;         // per run, for Fig. 12 (b)
  std::optional<double> robot_time_p_value;  // rank-sum against T-Resilience's robot time
};

// Fig. 11: predefined controllers in one group.
struct PredefinedPanel {
  std::string group;
  std::vector<double> learned;      // on the robot they were learned for
  std::vector<double> on_damaged;   // the same controllers on the damaged robot
  bool best_per_run = false;        // on_damaged holds each run's result, not every candidate
  std::vector<double> tresilience;  // T-Resilience on the damaged robot
  std::optional<double> reference;  // reference gait's ground truth
  std::optional<double> p_learned_vs_damaged, p_tresilience_vs_damaged;
};

// Section 5.2: one-sample signed-rank test of T-Resilience's median minus the reference gait
// over the damaged groups.
struct SignedRankSummary {
  std::vector<std::pair<std::string, double>> differences;  // group, median - reference (m)
  std::optional<double> statistic, p_value;
  bool exact = false;
};

// Fig. 9: the run of median ground-truth distance, with the trajectories of ground_truth.json.
struct TrajectoryPanel {
  std::string group;
  std::filesystem::path run;
  double distance = 0;
  std::vector<Pose> tresilience, reference;
};

// The trials-to-quality figure: per group and variant, the ground truth of the best measured
// controller after k robot trials, k = 1..kCurveTrials, over the runs that record it. A run
// that stopped before k trials keeps its result; before its first measured trial (all lost so
// far) and when the physics diverged a run counts 0 m: it has no gait that walks.
inline constexpr int kCurveTrials = 25;
inline constexpr int kEarlyTrials = 12;  // the table's second look, half of kCurveTrials
// How far "the fewest trials" can be trusted with a handful of runs: the runs resampled with
// replacement (kTrialsToResamples times, the target held at the paper's measured median), the
// trials to the target of each resample's median curve.
inline constexpr std::size_t kTrialsToResamples = 2000;
struct TrialsToSpread {
  std::optional<int> low, high;  // its 5% and 95% quantiles; none: not within kCurveTrials
  double within_early = 0;       // the share of resamples reaching it within kEarlyTrials
};
struct TrialCurve {
  std::string group;
  Variant variant;
  std::size_t runs = 0;
  std::vector<stats::Quartiles> after;  // after[k - 1]: after k trials
  // The paper's T-Resilience median after kCurveTrials trials in the same group, when it is
  // above 0 m; none: no such runs, or their trials measured nothing (a median every curve
  // starts at, so no target).
  std::optional<double> tresilience_target;
  // The fewest trials whose median reaches that target; none: no target, or not within
  // kCurveTrials.
  std::optional<int> trials_to_tresilience;
  std::optional<TrialsToSpread> trials_to_spread;  // none: no target
};

// Beyond the paper: one variant in one group against the paper's T-Resilience and the
// reference gait, with how blind its robot was (trials whose tracking was lost) and, for a
// self-model update, how often the damage it inferred is the run's true damage.
struct AgainstTResilienceRow {
  std::string group;
  Variant variant;
  std::size_t runs = 0;  // with a ground truth
  double median = 0;
  std::optional<double> tresilience_median;           // none: no T-Resilience runs in the group
  std::optional<double> p_value;                      // rank-sum against T-Resilience's runs
  std::optional<double> reference;                    // the reference gait's ground truth
  std::size_t trials = 0, lost_trials = 0;            // over the runs with a journal
  std::size_t inferring_runs = 0, inferred_true = 0;  // runs that infer a damage; right ones
};

struct Analysis {
  std::vector<std::string> groups;
  std::map<std::string, std::string> titles;  // of each group, as its runs' platform names it
  std::shared_ptr<const platform::PublishedResults> published;  // Campaign::published
  std::vector<Variant> box_variants;
  std::map<std::pair<std::string, Variant>, Cell> cells;
  std::vector<ReferenceRow> reference;
  ComparisonTable comparisons;
  std::vector<DurationRow> durations;
  std::vector<std::string> duration_groups;  // the groups Fig. 12 pools
  std::vector<PredefinedPanel> predefined;
  SignedRankSummary signed_rank;
  std::vector<TrajectoryPanel> trajectories;               // groups with a ground_truth.json only
  std::vector<TrialCurve> trial_curves;                    // groups and variants with best_so_far
  std::vector<AgainstTResilienceRow> against_tresilience;  // when a variant is after the paper
  std::vector<std::string> presets;                        // distinct, sorted
};

Analysis analyze(const Campaign& campaign);

}  // namespace tres::report
