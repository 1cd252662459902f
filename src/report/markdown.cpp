// report.md: one short function per table or figure, each followed by the paper's numbers.
#include <algorithm>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "harness/adapt_algorithms.hpp"
#include "report/paper_values.hpp"
#include "report/report.hpp"
#include "report/text.hpp"

namespace tres::report {
namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;
using paper::PublishedResults;

// `text` as inline code (built with fmt: GCC 12 warns falsely on "lit" + std::string).
std::string code(const std::string& text) {
  return fmt::format("`{}`", text);
}

std::string column_label(const std::optional<Variant>& column) {
  return column ? variant_label(*column) : "Reference gait";
}

std::string figure_block(const std::vector<FigureStatus>& figures, const std::string& name,
                         const std::string& caption) {
  const auto f = std::find_if(figures.begin(), figures.end(),
                              [&](const FigureStatus& s) { return s.name == name; });
  if (f == figures.end() || !f->has_data)
    return fmt::format("*Figure not drawn: {}.*\n\n", f == figures.end() ? "no data" : f->note);
  if (!f->drawn)
    return fmt::format(
        "*Figure not drawn (matplotlib unavailable or failed; its data is in "
        "`figures/data/{}.json`).*\n\n",
        name);
  return fmt::format("![{}](figures/{}.png)\n\n*{}* ([SVG](figures/{}.svg))\n\n", caption, name,
                     caption, name);
}

// `a`, or `a`, `b` and `c`.
std::string roots_text(const Campaign& campaign) {
  std::string text;
  for (std::size_t i = 0; i < campaign.roots.size(); ++i) {
    if (i > 0) text += i + 1 == campaign.roots.size() ? " and " : ", ";
    text += code(campaign.roots[i].string());
  }
  return text;
}

std::string header(const Campaign& campaign, const Analysis& a, const std::string& command) {
  std::string presets;
  for (const std::string& p : a.presets) presets.append(presets.empty() ? "" : ", ").append(p);
  std::string text = fmt::format(
      "# T-Resilience campaign report\n\n"
      "Made by `tres report` from the run directories under {} alone; regenerate with\n\n"
      "```sh\n{}\n```\n\n"
      "- **{}** finished runs (preset{}: {}); **{}** unfinished and **{}** unreadable (listed "
      "at the end, not used).\n"
      "- Distances are **ground truth** in metres: the simulated robot's forward displacement "
      "in 3 s{}. The algorithms saw only on-board estimates.\n"
      "- {}{} marks a cell not run, never a zero.\n"
      "- Tables as CSV in `tables/`, figure data in `figures/data/`; `python3 figures/plot.py "
      "figures` redraws the figures.\n\n",
      roots_text(campaign), command, campaign.runs.size(), a.presets.size() == 1 ? "" : "s",
      presets.empty() ? "unknown" : presets, campaign.unfinished.size(), campaign.unreadable.size(),
      a.published ? fmt::format(" ({})", a.published->notes.ground_truth) : "",
      a.published ? fmt::format("Beside each table and figure: the paper's numbers ({}). ",
                                a.published->source)
                  : "",
      kMissing);
  return text;
}

std::string runs_per_cell(const Campaign& campaign, const Analysis& a) {
  std::vector<Variant> columns = a.box_variants;
  for (const Variant& v : {kReferenceGait, kPredefined})
    if (std::any_of(campaign.runs.begin(), campaign.runs.end(),
                    [&](const RunRecord& r) { return r.variant == v; }))
      columns.push_back(v);
  std::vector<std::string> head = {"case", "damage"};
  for (const Variant& v : columns) head.push_back(variant_label(v));
  Rows rows;
  for (const std::string& g : a.groups) {
    const auto first = std::find_if(campaign.runs.begin(), campaign.runs.end(),
                                    [&](const RunRecord& r) { return r.group == g; });
    std::vector<std::string> row = {g, code(first->damage)};
    for (const Variant& v : columns) {
      const auto cell = a.cells.find({g, v});
      row.push_back(cell == a.cells.end() ? kMissing : std::to_string(cell->second.runs()));
    }
    rows.push_back(row);
  }
  return "## Runs per cell\n\n" + markdown_table(head, rows) + "\n";
}

std::string table2(const Analysis& a) {
  const PublishedResults* published = a.published.get();
  std::vector<std::string> head = {"Test case"};
  Rows rows(published ? 4 : 2);
  rows[0] = {"Ground truth (m)"};
  rows[1] = {"On-board estimate (m)"};
  if (published) {
    rows[2] = {fmt::format("Paper: {} (m)", published->ground_truth_name)};
    rows[3] = {fmt::format("Paper: {} (m)", published->estimate_name)};
  }
  bool any_estimate = false;
  for (const ReferenceRow& r : a.reference) {
    head.push_back(r.group);
    rows[0].push_back(fixed(r.true_distance, 3));
    std::string estimate = fixed(r.estimate, 3);
    if (r.lost_estimates > 0) estimate += fmt::format(" ({} lost)", r.lost_estimates);
    rows[1].push_back(estimate);
    any_estimate = any_estimate || r.estimate;
    if (!published) continue;
    rows[2].push_back(fixed(paper::reference_true(published, r.group), 2));
    rows[3].push_back(fixed(paper::reference_estimate(published, r.group), 2));
  }
  std::string text =
      "## Table 2: the reference gait in every case\n\n"
      "Median over the case's measurements of the reference gait (appendix C), one 3 s "
      "trial each. The ground truth is the reference-gait runs' own when there are any, "
      "otherwise the `reference_true_displacement` every run records.\n\n" +
      markdown_table(head, rows) + "\n";
  if (!any_estimate)
    text +=
        "No reference-gait run (`algorithm: reference`) in this campaign: no on-board "
        "estimate.\n\n";
  return text;
}

std::string fig9(const Analysis& a, const std::vector<FigureStatus>& figures) {
  std::string text =
      "## Fig. 9: median T-Resilience trajectory against the reference gait\n\n"
      "Solid: the T-Resilience run of median ground-truth distance in each case; dashed: the "
      "reference gait on the same damaged robot (body position at the end of each 30 ms "
      "control step, from the runs' `ground_truth.json`)." +
      (a.published ? " " + a.published->notes.trajectories : std::string()) + "\n\n";
  text += figure_block(figures, "fig9_trajectories", "Fig. 9: median trajectories");
  if (!a.trajectories.empty()) {
    Rows rows;
    for (const TrajectoryPanel& p : a.trajectories)
      rows.push_back({p.group, code(p.run.filename().string()), fixed(p.distance, 3)});
    text += markdown_table({"case", "median run", "distance (m)"}, rows) + "\n";
  }
  return text;
}

std::string quartile_text(const Cell& cell) {
  if (cell.distances.empty()) return kMissing;
  const stats::Quartiles q = stats::quartiles(cell.distances);
  return fmt::format("{:.2f} [{:.2f}, {:.2f}]", q.median, q.lower, q.upper);
}

std::string fig10(const Analysis& a, const std::vector<FigureStatus>& figures) {
  std::string text =
      "## Fig. 10: ground-truth distance per case and algorithm\n\n"
      "Boxes: quartiles, whiskers to the most extreme point within 1.5 box lengths, every run "
      "a dot. Dashed line: the reference gait's ground truth; solid line: its on-board "
      "estimate. Variants: *tests* after about 25 robot trials, *time* after about the "
      "duration of a T-Resilience run (appendix D).\n\n";
  text += figure_block(figures, "fig10_distances", "Fig. 10: distance covered in 3 s (m)");
  std::vector<std::string> head = {"case"};
  for (const Variant& v : a.box_variants) head.push_back(variant_label(v));
  Rows ours, theirs;
  for (const std::string& g : a.groups) {
    std::vector<std::string> row = {g}, paper_row = {g};
    for (const Variant& v : a.box_variants) {
      const auto cell = a.cells.find({g, v});
      row.push_back(cell == a.cells.end() ? kMissing : quartile_text(cell->second));
      paper_row.push_back(fixed(paper::median(a.published.get(), g, v), 2));
    }
    ours.push_back(row);
    theirs.push_back(paper_row);
  }
  text += "Median [lower quartile, upper quartile], m:\n\n" + markdown_table(head, ours);
  if (a.published)
    text += "\n" + a.published->notes.medians + ":\n\n" + markdown_table(head, theirs);
  text += "\n";
  return text;
}

std::vector<std::string> comparison_head(const ComparisonTable& t) {
  std::vector<std::string> head = {"case"};
  for (const auto& c : t.columns) head.push_back(column_label(c));
  return head;
}

// Rows of a table over our comparisons; `cell` formats one Comparison.
template <class Format, class Global>
Rows comparison_rows(const ComparisonTable& t, Format cell, Global global) {
  Rows rows;
  for (const std::string& g : t.groups) {
    std::vector<std::string> row = {g};
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const auto x = t.cells.find({g, c});
      row.push_back(x == t.cells.end() ? kMissing : cell(x->second));
    }
    rows.push_back(row);
  }
  if constexpr (!std::is_same_v<Global, std::nullptr_t>) {
    std::vector<std::string> row = {"global median"};
    for (std::size_t c = 0; c < t.columns.size(); ++c) row.push_back(global(c));
    rows.push_back(row);
  }
  return rows;
}

