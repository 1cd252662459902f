#pragma once
// The published numbers of the campaign's platform (platform::PublishedResults; the hexapod's
// are the paper's, Koos et al. 2013), looked up for the report's cells so a reader compares
// at a glance. Every lookup is nullopt when the platform published none or not that cell;
// "+++" (a compared median <= 0) is +infinity, as in our own tables.
#include <optional>
#include <string>

#include "platform/published_results.hpp"
#include "report/campaign.hpp"

namespace tres::report::paper {

using platform::PublishedResults;

// The reference gait: ground truth and on-board estimate.
std::optional<double> reference_true(const PublishedResults* p, const std::string& group);
std::optional<double> reference_estimate(const PublishedResults* p, const std::string& group);

// Ratios, differences in cm and p-values of T-Resilience against `column` (as in
// ComparisonTable::columns; nullopt: the reference gait). group "global" is the last row.
std::optional<double> ratio(const PublishedResults* p, const std::string& group,
                            const std::optional<Variant>& column);
std::optional<double> difference_cm(const PublishedResults* p, const std::string& group,
                                    const std::optional<Variant>& column);
std::optional<double> p_value(const PublishedResults* p, const std::string& group,
                              const std::optional<Variant>& column);

// T-Resilience's published median, derived: the reference gait's ground truth plus its
// difference to the reference gait (to the centimetre); other medians are that minus their
// difference.
std::optional<double> median(const PublishedResults* p, const std::string& group,
                             const Variant& variant);

// Median duration (min) and trials of a variant.
std::optional<PublishedResults::Duration> duration(const PublishedResults* p,
                                                   const Variant& variant);

// Median experimental (robot) time in minutes and its share in %.
std::optional<double> robot_minutes(const PublishedResults* p, const Variant& variant);
std::optional<double> robot_share_percent(const PublishedResults* p, const Variant& variant);

}  // namespace tres::report::paper
