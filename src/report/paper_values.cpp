#include "report/paper_values.hpp"

#include <array>
#include <limits>
#include <map>

#include "report/analysis.hpp"

namespace tres::report::paper {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::nullopt_t kNone = std::nullopt;

// Columns: local search tests, time; policy search tests, time; self-modeling time, tests;
// reference gait (Tables 3 and 6 of the paper). kNone: a cell the paper did not run.
using Row = std::array<std::optional<double>, 7>;
const std::map<std::string, Row> kRatios = {{"A", {4.5, 2.5, 3.3, 4.5, 6.3, 19.0, 1.0}},
                                            {"B", {2.3, 2.2, 2.3, 2.3, kInf, 3.2, 2.3}},
                                            {"C", {2.8, 1.7, 2.8, 2.8, kInf, kInf, 1.8}},
                                            {"D", {1.4, 1.1, 2.1, 3.0, kInf, kInf, kInf}},
                                            {"E", {3.4, 2.8, kNone, kNone, kNone, kNone, 4.3}},
                                            {"F", {1.7, 1.3, kNone, kNone, kNone, kNone, 4.5}},
                                            {"global", {2.8, 2.0, 2.6, 2.9, kInf, kInf, 3.3}}};
const std::map<std::string, Row> kDifferences = {{"A", {59, 45, 53, 59, 64, 72, -2}},
                                                 {"B", {34, 33, 34, 34, 63, 42, 35}},
                                                 {"C", {29, 18, 29, 29, 63, 74, 20}},
                                                 {"D", {9, 2, 16, 20, 38, 30, 30}},
                                                 {"E", {46, 42, kNone, kNone, kNone, kNone, 50}},
                                                 {"F", {18, 10, kNone, kNone, kNone, kNone, 35}},
                                                 {"global", {32, 26, 32, 32, 63, 57, 33}}};
const std::map<std::string, Row> kPValues = {
    {"A", {0.008, 0.008, 0.008, 0.008, 0.008, 0.008, 1.000}},
    {"B", {0.008, 0.016, 0.016, 0.016, 0.008, 0.008, 0.063}},
    {"C", {0.016, 0.151, 0.008, 0.008, 0.008, 0.008, 0.063}},
    {"D", {0.151, 0.548, 0.016, 0.087, 0.063, 0.008, 0.063}},
    {"E", {0.008, 0.008, kNone, kNone, kNone, kNone, 0.063}},
    {"F", {0.008, 0.063, kNone, kNone, kNone, kNone, 0.063}}};
const std::map<std::string, std::pair<double, double>> kReference = {
    {"A", {0.78, 0.75}}, {"B", {0.26, 0.17}}, {"C", {0.25, 0.26}},
    {"D", {0.00, 0.00}}, {"E", {0.15, 0.04}}, {"F", {0.10, 0.16}}};

std::optional<std::size_t> column_index(const std::optional<Variant>& column) {
  if (!column) return 6;
  static const std::array<Variant, 6> order = {
      Variant{"local-search", "tests"},    Variant{"local-search", "time"},
      Variant{"policy-gradient", "tests"}, Variant{"policy-gradient", "time"},
      Variant{"self-modeling", "time"},    Variant{"self-modeling", "tests"}};
  for (std::size_t i = 0; i < order.size(); ++i)
    if (order[i] == *column) return i;
  return std::nullopt;
}

std::optional<double> lookup(const std::map<std::string, Row>& table, const std::string& group,
                             const std::optional<Variant>& column) {
  const auto row = table.find(group);
  const auto index = column_index(column);
  if (row == table.end() || !index) return std::nullopt;
  return row->second[*index];
}

}  // namespace

std::optional<double> reference_true(const std::string& group) {
  const auto row = kReference.find(group);
  if (row == kReference.end()) return std::nullopt;
  return row->second.first;
}

std::optional<double> reference_estimate(const std::string& group) {
  const auto row = kReference.find(group);
  if (row == kReference.end()) return std::nullopt;
  return row->second.second;
}

std::optional<double> ratio(const std::string& group, const std::optional<Variant>& column) {
  return lookup(kRatios, group, column);
}

std::optional<double> difference_cm(const std::string& group,
                                    const std::optional<Variant>& column) {
  return lookup(kDifferences, group, column);
}

std::optional<double> p_value(const std::string& group, const std::optional<Variant>& column) {
  return lookup(kPValues, group, column);
}

std::optional<double> median(const std::string& group, const Variant& variant) {
  const auto reference = reference_true(group);
  const auto ours = difference_cm(group, std::nullopt);
  if (!reference || !ours) return std::nullopt;
  const double tresilience = *reference + *ours / 100;
  if (variant == kTResilience) return tresilience;
  const auto theirs = difference_cm(group, variant);
  if (!theirs) return std::nullopt;
  return tresilience - *theirs / 100;
}

std::optional<Duration> duration(const Variant& v) {
  static const std::map<Variant, Duration> table = {{{"local-search", "time"}, {20, 50}},
                                                    {{"local-search", "tests"}, {10, 25}},
                                                    {{"policy-gradient", "time"}, {25, 60}},
                                                    {{"policy-gradient", "tests"}, {13, 30}},
                                                    {{"self-modeling", "time"}, {25, 11}},
                                                    {{"self-modeling", "tests"}, {250, 25}},
                                                    {kTResilience, {19, 25}}};
  const auto row = table.find(v);
  if (row == table.end()) return std::nullopt;
  return row->second;
}

// Fig. 12 draws one bar per algorithm, each for its full run (about 20, 25, 250, 19 min).
std::optional<double> robot_minutes(const Variant& v) {
  static const std::map<Variant, double> table = {{{"local-search", "time"}, 8.5},
                                                  {{"policy-gradient", "time"}, 10.8},
                                                  {{"self-modeling", "tests"}, 3.6},
                                                  {kTResilience, 6.3}};
  const auto row = table.find(v);
  if (row == table.end()) return std::nullopt;
  return row->second;
}

std::optional<double> robot_share_percent(const Variant& v) {
  static const std::map<Variant, double> table = {{{"self-modeling", "tests"}, 1},
                                                  {kTResilience, 29}};
  const auto row = table.find(v);
  if (row == table.end()) return std::nullopt;
  return row->second;
}

}  // namespace tres::report::paper
