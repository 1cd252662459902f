#include "app/appendix_e.hpp"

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
#include "app/hexapod_bindings.hpp"
#include "app/run_directory.hpp"
#include "baselines/local_search.hpp"
#include "baselines/policy_gradient.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "stats/descriptive.hpp"

namespace tres::app {
namespace fs = std::filesystem;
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

// Best-so-far performance at the checkpoints (empty while nothing was measured).
class Curve final : public baselines::Observer {
 public:
  explicit Curve(const std::vector<long long>& checkpoints) : checkpoints_(checkpoints) {}
  void on_trial(const baselines::Trial& t) override {
    if (baselines::better(t.measurement.performance, best_)) best_ = t.measurement.performance;
    if (std::find(checkpoints_.begin(), checkpoints_.end(), static_cast<long long>(t.trial_id)) !=
        checkpoints_.end())
      values_[static_cast<long long>(t.trial_id)] = best_;
  }
  const std::map<long long, std::optional<double>>& values() const { return values_; }

 private:
  std::vector<long long> checkpoints_;
  std::optional<double> best_;
  std::map<long long, std::optional<double>> values_;
};

struct Task {
  std::size_t algorithm = 0;
  long long run = 0;
  std::uint64_t seed = 0;
  fs::path file;
};

ordered_json run_task(const Task& task, const AppendixEOptions& o,
                      const std::vector<long long>& checkpoints, const HexapodSelfModel& model) {
  const auto start = std::chrono::steady_clock::now();
  adaptation::SelfModelRobot robot(model);
  Curve curve(checkpoints);
  const std::size_t evaluations = static_cast<std::size_t>(o.evaluations);
  if (task.algorithm == 0) {
    baselines::LocalSearchParams p;
    p.trials = evaluations;
    baselines::local_search(p, model.parameter_count(), robot, task.seed, &curve);
  } else {
    baselines::PolicyGradientParams p;
    p.iterations = (evaluations + p.perturbations - 1) / p.perturbations;
    baselines::policy_gradient(p, model.parameter_count(), robot, task.seed, &curve);
  }
  ordered_json j;
  j["algorithm"] = kAlgorithms[task.algorithm];
  j["run"] = task.run;
  j["seed"] = task.seed;
  j["evaluations"] = o.evaluations;
  ordered_json values = ordered_json::object();
  for (const auto& [k, v] : curve.values())
    values[std::to_string(k)] = v ? nlohmann::json(*v) : nlohmann::json();
  j["best_so_far"] = values;
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return j;
}

// A finished run's file, when it is for these settings.
std::optional<nlohmann::json> finished(const Task& task, const AppendixEOptions& o) {
  if (!fs::exists(task.file)) return std::nullopt;
  const nlohmann::json j = core::read_json_file(task.file.string(), "appendix E run");
  if (j.value("seed", std::uint64_t{0}) != task.seed ||
      j.value("evaluations", 0LL) != o.evaluations)
    throw core::InputError(fmt::format(
        "{} is from an experiment with other settings: use another --out", task.file.string()));
  return j;
}

}  // namespace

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

  const hexapod::MujocoHexapod mujoco(hexapod::paper_hexapod());
  const HexapodSelfModel model(mujoco);
  std::mutex print;
  tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t m) {
    const Task& task = tasks[missing[m]];
    const ordered_json j = run_task(task, o, checkpoints, model);
    write_atomically(task.file, j.dump(2) + "\n");
    results[missing[m]] = nlohmann::json::parse(j.dump());
    if (progress) {
      const std::lock_guard lock(print);
      fmt::print(progress, "  {} run {}: best {} after {} evaluations ({:.0f} s)\n",
                 kAlgorithms[task.algorithm], task.run,
                 j["best_so_far"][std::to_string(o.evaluations)].dump(), o.evaluations,
                 j["seconds"].get<double>());
      std::fflush(progress);
    }
  });

  std::string csv = "algorithm,evaluations,runs,median,q1,q3,min,max,paper_median\n";
  std::string table = fmt::format(
      "# Appendix E: best-so-far forward displacement on the self-model (m)\n\n"
      "{} runs per algorithm, {} evaluations each, seed {}; medians over runs (lost trials count "
      "as nothing measured).\n\n"
      "| algorithm | evaluations | median | q1 | q3 | paper median |\n|---|---|---|---|---|---|\n",
      o.runs, o.evaluations, o.seed);
  for (std::size_t a = 0; a < kAlgorithms.size(); ++a)
    for (long long k : checkpoints) {
      std::vector<double> values;
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        if (tasks[i].algorithm != a) continue;
        const nlohmann::json& v = (*results[i])["best_so_far"][std::to_string(k)];
        if (v.is_number()) values.push_back(v.get<double>());
      }
      const std::optional<double> paper = paper_median(kAlgorithms[a], k);
      const std::string paper_text = paper ? fmt::format("{:.2f}", *paper) : "";
      if (values.empty()) continue;
      const double median = stats::quantile(values, 0.5), q1 = stats::quantile(values, 0.25),
                   q3 = stats::quantile(values, 0.75);
      const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
      csv += fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{}\n", kAlgorithms[a], k,
                         values.size(), median, q1, q3, *lo, *hi, paper_text);
      table += fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.2f} | {} |\n", kAlgorithms[a], k,
                           median, q1, q3, paper ? paper_text : "-");
    }
  write_atomically(dir / "appendix-e.csv", csv);
  write_atomically(dir / "appendix-e.md", table);
  if (progress) {
    fmt::print(progress, "\n{}\nwrote {} and {}\n", table, (dir / "appendix-e.csv").string(),
               (dir / "appendix-e.md").string());
    std::fflush(progress);
  }
}

}  // namespace tres::app
