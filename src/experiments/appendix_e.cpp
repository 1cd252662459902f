#include "experiments/appendix_e.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>

#include "adaptation/self_model_robot.hpp"
#include "baselines/local_search.hpp"
#include "baselines/policy_gradient.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"
#include "harness/run_directory.hpp"
#include "platforms/platforms.hpp"
#include "stats/descriptive.hpp"

namespace tres::experiments {
namespace fs = std::filesystem;
using namespace harness;
using nlohmann::ordered_json;

namespace {

constexpr std::array<long long, 7> kPaperCheckpoints = {25, 30, 50, 60, 1000, 20000, 100000};
constexpr std::array<const char*, 2> kAlgorithms = {"local-search", "policy-gradient"};

// The paper's medians (appendix E), where it gives them.
std::optional<double> paper_median(const std::string& algorithm, long long evaluations) {
  static const std::map<std::pair<std::string, long long>, double> values = {
      {{"local-search", 25}, 0.23},    {{"local-search", 50}, 0.30},
      {{"local-search", 20000}, 0.66}, {{"policy-gradient", 30}, 0.06},
      {{"policy-gradient", 60}, 0.13}, {{"policy-gradient", 20000}, 0.50}};
  const auto it = values.find({algorithm, evaluations});
  return it == values.end() ? std::nullopt : std::optional(it->second);
}

// Both curves of a run. The value at checkpoint k is taken once the algorithm is done with
// its k-th evaluation (when evaluation k + 1 starts, or the run ends), so that an update made
// right after evaluation k counts: the policy gradient's c after 30 evaluations is c after
// its second iteration's update.
class Curve final : public baselines::Observer {
 public:
  Curve(const std::vector<long long>& checkpoints, const adaptation::SelfModel& model)
      : checkpoints_(checkpoints), model_(&model) {}
  void on_trial(const baselines::Trial& t) override {
    settle();
    if (baselines::better(t.measurement.performance, best_)) best_ = t.measurement.performance;
    made_ = static_cast<long long>(t.trial_id);
  }
  void on_current(const adaptation::Parameters& controller,
                  const baselines::Trial* measured) override {
    current_ = controller;
    known_ = measured != nullptr;
    current_value_ = measured ? measured->measurement.performance : std::nullopt;
  }
  AppendixECurve finish() && {
    settle();
    return std::move(curve_);
  }

 private:
  void settle() {
    if (std::find(checkpoints_.begin(), checkpoints_.end(), made_) == checkpoints_.end()) return;
    curve_.best_so_far[made_] = best_;
    curve_.current[made_] = current_performance();
  }
  // Never tried (the policy gradient's c): predicted once, not counted as an evaluation.
  std::optional<double> current_performance() {
    if (!known_) {
      const auto prediction = model_->predict(current_);
      current_value_ = prediction ? std::optional(prediction->performance) : std::nullopt;
      known_ = true;
    }
    return current_value_;
  }

