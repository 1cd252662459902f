#include "report/analysis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <span>
#include <stdexcept>

#include "harness/adapt_algorithms.hpp"
#include "platforms/platforms.hpp"
#include "stats/bootstrap.hpp"
#include "stats/rank_tests.hpp"

namespace tres::report {
namespace {

// The paper's column order of Tables 3 and 6.
const std::vector<Variant>& paper_compared_order() {
  static const std::vector<Variant> order = {
      {"local-search", "tests"},   {"local-search", "time"},  {"policy-gradient", "tests"},
      {"policy-gradient", "time"}, {"self-modeling", "time"}, {"self-modeling", "tests"}};
  return order;
}

bool is_compared(const Variant& v) {
  return v != kTResilience && v != kReferenceGait && v != kPredefined;
}

std::vector<double> distances_of(const Analysis& a, const std::string& group, const Variant& v) {
  const auto cell = a.cells.find({group, v});
  return cell == a.cells.end() ? std::vector<double>{} : cell->second.distances;
}

std::optional<double> rank_sum_p(const std::vector<double>& xs, const std::vector<double>& ys) {
  if (xs.empty() || ys.empty()) return std::nullopt;
  return stats::rank_sum_test(xs, ys).p_value;
}

std::optional<double> median_or_none(const std::vector<double>& xs) {
  if (xs.empty()) return std::nullopt;
  return stats::median(xs);
}

std::vector<ReferenceRow> reference_rows(const Campaign& campaign, const Analysis& a) {
  std::vector<ReferenceRow> rows;
  for (const std::string& group : a.groups) {
    ReferenceRow row{group, {}, {}, 0, 0};
    std::vector<double> truth, estimates, recorded_by_others;
    for (const RunRecord& run : campaign.runs) {
      if (run.group != group) continue;
      if (run.reference_distance) recorded_by_others.push_back(*run.reference_distance);
      if (run.variant != kReferenceGait) continue;
      ++row.reference_runs;
      if (run.true_distance) truth.push_back(*run.true_distance);
      if (run.measured)
        estimates.push_back(*run.measured);
      else
        ++row.lost_estimates;
    }
    // Reference runs measure the gait themselves; otherwise every run recorded it.
    row.true_distance = median_or_none(truth.empty() ? recorded_by_others : truth);
    row.estimate = median_or_none(estimates);
    rows.push_back(row);
  }
  return rows;
}

std::optional<double> median_over_groups(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  return stats::median(values);
}

ComparisonTable comparison_table(const Campaign& campaign, const Analysis& a) {
  ComparisonTable table;
  table.groups = a.groups;
  for (const Variant& v : compared_variants(campaign)) table.columns.emplace_back(v);
  table.columns.emplace_back(std::nullopt);
  for (const std::string& group : a.groups) {
    const std::vector<double> ours = distances_of(a, group, kTResilience);
    if (ours.empty()) continue;
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      Comparison cmp;
      cmp.tresilience_runs = ours.size();
      cmp.tresilience_median = stats::median(ours);
      if (table.columns[c]) {
        const std::vector<double> theirs = distances_of(a, group, *table.columns[c]);
        if (theirs.empty()) continue;
        cmp.other_runs = theirs.size();
        cmp.other_median = stats::median(theirs);
        cmp.p_value = rank_sum_p(ours, theirs);
      } else {
        const auto row = std::find_if(a.reference.begin(), a.reference.end(),
                                      [&](const ReferenceRow& r) { return r.group == group; });
        if (row == a.reference.end() || !row->true_distance) continue;
        cmp.other_runs = std::max<std::size_t>(row->reference_runs, 1);
        cmp.other_median = *row->true_distance;
        std::vector<double> differences;
        for (double d : ours) differences.push_back(d - cmp.other_median);
        try {
          cmp.p_value = stats::signed_rank_test(differences).p_value;
        } catch (const std::invalid_argument&) {  // all differences zero: no test
        }
      }
      table.cells[{group, c}] = cmp;
    }
  }
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::vector<double> ratios, differences;
    for (const std::string& group : table.groups) {
      const auto cell = table.cells.find({group, c});
      if (cell == table.cells.end()) continue;
      ratios.push_back(cell->second.ratio());
      differences.push_back(cell->second.difference());
    }
    table.global_ratio.push_back(median_over_groups(ratios));
    table.global_difference.push_back(median_over_groups(differences));
  }
  return table;
}