// "Paper:" and the published table of the compared cases and columns; nothing without
// published results.
template <class Lookup>
std::string paper_table(const PublishedResults* published, Lookup lookup, bool with_global) {
  if (!published) return "";
  std::vector<std::optional<Variant>> columns;
  for (const auto& c : published->columns)
    columns.push_back(c ? std::optional(Variant{c->algorithm, c->budget}) : std::nullopt);
  std::vector<std::string> head = {"case"};
  for (const auto& c : columns) head.push_back(column_label(c));
  Rows rows;
  std::vector<std::string> cases = published->compared_cases;
  if (with_global) cases.push_back("global");
  for (const std::string& g : cases) {
    std::vector<std::string> row = {g == "global" ? "global median" : g};
    for (const auto& c : columns) row.push_back(lookup(g, c));
    rows.push_back(row);
  }
  return "\nPaper:\n\n" + markdown_table(head, rows);
}

std::string table3(const Analysis& a) {
  const PublishedResults* published = a.published.get();
  const ComparisonTable& t = a.comparisons;
  if (t.cells.empty())
    return "## Table 3: T-Resilience against the others\n\nNo case has T-Resilience runs and "
           "runs to compare them with.\n\n";
  const Rows ratios = comparison_rows(
      t, [](const Comparison& x) { return ratio_text(x.ratio()); },
      [&](std::size_t c) { return ratio_text(t.global_ratio[c]); });
  const Rows differences = comparison_rows(
      t, [](const Comparison& x) { return centimetres_text(x.difference(), false); },
      [&](std::size_t c) { return centimetres_text(t.global_difference[c], false); });
  return "## Table 3: T-Resilience against the others\n\n"
         "Ratio and difference of the medians of ground-truth distance, T-Resilience over "
         "(minus) the column's. +++: the compared median is <= 0. Global median: the median "
         "of the column over the cases (+++ counting as the largest).\n\n"
         "(a) Ratios between median performance values\n\n" +
         markdown_table(comparison_head(t), ratios) +
         paper_table(
             published,
             [&](const std::string& g, const std::optional<Variant>& c) {
               return ratio_text(paper::ratio(published, g, c));
             },
             true) +
         "\n(b) Differences between median performance values (cm)\n\n" +
         markdown_table(comparison_head(t), differences) +
         paper_table(
             published,
             [&](const std::string& g, const std::optional<Variant>& c) {
               return centimetres_text(paper::difference_cm(published, g, c), true);
             },
             true) +
         "\n";
}