  std::vector<long long> checkpoints_;
  const adaptation::SelfModel* model_;
  long long made_ = 0;
  std::optional<double> best_;
  adaptation::Parameters current_;
  bool known_ = false;
  std::optional<double> current_value_;
  AppendixECurve curve_;
};

struct Task {
  std::size_t algorithm = 0;
  long long run = 0;
  std::uint64_t seed = 0;
  fs::path file;
};

ordered_json curve_json(const std::map<long long, std::optional<double>>& curve) {
  ordered_json values = ordered_json::object();
  for (const auto& [k, v] : curve)
    values[std::to_string(k)] = v ? nlohmann::json(*v) : nlohmann::json();
  return values;
}

ordered_json run_task(const Task& task, const AppendixEOptions& o,
                      const std::vector<long long>& checkpoints,
                      const adaptation::SelfModel& model) {
  const auto start = std::chrono::steady_clock::now();
  const AppendixECurve curve =
      appendix_e_curve(kAlgorithms[task.algorithm], o.evaluations, task.seed, model, checkpoints);
  ordered_json j;
  j["algorithm"] = kAlgorithms[task.algorithm];
  j["run"] = task.run;
  j["seed"] = task.seed;
  j["evaluations"] = o.evaluations;
  j["current"] = curve_json(curve.current);
  j["best_so_far"] = curve_json(curve.best_so_far);
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return j;
}

// A finished run's file, when it is for these settings.
std::optional<nlohmann::json> finished(const Task& task, const AppendixEOptions& o) {
  if (!core::path_exists(task.file)) return std::nullopt;
  const nlohmann::json j = core::read_json_file(task.file.string(), "appendix E run");
  if (j.value("seed", std::uint64_t{0}) != task.seed ||
      j.value("evaluations", 0LL) != o.evaluations)
    throw core::InputError(fmt::format(
        "{} is from an experiment with other settings: use another --out", task.file.string()));
  if (!j.contains("current"))
    throw core::InputError(
        fmt::format("{} has no `current` curve (an older tres wrote it): use another --out",
                    task.file.string()));
  return j;
}

struct Summary {
  std::size_t runs = 0;
  double median = 0, q1 = 0, q3 = 0, min = 0, max = 0;
};

// Over the runs of `algorithm` that have a number for checkpoint k in `curve`.
std::optional<Summary> summarize(const std::vector<Task>& tasks,
                                 const std::vector<std::optional<nlohmann::json>>& results,
                                 std::size_t algorithm, const char* curve, long long k) {
  std::vector<double> values;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i].algorithm != algorithm) continue;
    const nlohmann::json& v = (*results[i])[curve][std::to_string(k)];
    if (v.is_number()) values.push_back(v.get<double>());
  }
  if (values.empty()) return std::nullopt;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return Summary{values.size(),
                 stats::quantile(values, 0.5),
                 stats::quantile(values, 0.25),
                 stats::quantile(values, 0.75),
                 *lo,
                 *hi};
}

std::string csv_row(const char* algorithm, const char* quantity, long long k, const Summary& s,
                    const std::string& paper) {
  return fmt::format("{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{}\n", algorithm, quantity, k,
                     s.runs, s.median, s.q1, s.q3, s.min, s.max, paper);
}

std::string median_text(const std::optional<Summary>& s) {
  return s ? fmt::format("{:.2f}", s->median) : "-";
}
std::string quartiles_text(const std::optional<Summary>& s) {
  return s ? fmt::format("{:.2f} - {:.2f}", s->q1, s->q3) : "-";
}

// DIR/appendix-e.csv and the Markdown table, from the finished runs.
std::pair<std::string, std::string> tables(
    const AppendixEOptions& o, const std::vector<long long>& checkpoints,
    const std::vector<Task>& tasks, const std::vector<std::optional<nlohmann::json>>& results) {
  std::string csv = "algorithm,quantity,evaluations,runs,median,q1,q3,min,max,paper_median\n";
  std::string table = fmt::format(
      "# Appendix E: forward displacement on the self-model (m)\n\n"
      "{} runs per algorithm, {} evaluations each, seed {}; medians over runs. `current c`: the "
      "algorithm's current controller after that many evaluations (the paper's Fig. 15 quantity; "
      "the policy gradient's c is never tried by the algorithm and is predicted outside the "
      "count); `best so far`: the best evaluation so far (what `tres adapt` returns). Lost "
      "trials count as nothing measured.\n\n"
      "| algorithm | evaluations | current c: median | q1 - q3 | best so far: median | q1 - q3 "
      "| paper median |\n|---|---|---|---|---|---|---|\n",
      o.runs, o.evaluations, o.seed);
  for (std::size_t a = 0; a < kAlgorithms.size(); ++a)
    for (long long k : checkpoints) {
      const std::optional<double> paper = paper_median(kAlgorithms[a], k);
      const std::string paper_text = paper ? fmt::format("{:.2f}", *paper) : "";
      const auto current = summarize(tasks, results, a, "current", k);
      const auto best = summarize(tasks, results, a, "best_so_far", k);
      if (current) csv += csv_row(kAlgorithms[a], "current", k, *current, paper_text);
      if (best) csv += csv_row(kAlgorithms[a], "best_so_far", k, *best, "");
      table += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", kAlgorithms[a], k,
                           median_text(current), quartiles_text(current), median_text(best),
                           quartiles_text(best), paper ? paper_text : "-");
    }
  return {csv, table};
}

}  // namespace

