#include "app/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>

#include <fmt/format.h>
#include <tbb/parallel_for_each.h>

#include "app/adapt.hpp"
#include "app/run_directory.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"

namespace tres::app {
namespace fs = std::filesystem;
using nlohmann::ordered_json;

// The paper's design (sections 4.4-4.5): every algorithm on cases A-D, T-Resilience and local
// search on E-F, T-Resilience and predefined controllers on G, the reference gait everywhere.
// The order is part of how seeds are derived: append, never reorder.
const std::vector<CampaignAlgorithm> kCampaignAlgorithms = {
    {"t-resilience", false, "ABCDEFG"}, {"local-search", true, "ABCDEF"},
    {"policy-gradient", true, "ABCD"},  {"self-modeling", true, "ABCD"},
    {"reference", false, "ABCDEFG"},    {"predefined", false, "G"},
};

const std::vector<CampaignOverride> kCampaignOverrides = {
    {"--population", "t-resilience", &AdaptOptions::population, "population size"},
    {"--generations", "t-resilience", &AdaptOptions::generations, "generations"},
    {"--transfer-every", "t-resilience", &AdaptOptions::transfer_every,
     "a robot trial every this many generations"},
    {"--trials", "local-search", &AdaptOptions::trials, "robot trials in all, both variants"},
    {"--iterations", "policy-gradient", &AdaptOptions::iterations, "iterations, both variants"},
    {"--perturbations", "policy-gradient", &AdaptOptions::perturbations,
     "perturbations per iteration"},
};

bool has_budget_variants(const std::string& algorithm) {
  for (const CampaignAlgorithm& a : kCampaignAlgorithms)
    if (algorithm == a.name) return a.has_budget_variants;
  return false;
}

namespace {

constexpr const char* kCampaignFile = "campaign.json";
constexpr const char* kBudgets[] = {"tests", "time"};
constexpr const char* kAllCases = "ABCDEFG";

std::vector<char> parse_cases(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return core::InputError(fmt::format(
        "--cases '{}': {}; write a range (A-G), a list (B,C,F) or one case (D)", text, why));
  };
  auto valid = [](char c) { return c >= 'A' && c <= 'G'; };
  std::vector<char> cases;
  if (text.size() == 3 && text[1] == '-') {
    if (!valid(text[0]) || !valid(text[2]) || text[0] > text[2])
      throw bad("not a range of cases A..G");
    for (char c = text[0]; c <= text[2]; ++c) cases.push_back(c);
    return cases;
  }
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    if (item.size() != 1 || !valid(item[0]))
      throw bad(fmt::format("'{}' is not a case A..G", item));
    if (std::find(cases.begin(), cases.end(), item[0]) != cases.end())
      throw bad(fmt::format("case {} is given twice", item));
    cases.push_back(item[0]);
    start = comma + 1;
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

std::vector<std::size_t> parse_algorithms(const std::string& text) {
  std::vector<std::size_t> chosen;
  if (text == "all") {
    for (std::size_t a = 0; a < kCampaignAlgorithms.size(); ++a) chosen.push_back(a);
    return chosen;
  }
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string name = text.substr(start, comma - start);
    const auto found = std::find_if(kCampaignAlgorithms.begin(), kCampaignAlgorithms.end(),
                                    [&](const CampaignAlgorithm& a) { return name == a.name; });
    if (found == kCampaignAlgorithms.end()) {
      std::vector<std::string> names;
      for (const CampaignAlgorithm& a : kCampaignAlgorithms) names.push_back(a.name);
      throw core::InputError(fmt::format("--algorithms: '{}' is not an algorithm: use all, or {}",
                                         name, fmt::join(names, ", ")));
    }
    chosen.push_back(static_cast<std::size_t>(found - kCampaignAlgorithms.begin()));
    start = comma + 1;
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

// One stream per (case, algorithm, variant, replicate) under the campaign's seed.
std::uint64_t run_seed(std::uint64_t campaign_seed, char case_letter, std::size_t algorithm,
                       std::size_t variant, int replicate) {
  std::uint64_t seed = core::derive_seed(campaign_seed, static_cast<std::uint64_t>(case_letter));
  seed = core::derive_seed(seed, algorithm);
  seed = core::derive_seed(seed, variant);
  return core::derive_seed(seed, static_cast<std::uint64_t>(replicate));
}

}  // namespace

std::vector<CampaignRun> plan_campaign(const CampaignOptions& o) {
  if (o.replicates < 1)
    throw core::InputError(fmt::format("--replicates must be at least 1 (got {})", o.replicates));
  if (o.preset != "paper" && o.preset != "quick")
    throw core::InputError(
        fmt::format("--preset '{}' is not a preset: use one of {}", o.preset, kPresetNames));
  const std::vector<char> cases = parse_cases(o.cases);
  const std::vector<std::size_t> algorithms = parse_algorithms(o.algorithms);
  std::vector<CampaignRun> runs;
  for (char c : cases)
    for (std::size_t a : algorithms) {
      const CampaignAlgorithm& algorithm = kCampaignAlgorithms[a];
      if (std::string_view(algorithm.cases).find(c) == std::string_view::npos) continue;
      const std::size_t variants = algorithm.has_budget_variants ? 2 : 1;
      for (std::size_t v = 0; v < variants; ++v)
        for (int r = 1; r <= o.replicates; ++r) {
          CampaignRun run{c, algorithm.name, std::nullopt, r, run_seed(o.seed, c, a, v, r), ""};
          if (algorithm.has_budget_variants) run.budget = kBudgets[v];
          run.name = run.budget ? fmt::format("{}-{}-{}-r{}", c, run.algorithm, *run.budget, r)
                                : fmt::format("{}-{}-r{}", c, run.algorithm, r);
          runs.push_back(std::move(run));
        }
    }
  if (runs.empty())
    throw core::InputError(fmt::format(
        "--cases {} with --algorithms {}: the paper ran none of these algorithms on these cases",
        o.cases, o.algorithms));
  return runs;
}

ordered_json campaign_json(const CampaignOptions& o, const std::vector<CampaignRun>& runs) {
  ordered_json j;
  j["format"] = 1;
  j["seed"] = o.seed;
  j["preset"] = o.preset;
  j["cases"] = o.cases;
  j["algorithms"] = o.algorithms;
  j["replicates"] = o.replicates;
  ordered_json overrides = ordered_json::object();
  for (const CampaignOverride& knob : kCampaignOverrides)  // keyed by the flag without "--"
    if (const auto& value = o.overrides.*knob.field) overrides[knob.flag + 2] = *value;
  j["overrides"] = overrides;
  ordered_json list = ordered_json::array();
  for (const CampaignRun& r : runs)
    list.push_back({{"name", r.name},
                    {"case", std::string(1, r.case_letter)},
                    {"algorithm", r.algorithm},
                    {"budget", r.budget ? ordered_json(*r.budget) : ordered_json(nullptr)},
                    {"replicate", r.replicate},
                    {"seed", r.seed}});
  j["runs"] = list;
  return j;
}

namespace {

// Rank 0 writes the plan, or checks that DIR holds this very campaign; the others wait.
void prepare_directory(const fs::path& dir, const ordered_json& plan, const Cluster& cluster) {
  const fs::path file = dir / kCampaignFile;
  std::string refusal;
  if (cluster.is_root()) {
    std::error_code error;
    fs::create_directories(dir / "runs", error);
    if (!error) fs::create_directories(dir / "logs", error);
    if (error)
      refusal = fmt::format("--out '{}': cannot create it ({})", dir.string(), error.message());
    else if (!fs::exists(file))
      write_atomically(file, plan.dump(2) + "\n");
  }
  cluster.barrier();
  if (!refusal.empty()) throw core::InputError(refusal);
  const nlohmann::json written = core::read_json_file(file.string(), "campaign plan");
  if (written != nlohmann::json::parse(plan.dump()))
    throw core::InputError(fmt::format(
        "{} holds another campaign (other cases, algorithms, replicates, preset or seed): give a "
        "new --out, or repeat that campaign's own options to continue it",
        file.string()));
}

AdaptOptions adapt_options(const CampaignOptions& o, const CampaignRun& run, const fs::path& dir) {
  AdaptOptions a;
  if (fs::exists(dir / "config.json")) {
    a.resume = dir.string();
    return a;
  }
  a.damage = std::string(1, run.case_letter);
  a.seed = run.seed;
  // Only these two take a preset: it sizes their computing, never their robot budget.
  if (run.algorithm == "t-resilience" || run.algorithm == "self-modeling") a.preset = o.preset;
  a.algorithm = run.algorithm;
  a.budget = run.budget;
  for (const CampaignOverride& knob : kCampaignOverrides)
    if (run.algorithm == knob.algorithm) a.*knob.field = o.overrides.*knob.field;
  a.out = dir.string();
  return a;
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

// Finished runs' wall times, per algorithm, for the ETA of the rest.
class Progress {
 public:
  Progress(std::FILE* out, const Cluster& cluster, std::vector<const CampaignRun*> mine)
      : out_(out), cluster_(cluster), pending_(std::move(mine)), start_(now()) {}

  void report(const CampaignRun& run, const std::string& what, std::optional<double> seconds) {
    std::lock_guard lock(mutex_);
    pending_.erase(std::remove(pending_.begin(), pending_.end(), &run), pending_.end());
    if (seconds) {
      durations_[run.algorithm].push_back(*seconds);
      busy_ += *seconds;
    }
    ++done_;
    if (!out_) return;
    const std::string rank =
        cluster_.size() > 1 ? fmt::format("rank {}/{} ", cluster_.rank(), cluster_.size()) : "";
    fmt::print(out_, "{}[{}/{}] {:<28} {}  ({} elapsed{})\n", rank, done_, done_ + pending_.size(),
               run.name, what, clock_text(now() - start_), eta_text());
    std::fflush(out_);
  }

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  // Remaining work at the observed per-algorithm durations, divided by how many runs have
  // been overlapping on average.
  std::string eta_text() const {
    if (busy_ <= 0 || pending_.empty()) return "";
    double all = 0;
    std::size_t count = 0;
    for (const auto& [name, list] : durations_)
      for (double d : list) all += d, ++count;
    double remaining = 0;
    for (const CampaignRun* run : pending_) {
      const auto found = durations_.find(run->algorithm);
      remaining += found == durations_.end()
                       ? all / count
                       : std::accumulate(found->second.begin(), found->second.end(), 0.0) /
                             found->second.size();
    }
    const double overlap = std::max(1.0, busy_ / (now() - start_));
    return fmt::format(", ETA {}", clock_text(remaining / overlap));
  }

  std::FILE* out_;
  const Cluster& cluster_;
  std::vector<const CampaignRun*> pending_;
  std::map<std::string, std::vector<double>> durations_;
  double start_, busy_ = 0;
  std::size_t done_ = 0;
  std::mutex mutex_;
};

std::string result_text(const nlohmann::json& r) {
  auto metres = [&](const char* key) {
    return r.contains(key) && r[key].is_number() ? fmt::format("{:+.3f} m", r[key].get<double>())
                                                 : std::string("none");
  };
  return fmt::format("done: {} (reference gait {}), {} trials", metres("true_displacement"),
                     metres("reference_true_displacement"), r.value("trials", 0));
}

}  // namespace

CampaignOutcome run_campaign(const CampaignOptions& o, const Cluster& cluster,
                             std::FILE* progress) {
  if (o.out.empty()) throw core::InputError("--out DIR is required: where the campaign is kept");
  const std::vector<CampaignRun> runs = plan_campaign(o);
  const fs::path dir = o.out;
  prepare_directory(dir, campaign_json(o, runs), cluster);

  std::vector<const CampaignRun*> mine;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (static_cast<int>(i % cluster.size()) == cluster.rank()) mine.push_back(&runs[i]);
  if (progress && cluster.is_root())
    fmt::print(progress,
               "tres campaign: {} runs ({} cases, algorithms {}, {} replicates) in {}{}\n",
               runs.size(), o.cases, o.algorithms, o.replicates, dir.string(),
               cluster.size() > 1 ? fmt::format(", over {} MPI ranks", cluster.size()) : "");

  Progress shown(progress, cluster, mine);
  CampaignOutcome outcome;
  std::mutex counting;
  auto count = [&](std::size_t CampaignOutcome::*field) {
    std::lock_guard lock(counting);
    ++(outcome.*field);
  };
  // Runs side by side: each is parallel inside too, and oneTBB shares the cores among them.
  tbb::parallel_for_each(mine.begin(), mine.end(), [&](const CampaignRun* run) {
    const fs::path run_dir = dir / "runs" / run->name;
    if (fs::exists(run_dir / "result.json")) {
      count(&CampaignOutcome::skipped);
      shown.report(*run, "already finished", std::nullopt);
      return;
    }
    const fs::path log_path = dir / "logs" / (run->name + ".log");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(std::fopen(log_path.c_str(), "a"),
                                                        std::fclose);
    const auto start = std::chrono::steady_clock::now();
    try {
      AdaptHooks hooks;
      hooks.progress = log.get();
      const AdaptOutcome r = run_adapt(adapt_options(o, *run, run_dir), hooks);
      count(&CampaignOutcome::finished);
      shown.report(*run, result_text(r.result),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    } catch (const std::exception& e) {
      if (log) fmt::print(log.get(), "tres: failed: {}\n", e.what());
      count(&CampaignOutcome::failed);
      shown.report(*run, fmt::format("FAILED: {} (log: {})", e.what(), log_path.string()),
                   std::nullopt);
    }
  });
  return outcome;
}

}  // namespace tres::app