const DurationRow* duration_row(const Analysis& a, const Variant& v) {
  for (const DurationRow& r : a.durations)
    if (r.variant == v) return &r;
  return nullptr;
}

// "time (tests)" as in the paper's Table 5; one value for one-variant algorithms.
template <class Field>
std::string time_and_tests(const Analysis& a, const std::string& algorithm, Field field) {
  const DurationRow* single = duration_row(a, {algorithm, std::nullopt});
  if (single) return field(*single);
  const DurationRow* time = duration_row(a, {algorithm, "time"});
  const DurationRow* tests = duration_row(a, {algorithm, "tests"});
  return fmt::format("{} ({})", time ? field(*time) : kMissing, tests ? field(*tests) : kMissing);
}

std::vector<std::string> duration_algorithms(const Analysis& a) {
  std::vector<std::string> order = {"local-search", "policy-gradient", "t-resilience",
                                    "self-modeling"};
  for (const DurationRow& r : a.durations)
    if (std::find(order.begin(), order.end(), r.variant.algorithm) == order.end())
      order.push_back(r.variant.algorithm);
  std::erase_if(order, [&](const std::string& algorithm) {
    return std::none_of(a.durations.begin(), a.durations.end(),
                        [&](const DurationRow& r) { return r.variant.algorithm == algorithm; });
  });
  return order;
}

