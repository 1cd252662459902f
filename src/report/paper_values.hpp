#pragma once
// The paper's own numbers (Koos et al. 2013), printed next to ours so a reader compares at a
// glance. Cells the paper does not have are nullopt; "+++" (a compared median <= 0) is
// +infinity, as in our own tables.
#include <optional>
#include <string>

#include "report/campaign.hpp"

namespace tres::report::paper {

// Table 2: the reference gait, CODA (ground truth) and SLAM (on-board estimate), cases A-F.
std::optional<double> reference_true(const std::string& group);
std::optional<double> reference_estimate(const std::string& group);

// Table 3 (a) ratios, (b) differences in cm, and Table 6 p-values; `column` as in
// ComparisonTable::columns (nullopt: the reference gait). group "global" is the last row.
std::optional<double> ratio(const std::string& group, const std::optional<Variant>& column);
std::optional<double> difference_cm(const std::string& group, const std::optional<Variant>& column);
std::optional<double> p_value(const std::string& group, const std::optional<Variant>& column);

// T-Resilience's median in the paper, derived: Table 2's CODA value plus Table 3 (b)'s
// reference-gait difference (to the centimetre); other medians are that minus their difference.
std::optional<double> median(const std::string& group, const Variant& variant);

// Table 5 (appendix F): median duration (min) and trials of a variant.
struct Duration {
  double minutes = 0, trials = 0;
};
std::optional<Duration> duration(const Variant& variant);

// Section 5.4 and Fig. 12: median experimental (robot) time in minutes and its share in %.
std::optional<double> robot_minutes(const Variant& variant);
std::optional<double> robot_share_percent(const Variant& variant);

// Section 5.3 and Fig. 11 (case G, 10 replicates each).
inline constexpr double kPredefinedLearnedMedian = 0.47;
inline constexpr double kPredefinedDamagedMedian = 0.28;
inline constexpr double kTResilienceBlockedMedian = 0.41;
inline constexpr double kPLearnedVsDamaged = 5.4e-4;
inline constexpr double kPTResilienceVsPredefined = 0.063;
// Section 5.2: T-Resilience beats the reference gait in cases B-F, signed-rank p = 0.0625.
inline constexpr double kSignedRankP = 0.0625;

}  // namespace tres::report::paper
