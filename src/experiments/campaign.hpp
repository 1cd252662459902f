#pragma once
// `tres campaign`: the paper's experiments (sections 4.4-5.4) as one resumable job. Every
// (case, algorithm, variant, replicate) is its own `tres adapt` run directory under
// DIR/runs/; DIR/campaign.json fixes the plan. Runs are spread over MPI ranks (when started by
// mpirun) and, inside a rank, run side by side on oneTBB's threads. A run's result depends
// only on its seed, so the campaign's results do not depend on ranks or threads.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/cluster.hpp"
#include "harness/adapt.hpp"
#include "platforms/platforms.hpp"

namespace tres::experiments {

// The most replicates a campaign may ask: 1000 runs of each (case, algorithm, variant) is far
// beyond a significant comparison, and each run is a directory of its own.
inline constexpr int kMaxReplicates = 1000;

struct CampaignOptions {
  std::string platform = platforms::kDefaultPlatform;
  // The platform's named cases: a range ("A-G"), a list ("B,C,F") or one ("D"); none: all.
  std::optional<std::string> cases;
  // "all" (the paper's algorithms, harness::CampaignIdentity::paper) or names from
  // campaign_algorithms(), comma-separated
  std::string algorithms = "all";
  int replicates = 5;  // 1..kMaxReplicates
  std::string out;
  std::string preset = "paper";
  std::uint64_t seed = 1;
  long long threads = 0;  // oneTBB worker cap per rank; 0: all cores
  // Sizes smaller than any preset or budget, for smoke tests: algorithm options declared with
  // `campaign` (harness::AlgorithmOption), each given to the runs of the algorithms that own it.
  harness::AdaptOptions overrides;
};

// One run of the campaign.
struct CampaignRun {
  std::string case_name;  // one of the platform's named cases
  std::string algorithm;
  std::optional<std::string> budget;  // "tests" | "time" for the algorithms that have both
  int replicate = 1;
  std::uint64_t seed = 0;
  std::string name;  // directory under DIR/runs/, e.g. "C-local-search-time-r2"
};

// The algorithms a campaign runs: the registry's (harness::algorithms()), each at its seed
// stream (harness::CampaignIdentity), the order runs are planned in. A case's
// platform::NamedCase::campaign_algorithms says which of the paper's run on it; an algorithm
// with budget variants (harness::has_budget_variants) runs once per variant, "tests" and
// "time".
const std::vector<std::string>& campaign_algorithms();

// The campaign's runs, in a fixed order; throws core::InputError for bad options.
std::vector<CampaignRun> plan_campaign(const CampaignOptions& options);
nlohmann::ordered_json campaign_json(const CampaignOptions& options,
                                     const std::vector<CampaignRun>& runs);

struct CampaignOutcome {
  std::size_t finished = 0, skipped = 0, failed = 0;  // this rank's runs
};

// Runs this rank's share of the campaign (new, or resumed where it stopped). Run output goes
// to DIR/logs/NAME.log; `progress` gets one line per run and the overall ETA. Refuses a DIR
// holding another campaign (a different campaign.json) with core::InputError.
CampaignOutcome run_campaign(const CampaignOptions& options, const Cluster& cluster,
                             std::FILE* progress = stdout);

}  // namespace tres::experiments