std::string groups_text(const std::vector<std::string>& groups) {
  std::string text;
  for (const std::string& g : groups) text.append(text.empty() ? "" : ", ").append(g);
  return text;
}

std::string table5(const Analysis& a) {
  Rows rows;
  for (const std::string& algorithm : duration_algorithms(a)) {
    const auto minutes = [](const DurationRow& r) { return fmt::format("{:.1f}", r.duration_min); };
    const auto trials = [](const DurationRow& r) { return fmt::format("{:.0f}", r.trials); };
    const auto robot = [](const DurationRow& r) { return fmt::format("{:.1f}", r.robot_min); };
    const auto compute = [](const DurationRow& r) { return fmt::format("{:.1f}", r.compute_min); };
    const auto wall = [](const DurationRow& r) { return fmt::format("{:.1f}", r.wall_min); };
    const auto paper_of = [&](const std::optional<std::string>& budget, bool want_minutes) {
      const auto d = paper::duration(a.published.get(), {algorithm, budget});
      if (!d) return std::string(kMissing);
      return fmt::format("{:.0f}", want_minutes ? d->minutes : d->trials);
    };
    const bool single = algorithm == "t-resilience";
    const auto paper_cell = [&](bool want_minutes) {
      if (single) return paper_of(std::nullopt, want_minutes);
      return fmt::format("{} ({})", paper_of("time", want_minutes),
                         paper_of("tests", want_minutes));
    };
    rows.push_back({harness::algorithm_label(algorithm), time_and_tests(a, algorithm, minutes),
                    time_and_tests(a, algorithm, trials), time_and_tests(a, algorithm, robot),
                    time_and_tests(a, algorithm, compute), time_and_tests(a, algorithm, wall)});
    if (a.published) rows.back().insert(rows.back().end(), {paper_cell(true), paper_cell(false)});
  }
  std::vector<std::string> head = {"Algorithm",        "Median duration (min)", "Median trials",
                                   "Robot time (min)", "Compute time (min)",    "Wall time (min)"};
  if (a.published) head.insert(head.end(), {"Paper: duration (min)", "Paper: trials"});
  return fmt::format(
             "## Table 5: median duration and robot trials (appendix F)\n\n"
             "\"time\" variant, the \"tests\" variant in parentheses; cases {}. Duration = "
             "robot time (3 s and the reset per trial, as a real robot would take) + compute "
             "time (for IT&E, making its map included: done once per platform, needed by every "
             "run); "
             "the wall time of the simulation is given for reference (it spends no real robot "
             "time).\n\n",
             groups_text(a.duration_groups)) +
         markdown_table(head, rows) + "\n";
}

