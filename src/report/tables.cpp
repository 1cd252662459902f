// tables/*.csv: every table of the report in a machine-readable form (empty = not run).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "harness/run_directory.hpp"
#include "report/paper_values.hpp"
#include "report/report.hpp"
#include "report/text.hpp"

namespace tres::report {

using harness::write_atomically;
namespace {

namespace fs = std::filesystem;

std::string budget_text(const std::optional<Variant>& v) {
  return v && v->budget ? *v->budget : "";
}

std::string algorithm_text(const std::optional<Variant>& v) {
  return v ? v->algorithm : "reference";
}

std::optional<double> median_of(const std::vector<double>& xs) {
  if (xs.empty()) return std::nullopt;
  return stats::median(xs);
}

std::string runs_csv(const Campaign& campaign) {
  std::string text =
      csv_row({"directory", "case", "damage", "algorithm", "budget", "seed", "preset", "trials",
               "robot_time_s", "compute_time_s", "wall_time_s", "measured_displacement",
               "true_displacement", "reference_true_displacement"});
  for (const RunRecord& r : campaign.runs)
    text += csv_row(
        {shown_path(campaign, r.directory), r.group, r.damage, r.variant.algorithm,
         budget_text(r.variant), std::to_string(r.seed), r.preset, std::to_string(r.trials),
         csv_number(r.robot_time_s), csv_number(r.compute_time_s), csv_number(r.wall_time_s),
         csv_number(r.measured), csv_number(r.true_distance), csv_number(r.reference_distance)});
  return text;
}

std::string skipped_csv(const Campaign& campaign) {
  std::string text = csv_row({"directory", "status"});
  for (const auto* list : {&campaign.unfinished, &campaign.unreadable})
    for (const SkippedRun& s : *list)
      text += csv_row({shown_path(campaign, s.directory), s.reason});
  return text;
}

std::string reference_csv(const Analysis& a) {
  std::string text = csv_row({"case", "true_displacement", "estimate", "reference_runs",
                              "lost_estimates", "paper_coda", "paper_slam"});
  for (const ReferenceRow& r : a.reference)
    text += csv_row({r.group, csv_number(r.true_distance), csv_number(r.estimate),
                     std::to_string(r.reference_runs), std::to_string(r.lost_estimates),
                     csv_number(paper::reference_true(a.published.get(), r.group)),
                     csv_number(paper::reference_estimate(a.published.get(), r.group))});
  return text;
}

std::string medians_csv(const Analysis& a) {
  std::string text = csv_row({"case", "algorithm", "budget", "runs", "without_ground_truth",
                              "lower_quartile", "median", "upper_quartile", "paper_median"});
  for (const std::string& g : a.groups)
    for (const Variant& v : a.box_variants) {
      const auto cell = a.cells.find({g, v});
      if (cell == a.cells.end()) continue;
      std::optional<stats::Quartiles> q;
      if (!cell->second.distances.empty()) q = stats::quartiles(cell->second.distances);
      text += csv_row({g, v.algorithm, budget_text(v), std::to_string(cell->second.runs()),
                       std::to_string(cell->second.without_truth), q ? csv_number(q->lower) : "",
                       q ? csv_number(q->median) : "", q ? csv_number(q->upper) : "",
                       csv_number(paper::median(a.published.get(), g, v))});
    }
  return text;
}

std::string comparisons_csv(const Analysis& a) {
  const ComparisonTable& t = a.comparisons;
  std::string text =
      csv_row({"case", "compared_algorithm", "compared_budget", "tresilience_runs", "compared_runs",
               "tresilience_median", "compared_median", "ratio", "difference_cm", "test", "p_value",
               "paper_ratio", "paper_difference_cm", "paper_p_value"});
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string test = t.columns[c] ? "rank-sum" : "signed-rank";
    for (const std::string& g : t.groups) {
      const auto cell = t.cells.find({g, c});
      if (cell == t.cells.end()) continue;
      const Comparison& x = cell->second;
      text += csv_row({g, algorithm_text(t.columns[c]), budget_text(t.columns[c]),
                       std::to_string(x.tresilience_runs), std::to_string(x.other_runs),
                       csv_number(x.tresilience_median), csv_number(x.other_median),
                       csv_number(x.ratio()), csv_number(x.difference() * 100), test,
                       csv_number(x.p_value),
                       csv_number(paper::ratio(a.published.get(), g, t.columns[c])),
                       csv_number(paper::difference_cm(a.published.get(), g, t.columns[c])),
                       csv_number(paper::p_value(a.published.get(), g, t.columns[c]))});
    }
    text +=
        csv_row({"global", algorithm_text(t.columns[c]), budget_text(t.columns[c]), "", "", "", "",
                 csv_number(t.global_ratio[c]),
                 t.global_difference[c] ? csv_number(*t.global_difference[c] * 100) : "", "", "",
                 csv_number(paper::ratio(a.published.get(), "global", t.columns[c])),
                 csv_number(paper::difference_cm(a.published.get(), "global", t.columns[c])), ""});
  }
  return text;
}

std::string durations_csv(const Analysis& a) {
  std::string text = csv_row({"algorithm", "budget", "runs", "duration_min", "trials", "robot_min",
                              "compute_min", "wall_min", "robot_share_percent",
                              "robot_time_p_value", "paper_duration_min", "paper_trials"});
  for (const DurationRow& r : a.durations) {
    const auto p = paper::duration(a.published.get(), r.variant);
    text += csv_row({r.variant.algorithm, budget_text(r.variant), std::to_string(r.runs),
                     csv_number(r.duration_min), csv_number(r.trials), csv_number(r.robot_min),
                     csv_number(r.compute_min), csv_number(r.wall_min),
                     csv_number(r.robot_share * 100), csv_number(r.robot_time_p_value),
                     p ? csv_number(p->minutes) : "", p ? csv_number(p->trials) : ""});
  }
  return text;
}

std::string predefined_csv(const Analysis& a) {
  std::string text =
      csv_row({"case", "learned_median", "on_damaged_median", "best_per_run", "tresilience_median",
               "reference", "p_learned_vs_damaged", "p_tresilience_vs_damaged"});
  for (const PredefinedPanel& p : a.predefined)
    text += csv_row({p.group, csv_number(median_of(p.learned)), csv_number(median_of(p.on_damaged)),
                     p.best_per_run ? "1" : "0", csv_number(median_of(p.tresilience)),
                     csv_number(p.reference), csv_number(p.p_learned_vs_damaged),
                     csv_number(p.p_tresilience_vs_damaged)});
  return text;
}

std::string signed_rank_csv(const Analysis& a) {
  const SignedRankSummary& s = a.signed_rank;
  std::string cases;
  for (const auto& [group, d] : s.differences) cases.append(cases.empty() ? "" : " ").append(group);
  return csv_row({"cases", "n", "statistic", "p_value", "exact", "paper_p_value"}) +
         csv_row({cases, std::to_string(s.differences.size()), csv_number(s.statistic),
                  csv_number(s.p_value), s.exact ? "1" : "0",
                  a.published && a.published->signed_rank_p
                      ? csv_number(*a.published->signed_rank_p)
                      : ""});
}

}  // namespace

std::vector<fs::path> write_tables(const Campaign& campaign, const Analysis& a,
                                   const fs::path& directory) {
  fs::create_directories(directory);
  const std::vector<std::pair<const char*, std::string>> files = {
      {"runs.csv", runs_csv(campaign)},
      {"unfinished.csv", skipped_csv(campaign)},
      {"table2_reference.csv", reference_csv(a)},
      {"fig10_medians.csv", medians_csv(a)},
      {"table3_table6_comparisons.csv", comparisons_csv(a)},
      {"table5_durations.csv", durations_csv(a)},
      {"fig11_predefined.csv", predefined_csv(a)},
      {"signed_rank.csv", signed_rank_csv(a)}};
  std::vector<fs::path> written;
  for (const auto& [name, text] : files) {
    write_atomically(directory / name, text);
    written.push_back(directory / name);
  }
  return written;
}

}  // namespace tres::report