AppendixECurve appendix_e_curve(const std::string& algorithm, long long evaluations,
                                std::uint64_t seed, const adaptation::SelfModel& model,
                                const std::vector<long long>& checkpoints) {
  if (evaluations < 1)
    throw core::InputError(fmt::format("--evaluations must be at least 1 (got {})", evaluations));
  adaptation::SelfModelRobot robot(model);
  Curve curve(checkpoints, model);
  const auto n = static_cast<std::size_t>(evaluations);
  if (algorithm == "local-search") {
    baselines::LocalSearchParams p;
    p.trials = n;
    baselines::local_search(p, model.parameter_count(), robot, seed, &curve);
  } else if (algorithm == "policy-gradient") {
    baselines::PolicyGradientParams p;
    p.iterations = (n + p.perturbations - 1) / p.perturbations;
    baselines::policy_gradient(p, model.parameter_count(), robot, seed, &curve);
  } else {
    throw core::InputError(fmt::format("appendix E: no algorithm '{}'", algorithm));
  }
  return std::move(curve).finish();
}

std::vector<long long> appendix_e_checkpoints(long long evaluations) {
  std::vector<long long> result;
  for (long long k : kPaperCheckpoints)
    if (k < evaluations) result.push_back(k);
  result.push_back(evaluations);
  return result;
}

void run_appendix_e(const AppendixEOptions& o, std::FILE* progress) {
  if (o.runs < 1) throw core::InputError(fmt::format("--runs must be at least 1 (got {})", o.runs));
  if (o.evaluations < 1)
    throw core::InputError(fmt::format("--evaluations must be at least 1 (got {})", o.evaluations));
  if (o.out.empty()) throw core::InputError("--out DIR is required");
  const fs::path dir = o.out, runs_dir = dir / "runs";
  fs::create_directories(runs_dir);
  const std::vector<long long> checkpoints = appendix_e_checkpoints(o.evaluations);

  std::vector<Task> tasks;
  for (std::size_t a = 0; a < kAlgorithms.size(); ++a)
    for (long long r = 1; r <= o.runs; ++r) {
      const std::uint64_t seed =
          core::derive_seed(core::derive_seed(o.seed, a + 1), static_cast<std::uint64_t>(r));
      tasks.push_back({a, r, seed, runs_dir / fmt::format("{}-{:03}.json", kAlgorithms[a], r)});
    }
  std::vector<std::optional<nlohmann::json>> results(tasks.size());
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    results[i] = finished(tasks[i], o);
    if (!results[i]) missing.push_back(i);
  }
  if (progress) {
    fmt::print(progress,
               "appendix E: {} runs x {} evaluations per algorithm on the self-model; {} runs "
               "already done, {} to do\n",
               o.runs, o.evaluations, tasks.size() - missing.size(), missing.size());
    std::fflush(progress);
  }

  const platforms::Choice choice = platforms::choose(o.platform);
  const platform::Platform& platform = *choice;
  const std::unique_ptr<adaptation::SelfModel> self_model =
      platform.self_model(platform.self_model_settings());
  const adaptation::SelfModel& model = *self_model;
  std::mutex print;
  tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t m) {
    const Task& task = tasks[missing[m]];
    const ordered_json j = run_task(task, o, checkpoints, model);
    write_atomically(task.file, j.dump(2) + "\n");
    results[missing[m]] = nlohmann::json::parse(j.dump());
    if (progress) {
      const std::lock_guard lock(print);
      const std::string last = std::to_string(o.evaluations);
      fmt::print(progress, "  {} run {}: current c {}, best {} after {} evaluations ({:.0f} s)\n",
                 kAlgorithms[task.algorithm], task.run, j["current"][last].dump(),
                 j["best_so_far"][last].dump(), o.evaluations, j["seconds"].get<double>());
      std::fflush(progress);
    }
  });

  const auto [csv, table] = tables(o, checkpoints, tasks, results);
  write_atomically(dir / "appendix-e.csv", csv);
  write_atomically(dir / "appendix-e.md", table);
  if (progress) {
    fmt::print(progress, "\n{}\nwrote {} and {}\n", table, (dir / "appendix-e.csv").string(),
               (dir / "appendix-e.md").string());
    std::fflush(progress);
  }
}

}  // namespace tres::experiments
