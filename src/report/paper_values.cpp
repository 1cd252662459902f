#include "report/paper_values.hpp"

#include <algorithm>
#include <map>

#include "report/analysis.hpp"

namespace tres::report::paper {
namespace {

platform::PublishedVariant published(const Variant& v) {
  return {v.algorithm, v.budget};
}

std::optional<double> lookup(
    const PublishedResults* p,
    const std::map<std::string, PublishedResults::Row> PublishedResults::*table,
    const std::string& group, const std::optional<Variant>& column) {
  if (!p) return std::nullopt;
  const auto row = (p->*table).find(group);
  if (row == (p->*table).end()) return std::nullopt;
  const std::optional<platform::PublishedVariant> wanted =
      column ? std::optional(published(*column)) : std::nullopt;
  const auto index = std::ranges::find(p->columns, wanted);
  if (index == p->columns.end()) return std::nullopt;
  return row->second.at(index - p->columns.begin());
}

std::optional<double> find(
    const PublishedResults* p,
    const std::map<platform::PublishedVariant, double> PublishedResults::*table, const Variant& v) {
  if (!p) return std::nullopt;
  const auto row = (p->*table).find(published(v));
  if (row == (p->*table).end()) return std::nullopt;
  return row->second;
}

}  // namespace

std::optional<double> reference_true(const PublishedResults* p, const std::string& group) {
  if (!p || !p->reference.contains(group)) return std::nullopt;
  return p->reference.at(group).first;
}

std::optional<double> reference_estimate(const PublishedResults* p, const std::string& group) {
  if (!p || !p->reference.contains(group)) return std::nullopt;
  return p->reference.at(group).second;
}

std::optional<double> ratio(const PublishedResults* p, const std::string& group,
                            const std::optional<Variant>& column) {
  return lookup(p, &PublishedResults::ratios, group, column);
}

std::optional<double> difference_cm(const PublishedResults* p, const std::string& group,
                                    const std::optional<Variant>& column) {
  return lookup(p, &PublishedResults::differences_cm, group, column);
}

std::optional<double> p_value(const PublishedResults* p, const std::string& group,
                              const std::optional<Variant>& column) {
  return lookup(p, &PublishedResults::p_values, group, column);
}

std::optional<double> median(const PublishedResults* p, const std::string& group,
                             const Variant& variant) {
  const auto reference = reference_true(p, group);
  const auto ours = difference_cm(p, group, std::nullopt);
  if (!reference || !ours) return std::nullopt;
  const double tresilience = *reference + *ours / 100;
  if (variant == kTResilience) return tresilience;
  const auto theirs = difference_cm(p, group, variant);
  if (!theirs) return std::nullopt;
  return tresilience - *theirs / 100;
}

std::optional<PublishedResults::Duration> duration(const PublishedResults* p, const Variant& v) {
  if (!p) return std::nullopt;
  const auto row = p->durations.find(published(v));
  if (row == p->durations.end()) return std::nullopt;
  return row->second;
}

std::optional<double> robot_minutes(const PublishedResults* p, const Variant& v) {
  return find(p, &PublishedResults::robot_minutes, v);
}

std::optional<double> robot_share_percent(const PublishedResults* p, const Variant& v) {
  return find(p, &PublishedResults::robot_share_percent, v);
}

}  // namespace tres::report::paper
