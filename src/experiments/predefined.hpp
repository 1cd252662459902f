#pragma once
// The predefined controllers of section 4.5: before any damage, controllers are learned for
// the robot without its two middle legs with the transferability approach (Koos et al. 2012):
// T-Resilience's optimizer where the self-model is the *accurate* model of that robot (MuJoCo,
// legs 1 and 4 removed) and the trials run on the simulated robot without them (ODE). Each
// learning run keeps its best measured controller; `tres adapt --algorithm predefined` then
// tries them all on the damaged robot (case G: the middle legs blocked).
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace tres::experiments {

inline constexpr const char* kPredefinedLearnedOn = "lose:1+lose:4";  // the two middle legs

// The most controllers `tres predefined learn --count` learns: each is a T-Resilience run.
inline constexpr long long kMaxPredefinedCount = 1000;

struct PredefinedLearnOptions {
  std::string preset = "paper";  // tres adapt's T-Resilience presets
  std::optional<long long> population, generations, transfer_every;
  std::uint64_t seed = 1;  // run i (1..count) has seed derive_seed(seed, i)
  long long count = 10;    // the paper's 10 replicates
  std::string learned_on = kPredefinedLearnedOn;
};

// Learns the controllers (deterministic given the options, whatever the thread count) and
// returns the file's content: format, learned_on, preset, params, seed, count, tres_version,
// and controllers [{run, seed, controller, measured_displacement, true_displacement}]
// (true_displacement: ground truth on the robot it was learned on, as the paper's Fig. 11
// right box). core::InputError for bad options.
nlohmann::ordered_json learn_predefined(const PredefinedLearnOptions& options, std::FILE* progress);

}  // namespace tres::experiments