// Fig. 12 pools the published cases where every algorithm ran when the campaign has them.
std::vector<std::string> duration_groups(const Analysis& a) {
  std::vector<std::string> published;
  if (a.published)
    for (const std::string& g : a.groups)
      if (std::ranges::find(a.published->duration_cases, g) != a.published->duration_cases.end())
        published.push_back(g);
  return published.empty() ? a.groups : published;
}

std::vector<DurationRow> duration_rows(const Campaign& campaign, const Analysis& a) {
  std::vector<DurationRow> rows;
  const std::set<std::string> pooled(a.duration_groups.begin(), a.duration_groups.end());
  for (const Variant& v : a.box_variants) {
    std::vector<double> duration, robot, compute, wall, trials, share;
    for (const RunRecord& run : campaign.runs) {
      if (run.variant != v || !pooled.contains(run.group)) continue;
      // Computing done beforehand for the run (IT&E's map) counts: it is part of what the
      // algorithm needs, even if paid once.
      const double computing = run.compute_time_s + run.prior_compute_time_s;
      const double total = run.robot_time_s + computing;
      duration.push_back(total / 60);
      robot.push_back(run.robot_time_s / 60);
      compute.push_back(computing / 60);
      wall.push_back(run.wall_time_s / 60);
      trials.push_back(run.trials);
      share.push_back(total > 0 ? run.robot_time_s / total : 0);
    }
    if (duration.empty()) continue;
    rows.push_back({v, duration.size(), stats::median(duration), stats::median(robot),
                    stats::median(compute), stats::median(wall), stats::median(trials),
                    stats::median(share), robot, std::nullopt});
  }
  const auto ours = std::find_if(rows.begin(), rows.end(),
                                 [](const DurationRow& r) { return r.variant == kTResilience; });
  if (ours != rows.end())
    for (DurationRow& row : rows)
      if (row.variant != kTResilience)
        row.robot_time_p_value = rank_sum_p(ours->robot_minutes, row.robot_minutes);
  return rows;
}

std::vector<PredefinedPanel> predefined_panels(const Campaign& campaign, const Analysis& a) {
  std::vector<PredefinedPanel> panels;
  for (const std::string& group : a.groups) {
    PredefinedPanel panel;
    panel.group = group;
    std::vector<double> best;
    // Every predefined run tries the same controllers, and a controller has one ground truth
    // on one robot: each counts once, however many runs tried it.
    std::set<std::vector<double>> counted;
    for (const RunRecord& run : campaign.runs) {
      if (run.group != group || run.variant != kPredefined) continue;
      if (run.true_distance) best.push_back(*run.true_distance);
      for (const Candidate& c : run.candidates) {
        if (!c.controller.empty() && !counted.insert(c.controller).second) continue;
        if (c.learned_true_distance) panel.learned.push_back(*c.learned_true_distance);
        if (c.true_distance) panel.on_damaged.push_back(*c.true_distance);
      }
    }
    if (best.empty() && panel.on_damaged.empty()) continue;
    if (panel.on_damaged.empty()) {
      panel.on_damaged = best;
      panel.best_per_run = true;
    }
    panel.tresilience = distances_of(a, group, kTResilience);
    const auto row = std::find_if(a.reference.begin(), a.reference.end(),
                                  [&](const ReferenceRow& r) { return r.group == group; });
    if (row != a.reference.end()) panel.reference = row->true_distance;
    panel.p_learned_vs_damaged = rank_sum_p(panel.learned, panel.on_damaged);
    panel.p_tresilience_vs_damaged = rank_sum_p(panel.tresilience, panel.on_damaged);
    panels.push_back(panel);
  }
  return panels;
}