std::string fig11(const Analysis& a, const std::vector<FigureStatus>& figures) {
  const std::optional<PublishedResults::Predefined> published =
      a.published ? a.published->predefined : std::nullopt;
  std::string text =
      std::string("## Fig. 11: predefined controllers against T-Resilience\n\n") +
      (published ? published->design
                 : std::string("Controllers learned beforehand for one damaged robot, on that "
                               "robot and on the case's damaged robot, against T-Resilience on "
                               "the latter.")) +
      " Dashed: the reference gait." +
      (a.published ? " " + a.published->notes.predefined : std::string()) + "\n\n";
  if (a.predefined.empty()) return text + "No predefined-controller runs in this campaign.\n\n";
  text += figure_block(figures, "fig11_predefined", "Fig. 11: predefined controllers (m)");
  Rows rows;
  const auto med = [](const std::vector<double>& xs) {
    return xs.empty() ? std::string(kMissing) : fmt::format("{:.2f}", stats::median(xs));
  };
  for (const PredefinedPanel& p : a.predefined)
    rows.push_back({p.group, med(p.learned), med(p.on_damaged), med(p.tresilience),
                    p_text(p.p_learned_vs_damaged), p_text(p.p_tresilience_vs_damaged)});
  if (published)
    rows.push_back(
        {fmt::format("paper ({})", published->blocked_case), fixed(published->learned_median, 2),
         fixed(published->damaged_median, 2), fixed(published->t_resilience_median, 2),
         p_text(published->p_learned_vs_damaged), p_text(published->p_t_resilience_vs_predefined)});
  text += markdown_table({"case", "learned for (m)", "damaged robot (m)", "T-Resilience (m)",
                          "p learned vs damaged", "p T-Resilience vs predefined"},
                         rows) +
          "\n";
  if (std::any_of(a.predefined.begin(), a.predefined.end(),
                  [](const PredefinedPanel& p) { return p.best_per_run; }))
    text +=
        "Runs without a `candidates` list: the damaged-robot box holds each run's best "
        "controller, not every candidate.\n\n";
  return text;
}

std::string fig12(const Analysis& a, const std::vector<FigureStatus>& figures) {
  std::string text = fmt::format(
      "## Fig. 12: robot time against optimization time\n\n"
      "Median share of each run's duration spent on the robot (3 s trials and resets) and "
      "computing, cases {}{}\n\n",
      groups_text(a.duration_groups),
      a.published ? " " + a.published->notes.durations : std::string("."));
  text += figure_block(figures, "fig12_time", "Fig. 12: distribution of duration");
  Rows rows;
  for (const DurationRow& r : a.durations) {
    rows.push_back({variant_label(r.variant), fmt::format("{:.1f}", r.duration_min),
                    fmt::format("{:.0f}", 100 * r.robot_share),
                    fmt::format("{:.0f}", 100 * (1 - r.robot_share)), "0",
                    fmt::format("{:.1f}", r.robot_min), p_text(r.robot_time_p_value)});
    if (a.published)
      rows.back().insert(rows.back().end(),
                         {fixed(paper::robot_share_percent(a.published.get(), r.variant), 0),
                          fixed(paper::robot_minutes(a.published.get(), r.variant), 1)});
  }
  std::vector<std::string> head = {
      "Algorithm",        "Median duration (min)",       "Robot %", "Optimization %", "Sensing %",
      "Robot time (min)", "p robot time vs T-Resilience"};
  if (a.published) head.insert(head.end(), {"Paper: robot %", "Paper: robot time (min)"});
  return text + markdown_table(head, rows) + "\n";
}

