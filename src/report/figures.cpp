// figures/data/*.json (computed here: quartiles, whiskers, medians) and drawing them with
// matplotlib through the embedded figures/plot.py.
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <tuple>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "harness/run_directory.hpp"
#include "report/figures_script.hpp"
#include "report/report.hpp"

extern char** environ;

namespace tres::report {

using harness::write_atomically;
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// A box in the keys of matplotlib's Axes.bxp, with the points drawn over it.
ordered_json box_json(const std::string& label, const std::vector<double>& sample) {
  ordered_json box = {{"label", label}, {"n", sample.size()}, {"points", sample}};
  if (sample.empty()) return box;
  const BoxStats s = box_stats(sample);
  box["q1"] = s.quartiles.lower;
  box["med"] = s.quartiles.median;
  box["q3"] = s.quartiles.upper;
  box["whislo"] = s.whisker_low;
  box["whishi"] = s.whisker_high;
  box["fliers"] = s.fliers;
  return box;
}

ordered_json optional_json(const std::optional<double>& x) {
  return x ? ordered_json(*x) : ordered_json(nullptr);
}

ordered_json xy_json(const std::vector<Pose>& poses) {
  ordered_json points = ordered_json::array();
  for (const Pose& p : poses) points.push_back({p.x, p.y});
  return points;
}

ordered_json trajectories_json(const Analysis& a) {
  ordered_json panels = ordered_json::array();
  for (const TrajectoryPanel& p : a.trajectories)
    panels.push_back({{"group", p.group},
                      {"title", group_title(a, p.group)},
                      {"run", p.run.filename().string()},
                      {"distance", p.distance},
                      {"tresilience", xy_json(p.tresilience)},
                      {"reference", xy_json(p.reference)}});
  return panels;
}

const ReferenceRow* reference_row(const Analysis& a, const std::string& group) {
  for (const ReferenceRow& r : a.reference)
    if (r.group == group) return &r;
  return nullptr;
}

ordered_json distances_json(const Analysis& a) {
  ordered_json panels = ordered_json::array();
  for (const std::string& g : a.groups) {
    ordered_json boxes = ordered_json::array();
    for (const Variant& v : a.box_variants) {
      const auto cell = a.cells.find({g, v});
      if (cell != a.cells.end() && !cell->second.distances.empty())
        boxes.push_back(box_json(variant_label(v), cell->second.distances));
    }
    if (boxes.empty()) continue;
    const ReferenceRow* ref = reference_row(a, g);
    panels.push_back({{"group", g},
                      {"title", group_title(a, g)},
                      {"reference_true", optional_json(ref ? ref->true_distance : std::nullopt)},
                      {"reference_estimate", optional_json(ref ? ref->estimate : std::nullopt)},
                      {"boxes", boxes}});
  }
  return panels;
}

ordered_json predefined_json(const Analysis& a) {
  ordered_json panels = ordered_json::array();
  for (const PredefinedPanel& p : a.predefined) {
    ordered_json boxes = ordered_json::array();
    if (!p.learned.empty()) boxes.push_back(box_json("Predefined,\nrobot learned for", p.learned));
    boxes.push_back(box_json(
        p.best_per_run ? "Predefined (best of set),\ndamaged robot" : "Predefined,\ndamaged robot",
        p.on_damaged));
    if (!p.tresilience.empty())
      boxes.push_back(box_json("T-Resilience,\ndamaged robot", p.tresilience));
    panels.push_back({{"group", p.group},
                      {"title", group_title(a, p.group)},
                      {"reference_true", optional_json(p.reference)},
                      {"boxes", boxes}});
  }
  return panels;
}

ordered_json durations_json(const Analysis& a) {
  ordered_json bars = ordered_json::array();
  for (const DurationRow& r : a.durations)
    bars.push_back({{"label", variant_label(r.variant)},
                    {"duration_min", r.duration_min},
                    {"robot_share_percent", 100 * r.robot_share},
                    {"optimization_share_percent", 100 * (1 - r.robot_share)},
                    {"robot_box", box_json(variant_label(r.variant), r.robot_minutes)}});
  return {{"groups", a.duration_groups}, {"bars", bars}};
}

ordered_json pareto_json(const Campaign& campaign, const Analysis& a) {
  ordered_json panels = ordered_json::array();
  for (const std::string& g : a.groups) {
    ordered_json runs = ordered_json::array();
    std::optional<double> threshold;
    for (const RunRecord& run : campaign.runs) {
      if (run.group != g || run.variant != kTResilience || run.pareto.empty()) continue;
      ordered_json points = ordered_json::array();
      for (const ParetoPoint& p : run.pareto)
        points.push_back({p.predicted_discrepancy, p.self_performance});
      ordered_json final_choice = nullptr;
      if (run.final_choice)
        final_choice = {run.final_choice->predicted_discrepancy,
                        run.final_choice->self_performance};
      runs.push_back({{"seed", run.seed}, {"points", points}, {"final", final_choice}});
      if (!threshold) threshold = run.transferable_threshold;
    }
    if (runs.empty()) continue;
    panels.push_back({{"group", g},
                      {"title", group_title(a, g)},
                      {"threshold", optional_json(threshold)},
                      {"runs", runs}});
  }
  return panels;
}

ordered_json trial_curves_json(const Analysis& a) {
  ordered_json panels = ordered_json::array();
  for (const std::string& g : a.groups) {
    ordered_json lines = ordered_json::array();
    for (const TrialCurve& c : a.trial_curves) {
      if (c.group != g) continue;
      ordered_json q1 = ordered_json::array(), med = ordered_json::array(),
                   q3 = ordered_json::array();
      for (const stats::Quartiles& q : c.after) {
        q1.push_back(q.lower);
        med.push_back(q.median);
        q3.push_back(q.upper);
      }
      lines.push_back({{"label", variant_label(c.variant)},
                       {"runs", c.runs},
                       {"q1", q1},
                       {"median", med},
                       {"q3", q3},
                       {"trials_to_tresilience", c.trials_to_tresilience
                                                     ? ordered_json(*c.trials_to_tresilience)
                                                     : ordered_json(nullptr)}});
    }
    if (!lines.empty())
      panels.push_back({{"group", g}, {"title", group_title(a, g)}, {"lines", lines}});
  }
  return panels;
}

// Exit status of `argv`, or a message when it cannot be started.
std::variant<int, std::string> run_process(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = ::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (error != 0) return fmt::format("cannot run '{}': {}", arguments[0], std::strerror(error));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return fmt::format("cannot wait for '{}'", arguments[0]);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

std::vector<FigureStatus> write_figure_data(const Campaign& campaign, const Analysis& a,
                                            const fs::path& figures) {
  fs::create_directories(figures / "data");
  write_atomically(figures / "plot.py", kFiguresScript);
  const std::vector<std::tuple<const char*, ordered_json, std::string>> data = {
      {"fig9_trajectories", trajectories_json(a),
       "no T-Resilience run (t-resilience) has a ground_truth.json with trajectories"},
      {"fig10_distances", distances_json(a), "no run has a ground-truth distance"},
      {"fig11_predefined", predefined_json(a), "no predefined-controller runs"},
      {"fig12_time", durations_json(a), "no runs of the compared algorithms"},
      {"pareto_fronts", pareto_json(campaign, a),
       "no T-Resilience run (t-resilience) has a pareto.json"},
      {"trials_to_quality", trial_curves_json(a),
       "no run records its best controller trial by trial (best_so_far)"}};
  std::vector<FigureStatus> status;
  for (const auto& [name, json, absent] : data) {
    const bool empty = json.is_array() ? json.empty() : json.at("bars").empty();
    write_atomically(figures / "data" / (std::string(name) + ".json"), json.dump(1) + "\n");
    status.push_back({name, !empty, false, empty ? absent : ""});
  }
  return status;
}

std::optional<std::string> draw_figures(const std::string& python, const fs::path& figures,
                                        std::vector<FigureStatus>& status) {
  const std::string install = fmt::format(
      "install Debian's python3-matplotlib (apt-get install python3-matplotlib, or "
      "scripts/setup.sh), then draw them with: {} {} {}",
      python, (figures / "plot.py").string(), figures.string());
  const auto probe = run_process({python, "-c", "import matplotlib"});
  if (const auto* message = std::get_if<std::string>(&probe))
    return fmt::format("figures not drawn: {}; {}", *message, install);
  if (std::get<int>(probe) != 0)
    return fmt::format("figures not drawn: matplotlib is not available to {}; {}", python, install);
  const auto plot = run_process({python, (figures / "plot.py").string(), figures.string()});
  if (const auto* message = std::get_if<std::string>(&plot)) return *message;
  if (std::get<int>(plot) != 0)
    return fmt::format("figures/plot.py failed (exit status {}): see its messages above",
                       std::get<int>(plot));
  std::optional<std::string> missing;
  for (FigureStatus& s : status) {
    if (!s.has_data) continue;
    s.drawn = fs::is_regular_file(figures / (s.name + ".png")) &&
              fs::is_regular_file(figures / (s.name + ".svg"));
    if (!s.drawn) missing = fmt::format("figures/plot.py did not draw {}", s.name);
  }
  return missing;
}

}  // namespace tres::report