SignedRankSummary signed_rank_summary(const Analysis& a) {
  SignedRankSummary summary;
  for (const std::string& group : a.groups) {
    const platform::NamedCase* named = platforms::find_case(group);
    if (group == "none" || (named && named->damage.text == "none")) continue;  // undamaged
    const auto cell = a.comparisons.cells.find({group, a.comparisons.columns.size() - 1});
    if (cell == a.comparisons.cells.end()) continue;
    summary.differences.emplace_back(group, cell->second.difference());
  }
  std::vector<double> values;
  for (const auto& [group, d] : summary.differences) values.push_back(d);
  if (values.empty()) return summary;
  try {
    const stats::RankTestResult test = stats::signed_rank_test(values);
    summary.statistic = test.statistic;
    summary.p_value = test.p_value;
    summary.exact = test.exact;
  } catch (const std::invalid_argument&) {  // every difference zero
  }
  return summary;
}

// The run whose ground-truth distance is closest to the group's median (the lower one on a
// tie), among T-Resilience runs with a recorded trajectory.
std::vector<TrajectoryPanel> trajectory_panels(const Campaign& campaign, const Analysis& a) {
  std::vector<TrajectoryPanel> panels;
  for (const std::string& group : a.groups) {
    std::vector<const RunRecord*> candidates;
    for (const RunRecord& run : campaign.runs)
      if (run.group == group && run.variant == kTResilience && run.true_distance &&
          run.ground_truth && !run.ground_truth->chosen_trajectory.empty())
        candidates.push_back(&run);
    if (candidates.empty()) continue;
    std::vector<double> distances;
    for (const RunRecord* run : candidates) distances.push_back(*run->true_distance);
    const double median = stats::median(distances);
    const RunRecord* chosen = *std::min_element(
        candidates.begin(), candidates.end(), [&](const RunRecord* x, const RunRecord* y) {
          const double dx = std::abs(*x->true_distance - median);
          const double dy = std::abs(*y->true_distance - median);
          return dx != dy ? dx < dy : *x->true_distance < *y->true_distance;
        });
    TrajectoryPanel panel{group, chosen->directory, *chosen->true_distance,
                          chosen->ground_truth->chosen_trajectory,
                          chosen->ground_truth->reference_trajectory};
    for (const RunRecord& run : campaign.runs)  // a reference run's own trajectory otherwise
      if (panel.reference.empty() && run.group == group && run.variant == kReferenceGait &&
          run.ground_truth)
        panel.reference = run.ground_truth->chosen_trajectory;
    panels.push_back(panel);
  }
  return panels;
}

}  // namespace

std::string variant_label(const Variant& variant) {
  std::string label = harness::algorithm_label(variant.algorithm);
  if (variant.budget) label.append(" (").append(*variant.budget).append(")");
  return label;
}

std::vector<Variant> compared_variants(const Campaign& campaign) {
  std::set<Variant> present;
  for (const RunRecord& run : campaign.runs)
    if (is_compared(run.variant)) present.insert(run.variant);
  std::vector<Variant> ordered;
  for (const Variant& v : paper_compared_order())
    if (present.erase(v) > 0) ordered.push_back(v);
  ordered.insert(ordered.end(), present.begin(), present.end());
  return ordered;
}

std::vector<Variant> box_plot_variants(const Campaign& campaign) {
  // Fig. 10 draws each algorithm's boxes side by side, tests before time.
  const std::vector<Variant> compared = compared_variants(campaign);
  std::vector<Variant> ordered;
  for (const Variant& first : compared) {
    const auto same_algorithm = [&](const Variant& v) { return v.algorithm == first.algorithm; };
    if (std::any_of(ordered.begin(), ordered.end(), same_algorithm)) continue;
    for (const Variant& v : compared)
      if (same_algorithm(v) && v.budget == "tests") ordered.push_back(v);
    for (const Variant& v : compared)
      if (same_algorithm(v) && v.budget != "tests") ordered.push_back(v);
  }
  const bool ours = std::any_of(campaign.runs.begin(), campaign.runs.end(),
                                [](const RunRecord& r) { return r.variant == kTResilience; });
  if (ours) ordered.push_back(kTResilience);
  return ordered;
}

std::vector<std::string> groups(const Campaign& campaign) {
  std::vector<std::string> found;
  for (const RunRecord& run : campaign.runs)
    if (std::find(found.begin(), found.end(), run.group) == found.end()) found.push_back(run.group);
  std::sort(found.begin(), found.end(), group_before);
  return found;
}