std::string table6(const Analysis& a) {
  const ComparisonTable& t = a.comparisons;
  if (t.cells.empty()) return "## Table 6: Wilcoxon p-values\n\nNothing to compare.\n\n";
  const Rows rows = comparison_rows(
      t, [](const Comparison& x) { return p_text(x.p_value); }, nullptr);
  return "## Table 6: statistical significance (appendix G)\n\n"
         "Two-sided Wilcoxon rank-sum p-values, T-Resilience against each column's runs; "
         "against the reference gait (a single value per case), the one-sample signed-rank "
         "test of T-Resilience's distances minus it.\n\n" +
         markdown_table(comparison_head(t), rows) +
         paper_table(
             a.published.get(),
             [&](const std::string& g, const std::optional<Variant>& c) {
               return p_text(paper::p_value(a.published.get(), g, c));
             },
             false) +
         "\n";
}

std::string signed_rank(const Analysis& a) {
  const SignedRankSummary& s = a.signed_rank;
  std::string text =
      "## Section 5.2: T-Resilience against the reference gait over the damaged cases\n\n"
      "One-sample Wilcoxon signed-rank test (two-sided) of T-Resilience's median minus the "
      "reference gait's ground truth, one value per damaged case." +
      (a.published ? " " + a.published->notes.signed_rank : std::string()) + "\n\n";
  if (s.differences.empty()) return text + "No damaged case with T-Resilience runs.\n\n";
  Rows rows;
  for (const auto& [group, d] : s.differences) rows.push_back({group, centimetres_text(d, false)});
  text += markdown_table({"case", "median − reference (cm)"}, rows) + "\n";
  if (!s.p_value) return text + "Every difference is zero: no test.\n\n";
  return text + fmt::format("n = {}, W = {:.1f}, p = {} ({}).\n\n", s.differences.size(),
                            *s.statistic, p_text(s.p_value),
                            s.exact ? "exact" : "normal approximation");
}

std::string pareto(const std::vector<FigureStatus>& figures) {
  return "## Beyond the paper: T-Resilience's final Pareto fronts\n\n"
         "Each T-Resilience run's final non-dominated set (`pareto.json`): self-model "
         "performance F_self against the predicted discrepancy; stars, the final choice "
         "(the best F_self within the transferability threshold, dotted).\n\n" +
         figure_block(figures, "pareto_fronts", "Final Pareto fronts per case");
}

std::string trials_to_target(const TrialCurve& c) {
  if (!c.tresilience_target) return "no target";
  return c.trials_to_tresilience ? fmt::format("{}", *c.trials_to_tresilience)
                                 : std::string("\u2014");
}

std::string trials_text(const std::optional<int>& trials) {
  return trials ? fmt::format("{}", *trials) : fmt::format("over {}", kCurveTrials);
}

std::string trials_to_spread(const TrialCurve& c) {
  if (!c.trials_to_spread) return "\u2014";
  const TrialsToSpread& s = *c.trials_to_spread;
  return s.low == s.high ? trials_text(s.low)
                         : fmt::format("{}\u2013{}", trials_text(s.low), trials_text(s.high));
}

std::string within_early(const TrialCurve& c) {
  return c.trials_to_spread ? fmt::format("{:.0f}%", 100 * c.trials_to_spread->within_early)
                            : std::string("\u2014");
}

