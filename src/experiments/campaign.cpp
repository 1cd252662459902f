#include "experiments/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for_each.h>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"
#include "harness/adapt.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/progress.hpp"
#include "harness/run_directory.hpp"

namespace tres::experiments {
namespace fs = std::filesystem;
using harness::clock_text;
using harness::write_atomically;
using nlohmann::ordered_json;

const std::vector<std::string>& campaign_algorithms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> by_stream(harness::algorithms().size());
    for (const harness::Algorithm& a : harness::algorithms()) {
      const std::size_t stream = a.campaign.seed_stream;
      if (stream >= by_stream.size() || !by_stream[stream].empty())
        throw std::logic_error(fmt::format(
            "the campaign seed stream {} of {} is taken or leaves a gap: streams are 0 to {}, "
            "one per algorithm",
            stream, a.name, by_stream.size() - 1));
      by_stream[stream] = a.name;
    }
    return by_stream;
  }();
  return names;
}

namespace {

constexpr const char* kCampaignFile = "campaign.json";
constexpr const char* kBudgets[] = {"tests", "time"};

// The cases as given, or the platform's whole range when not given ("A-G" for the hexapod).
std::string cases_text(const CampaignOptions& o) {
  if (o.cases) return *o.cases;
  const std::vector<platform::NamedCase> named = platforms::choose(o.platform)->named_cases();
  return named.size() == 1 ? named.front().name
                           : fmt::format("{}-{}", named.front().name, named.back().name);
}

// One case, a list (B,C,F) or a range (A-G) in the platform's order; the cases come back in
// the platform's order.
std::vector<std::size_t> parse_cases(const std::string& text,
                                     const std::vector<std::string>& names) {
  auto index = [&](const std::string& name) -> std::optional<std::size_t> {
    const auto found = std::find(names.begin(), names.end(), name);
    if (found == names.end()) return std::nullopt;
    return static_cast<std::size_t>(found - names.begin());
  };
  auto bad = [&](const std::string& why) {
    return core::InputError(
        fmt::format("--cases '{}': {}; write a range ({}-{}), a list or one case of: {}", text, why,
                    names.front(), names.back(), fmt::join(names, ", ")));
  };
  std::vector<std::size_t> cases;
  if (!index(text) && text.find(',') == std::string::npos && text.find('-') != std::string::npos) {
    // Names may hold dashes themselves (lost-leg-blocked-hip): the range is at the dash that
    // has a case on either side.
    std::optional<std::pair<std::size_t, std::size_t>> range;
    for (std::size_t dash = text.find('-'); dash != std::string::npos && !range;
         dash = text.find('-', dash + 1)) {
      const auto first = index(text.substr(0, dash)), last = index(text.substr(dash + 1));
      if (first && last && *first <= *last) range = {*first, *last};
    }
    if (!range) throw bad("not a range of cases");
    for (std::size_t c = range->first; c <= range->second; ++c) cases.push_back(c);
  } else {
    for (std::size_t start = 0; start <= text.size();) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      const std::string item = text.substr(start, comma - start);
      const auto c = index(item);
      if (!c) throw bad(fmt::format("'{}' is not a case", item));
      if (std::find(cases.begin(), cases.end(), *c) != cases.end())
        throw bad(fmt::format("case {} is given twice", item));
      cases.push_back(*c);
      start = comma + 1;
    }
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

std::vector<std::size_t> parse_algorithms(const std::string& text) {
  const std::vector<std::string>& known = campaign_algorithms();
  std::vector<std::size_t> chosen;
  if (text == "all") {
    for (std::size_t a = 0; a < known.size(); ++a)
      if (harness::is_paper_algorithm(known[a])) chosen.push_back(a);
    return chosen;
  }
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string name = text.substr(start, comma - start);
    const auto found = std::find(known.begin(), known.end(), name);
    if (found == known.end())
      throw core::InputError(fmt::format("--algorithms: '{}' is not an algorithm: use all, or {}",
                                         name, fmt::join(known, ", ")));
    chosen.push_back(static_cast<std::size_t>(found - known.begin()));
    start = comma + 1;
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

// A case's stream: a one-letter name's character code (the paper's cases A-G), else the
// name's FNV-1a hash.
std::uint64_t case_stream(const std::string& name) {
  if (name.size() == 1) return static_cast<std::uint64_t>(name[0]);
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : name) hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return hash;
}

// One stream per (case, algorithm, variant, replicate) under the campaign's seed.
std::uint64_t run_seed(std::uint64_t campaign_seed, const std::string& case_name,
                       std::size_t algorithm, std::size_t variant, int replicate) {
  std::uint64_t seed = core::derive_seed(campaign_seed, case_stream(case_name));
  seed = core::derive_seed(seed, algorithm);
  seed = core::derive_seed(seed, variant);
  return core::derive_seed(seed, static_cast<std::uint64_t>(replicate));
}

}  // namespace

// A new run's options, but for its directory.
harness::AdaptOptions new_run_options(const CampaignOptions& o, const CampaignRun& run) {
  harness::AdaptOptions a;
  a.platform = o.platform;
  a.damage = run.case_name;
  a.seed = run.seed;
  a.algorithm = run.algorithm;
  a.budget = run.budget;
  // The preset and the overrides go to the algorithms that own them (a preset sizes their
  // computing, never their robot budget).
  for (const harness::AlgorithmOption& option : harness::find_algorithm(run.algorithm).options)
    if (std::string(option.flag) == "--preset")
      a.set(option.flag, o.preset);
    else if (const auto given = o.overrides.algorithm_options.find(option.flag);
             given != o.overrides.algorithm_options.end())
      a.set(option.flag, given->second);
  return a;
}

// A bad override is refused before any run starts (rather than failing every run of it):
// each run's options must pass its algorithm's checks.
void check_overrides(const CampaignOptions& o, const std::vector<CampaignRun>& runs) {
  std::set<std::string> checked;
  for (const CampaignRun& run : runs)
    if (checked.insert(run.algorithm).second)
      harness::check_algorithm_options(new_run_options(o, run), run.algorithm);
}

// Whether the case's design runs algorithm `a` (every algorithm when it names none). The
// paper's design does not know the algorithms after it: they run on every case they are named
// for.
bool runs_on(const platform::NamedCase& c, const std::string& algorithm) {
  return !harness::is_paper_algorithm(algorithm) || c.campaign_algorithms.empty() ||
         std::find(c.campaign_algorithms.begin(), c.campaign_algorithms.end(), algorithm) !=
             c.campaign_algorithms.end();
}

std::vector<CampaignRun> plan_campaign(const CampaignOptions& o) {
  if (o.replicates < 1 || o.replicates > kMaxReplicates)
    throw core::InputError(fmt::format("--replicates must be at least 1 and at most {} (got {})",
                                       kMaxReplicates, o.replicates));
  harness::check_preset(o.preset);
  const std::vector<platform::NamedCase> named = platforms::choose(o.platform)->named_cases();
  if (named.empty())
    throw core::InputError(fmt::format(
        "the {} platform names no damage cases: a campaign runs on named cases", o.platform));
  std::vector<std::string> names;
  for (const platform::NamedCase& c : named) names.push_back(c.name);
  const std::vector<std::size_t> cases = parse_cases(cases_text(o), names);
  const std::vector<std::size_t> algorithms = parse_algorithms(o.algorithms);
  std::vector<CampaignRun> runs;
  for (std::size_t c : cases)
    for (std::size_t a : algorithms) {
      const std::string& algorithm = campaign_algorithms()[a];
      if (!runs_on(named[c], algorithm)) continue;
      const bool variants = harness::has_budget_variants(algorithm);
      for (std::size_t v = 0; v < (variants ? 2 : 1); ++v)
        for (int r = 1; r <= o.replicates; ++r) {
          CampaignRun run{names[c], algorithm, std::nullopt, r, run_seed(o.seed, names[c], a, v, r),
                          ""};
          if (variants) run.budget = kBudgets[v];
          run.name = run.budget
                         ? fmt::format("{}-{}-{}-r{}", run.case_name, algorithm, *run.budget, r)
                         : fmt::format("{}-{}-r{}", run.case_name, algorithm, r);
          runs.push_back(std::move(run));
        }
    }
  if (runs.empty())
    throw core::InputError(fmt::format(
        "--cases {} with --algorithms {}: the campaign's design runs none of these algorithms on "
        "these cases",
        cases_text(o), o.algorithms));
  check_overrides(o, runs);
  return runs;
}

ordered_json campaign_json(const CampaignOptions& o, const std::vector<CampaignRun>& runs) {
  ordered_json j;
  j["format"] = 1;
  j["platform"] = o.platform;
  j["seed"] = o.seed;
  j["preset"] = o.preset;
  j["cases"] = cases_text(o);
  j["algorithms"] = o.algorithms;
  j["replicates"] = o.replicates;
  ordered_json overrides = ordered_json::object();  // keyed by the flag without "--"
  for (const auto& [flag, value] : o.overrides.algorithm_options)
    overrides[flag.substr(2)] = std::visit([](const auto& v) { return ordered_json(v); }, value);
  j["overrides"] = overrides;
  ordered_json list = ordered_json::array();
  for (const CampaignRun& r : runs)
    list.push_back({{"name", r.name},
                    {"case", r.case_name},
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
    if (!core::path_exists(file) && core::path_exists(dir) && !harness::empty_directory(dir)) {
      refusal = fmt::format(
          "--out '{}' is not empty and holds no campaign ({} is missing): give a new or empty "
          "directory, or the directory of the campaign to continue",
          dir.string(), kCampaignFile);
    } else {
      fs::create_directories(dir / "runs", error);
      if (!error) fs::create_directories(dir / "logs", error);
      if (error)
        refusal = fmt::format("--out '{}': cannot create it ({})", dir.string(), error.message());
      else if (!core::path_exists(file))
        write_atomically(file, plan.dump(2) + "\n");
    }
  }
  cluster.barrier();
  if (!refusal.empty()) throw core::InputError(refusal);
  nlohmann::json written = core::read_json_file(file.string(), "campaign plan");
  // Plans written before platforms name none: they are the hexapod's.
  if (written.is_object() && !written.contains("platform"))
    written["platform"] = platforms::kDefaultPlatform;
  if (written != nlohmann::json::parse(plan.dump()))
    throw core::InputError(fmt::format(
        "{} holds another campaign (other cases, algorithms, replicates, preset or seed): give a "
        "new --out, or repeat that campaign's own options to continue it",
        file.string()));
}

// The run's options in DIR/runs/NAME: continue it when it was started, else start it.
harness::AdaptOptions adapt_options(const CampaignOptions& o, const CampaignRun& run,
                                    const fs::path& dir) {
  harness::AdaptOptions a;
  if (core::path_exists(dir / harness::kConfigFile)) {
    a.resume = dir.string();
    return a;
  }
  a = new_run_options(o, run);
  a.out = dir.string();
  return a;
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

std::string result_text(const harness::RunResult& r) {
  return fmt::format("done: {} (reference gait {}), {} trials",
                     harness::metres(r.true_displacement),
                     harness::metres(r.reference_true_displacement), r.trials);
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
               runs.size(), cases_text(o), o.algorithms, o.replicates, dir.string(),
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
    if (core::path_exists(run_dir / harness::kResultFile)) {
      count(&CampaignOutcome::skipped);
      shown.report(*run, "already finished", std::nullopt);
      return;
    }
    const fs::path log_path = dir / "logs" / (run->name + ".log");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(std::fopen(log_path.c_str(), "a"),
                                                        std::fclose);
    const auto start = std::chrono::steady_clock::now();
    try {
      harness::AdaptHooks hooks;
      hooks.progress = log.get();
      const harness::AdaptOutcome r = harness::run_adapt(adapt_options(o, *run, run_dir), hooks);
      count(&CampaignOutcome::finished);
      shown.report(*run, result_text(harness::read_result(run_dir)),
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

}  // namespace tres::experiments