BoxStats box_stats(const std::vector<double>& sample) {
  BoxStats box{stats::quartiles(sample), 0, 0, {}};
  const double reach = 1.5 * (box.quartiles.upper - box.quartiles.lower);
  box.whisker_low = box.quartiles.lower;
  box.whisker_high = box.quartiles.upper;
  for (double x : sample) {
    if (x < box.quartiles.lower - reach || x > box.quartiles.upper + reach) {
      box.fliers.push_back(x);
      continue;
    }
    box.whisker_low = std::min(box.whisker_low, x);
    box.whisker_high = std::max(box.whisker_high, x);
  }
  return box;
}

std::map<std::pair<std::string, Variant>, Cell> cells(const Campaign& campaign) {
  std::map<std::pair<std::string, Variant>, Cell> result;
  for (const RunRecord& run : campaign.runs) {
    Cell& cell = result[{run.group, run.variant}];
    if (run.true_distance)
      cell.distances.push_back(*run.true_distance);
    else
      ++cell.without_truth;
  }
  return result;
}

double Comparison::ratio() const {
  if (other_median <= 0) return std::numeric_limits<double>::infinity();
  return tresilience_median / other_median;
}

namespace {

// A run's ground truth after k trials (TrialCurve's rules).
double distance_after(const std::vector<BestSoFar>& records, int k) {
  double distance = 0;
  for (const BestSoFar& b : records)
    if (b.trial <= static_cast<std::uint64_t>(k)) distance = b.true_distance.value_or(0.0);
  return distance;
}

// runs[i][k - 1]: run i's ground truth after k trials.
using DistanceTable = std::vector<std::array<double, kCurveTrials>>;

DistanceTable distance_table(const std::vector<const RunRecord*>& members) {
  DistanceTable runs(members.size());
  for (std::size_t i = 0; i < members.size(); ++i)
    for (int k = 1; k <= kCurveTrials; ++k)
      runs[i][k - 1] = distance_after(*members[i]->best_so_far, k);
  return runs;
}

// The fewest trials after which the median of the runs `members` reaches `target`.
std::optional<int> trials_to(const DistanceTable& runs, std::span<const std::size_t> members,
                             double target) {
  std::vector<double> sample(members.size());
  for (int k = 1; k <= kCurveTrials; ++k) {
    for (std::size_t i = 0; i < members.size(); ++i) sample[i] = runs[members[i]][k - 1];
    if (stats::median(sample) >= target) return k;
  }
  return std::nullopt;
}

// Fixed, so that a report made twice from the same runs is the same.
constexpr std::uint64_t kTrialsToResampleSeed = 2013;

TrialsToSpread trials_to_spread(const DistanceTable& runs, double target) {
  std::vector<std::optional<int>> draws;
  draws.reserve(kTrialsToResamples);
  stats::for_each_resample(runs.size(), kTrialsToResamples, kTrialsToResampleSeed,
                           [&](std::span<const std::size_t> resample) {
                             draws.push_back(trials_to(runs, resample, target));
                           });
  // Not reached within kCurveTrials orders after every number of trials.
  std::sort(draws.begin(), draws.end(),
            [](const auto& a, const auto& b) { return a && (!b || *a < *b); });
  const auto order_statistic = [&](double q) {
    return draws[static_cast<std::size_t>(q * static_cast<double>(draws.size() - 1))];
  };
  const auto early = std::count_if(draws.begin(), draws.end(),
                                   [](const auto& d) { return d && *d <= kEarlyTrials; });
  return {order_statistic(0.05), order_statistic(0.95),
          static_cast<double>(early) / static_cast<double>(draws.size())};
}

std::vector<TrialCurve> trial_curves(const Campaign& campaign, const Analysis& a) {
  std::map<std::pair<std::string, Variant>, std::vector<const RunRecord*>> runs;
  for (const RunRecord& run : campaign.runs)
    if (run.best_so_far) runs[{run.group, run.variant}].push_back(&run);
  std::vector<TrialCurve> curves;
  std::vector<DistanceTable> tables;  // tables[i]: curves[i]'s runs
  for (const std::string& g : a.groups)
    for (const auto& [key, members] : runs) {
      if (key.first != g) continue;
      TrialCurve curve{g, key.second, members.size(), {}, std::nullopt, std::nullopt, std::nullopt};
      const DistanceTable& table = tables.emplace_back(distance_table(members));
      for (int k = 1; k <= kCurveTrials; ++k) {
        std::vector<double> sample;
        for (const auto& run : table) sample.push_back(run[k - 1]);
        curve.after.push_back(stats::quartiles(sample));
      }
      curves.push_back(std::move(curve));
    }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    TrialCurve& curve = curves[i];
    const auto paper = std::find_if(curves.begin(), curves.end(), [&](const TrialCurve& c) {
      return c.group == curve.group && c.variant == kTResilience;
    });
    if (paper == curves.end() || paper->after.back().median <= 0) continue;
    curve.tresilience_target = paper->after.back().median;
    std::vector<std::size_t> every_run(tables[i].size());
    std::iota(every_run.begin(), every_run.end(), std::size_t{0});
    curve.trials_to_tresilience = trials_to(tables[i], every_run, *curve.tresilience_target);
    curve.trials_to_spread = trials_to_spread(tables[i], *curve.tresilience_target);
  }
  return curves;
}