std::string trials_to_quality(const Analysis& a, const std::vector<FigureStatus>& figures) {
  std::string text = fmt::format(
      "## Beyond the paper: trials to quality\n\n"
      "The ground truth of each run's best measured controller after k robot trials, k = 1..{0} "
      "(median and quartiles over the runs; `best_so_far` in result.json). A run that stopped "
      "earlier keeps its result; before its first measured trial, or when the physics "
      "diverged, a run counts 0 m. The table gives the fewest trials whose median reaches the "
      "paper's T-Resilience median after {0} trials in the same case (\u2014: not within {0}; "
      "no target: no T-Resilience runs in the case, or their median is not above 0 m, their "
      "trials measured nothing). With a few runs a case that number moves by several trials "
      "from one set of seeds to another, so beside it: the runs resampled with replacement "
      "({1} resamples, the target held), the 5-95% range of the resamples' fewest trials, and "
      "the share of resamples that reach the target within {2} trials.\n\n",
      kCurveTrials, kTrialsToResamples, kEarlyTrials);
  text += figure_block(figures, "trials_to_quality", "Ground truth against robot trials");
  Rows rows;
  for (const TrialCurve& c : a.trial_curves)
    rows.push_back({c.group, variant_label(c.variant), fmt::format("{}", c.runs),
                    fmt::format("{:.3f}", c.after[kEarlyTrials - 1].median),
                    fmt::format("{:.3f}", c.after.back().median), trials_to_target(c),
                    trials_to_spread(c), within_early(c)});
  if (rows.empty()) return text + "No run records its best controller trial by trial.\n\n";
  return text +
         markdown_table(
             {"case", "algorithm", "runs", fmt::format("median after {} trials (m)", kEarlyTrials),
              fmt::format("median after {} trials (m)", kCurveTrials),
              "trials to T-Resilience's median", "resampled, 5-95%",
              fmt::format("resampled, within {} trials", kEarlyTrials)},
             rows) +
         "\n";
}

std::string share_text(std::size_t part, std::size_t whole) {
  if (whole == 0) return "\u2014";
  return fmt::format("{:.0f}% ({} of {})", 100.0 * static_cast<double>(part) / whole, part, whole);
}

std::string against_tresilience(const Analysis& a) {
  if (a.against_tresilience.empty()) return "";
  std::string text =
      "## Beyond the paper: every algorithm against the paper's T-Resilience\n\n"
      "Median ground truth of each algorithm's runs against the paper's T-Resilience in the "
      "same case (two-sided Wilcoxon rank-sum p) and against the reference gait; the share of "
      "all robot trials whose tracking the robot's own sensors lost (those trials gave no "
      "measured distance); and, for the self-model update, the runs whose last model's damage "
      "is the run's true damage (the algorithm inferred it from its trials; the report scores "
      "it).\n\n";
  Rows rows;
  const auto metres = [](std::optional<double> x) {
    return x ? fmt::format("{:.3f}", *x) : std::string("\u2014");
  };
  for (const AgainstTResilienceRow& r : a.against_tresilience)
    rows.push_back({r.group, variant_label(r.variant), fmt::format("{}", r.runs),
                    fmt::format("{:.3f}", r.median), metres(r.tresilience_median),
                    r.p_value ? p_text(r.p_value) : std::string("\u2014"), metres(r.reference),
                    share_text(r.lost_trials, r.trials),
                    r.inferring_runs ? fmt::format("{} of {}", r.inferred_true, r.inferring_runs)
                                     : std::string("\u2014")});
  return text +
         markdown_table({"case", "algorithm", "runs", "median (m)", "T-Resilience's median (m)",
                         "p against T-Resilience", "reference gait (m)", "trials lost",
                         "damage inferred right"},
                        rows) +
         "\n";
}

std::string skipped(const Campaign& campaign) {
  std::string text = "## Unfinished and unreadable runs\n\n";
  if (campaign.unfinished.empty() && campaign.unreadable.empty()) return text + "None.\n";
  Rows rows;
  for (const auto* list : {&campaign.unfinished, &campaign.unreadable})
    for (const SkippedRun& s : *list)
      rows.push_back({code(shown_path(campaign, s.directory)), s.reason});
  return text + markdown_table({"run directory", "status"}, rows);
}

}  // namespace

std::string markdown(const Campaign& campaign, const Analysis& a,
                     const std::vector<FigureStatus>& figures, const std::string& command) {
  return header(campaign, a, command) + runs_per_cell(campaign, a) + table2(a) + fig9(a, figures) +
         fig10(a, figures) + table3(a) + table5(a) + fig11(a, figures) + fig12(a, figures) +
         table6(a) + signed_rank(a) + pareto(figures) + trials_to_quality(a, figures) +
         against_tresilience(a) + skipped(campaign);
}

}  // namespace tres::report