bool after_the_paper(const Variant& v) {
  return is_compared(v) && !harness::is_paper_algorithm(v.algorithm);
}

// The paper's T-Resilience first, then the others in their order.
std::vector<Variant> paper_first(std::vector<Variant> variants) {
  std::stable_partition(variants.begin(), variants.end(),
                        [](const Variant& v) { return v == kTResilience; });
  return variants;
}

// Adds one run's lost trials and inferred damage to its row.
void count_blindness(const RunRecord& run, AgainstTResilienceRow& row) {
  if (run.lost_trials) {
    row.trials += static_cast<std::size_t>(run.trials);
    row.lost_trials += *run.lost_trials;
  }
  if (run.inferred_damage) {
    ++row.inferring_runs;
    row.inferred_true += *run.inferred_damage == run.damage;
  }
}

std::vector<AgainstTResilienceRow> against_tresilience(const Campaign& campaign,
                                                       const Analysis& a) {
  std::vector<AgainstTResilienceRow> rows;
  const bool any_after_the_paper =
      std::any_of(campaign.runs.begin(), campaign.runs.end(),
                  [](const RunRecord& r) { return after_the_paper(r.variant); });
  if (!any_after_the_paper) return rows;
  for (const std::string& group : a.groups) {
    const std::vector<double> ours = distances_of(a, group, kTResilience);
    const auto reference = std::find_if(a.reference.begin(), a.reference.end(),
                                        [&](const ReferenceRow& r) { return r.group == group; });
    for (const Variant& variant : paper_first(a.box_variants)) {
      const std::vector<double> theirs = distances_of(a, group, variant);
      if (theirs.empty()) continue;
      AgainstTResilienceRow row;
      row.group = group;
      row.variant = variant;
      row.runs = theirs.size();
      row.median = stats::median(theirs);
      row.tresilience_median = median_or_none(ours);
      if (variant != kTResilience) row.p_value = rank_sum_p(theirs, ours);
      if (reference != a.reference.end()) row.reference = reference->true_distance;
      for (const RunRecord& run : campaign.runs)
        if (run.group == group && run.variant == variant) count_blindness(run, row);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace

Analysis analyze(const Campaign& campaign) {
  Analysis a;
  a.groups = groups(campaign);
  for (const RunRecord& run : campaign.runs) a.titles.emplace(run.group, run.title);
  a.published = campaign.published;
  a.box_variants = box_plot_variants(campaign);
  a.cells = cells(campaign);
  a.reference = reference_rows(campaign, a);
  a.comparisons = comparison_table(campaign, a);
  a.duration_groups = duration_groups(a);
  a.durations = duration_rows(campaign, a);
  a.predefined = predefined_panels(campaign, a);
  a.signed_rank = signed_rank_summary(a);
  a.trajectories = trajectory_panels(campaign, a);
  a.trial_curves = trial_curves(campaign, a);
  a.against_tresilience = against_tresilience(campaign, a);
  std::set<std::string> presets;
  for (const RunRecord& run : campaign.runs)
    if (!run.preset.empty()) presets.insert(run.preset);
  a.presets.assign(presets.begin(), presets.end());
  return a;
}

}  // namespace tres::report
