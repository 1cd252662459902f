#pragma once
// `tres adapt --algorithm t-resilience`: the paper's algorithm (src/resilience), and its family:
// named variants (t_resilience_variants.cpp) with the paper's options, presets, config fields
// and progress, a Gaussian-process transferability and switches of their own.
#include <optional>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "harness/adapt_algorithms.hpp"
#include "harness/algorithms/ite_search.hpp"
#include "regression/gaussian_process.hpp"
#include "regression/linear_nu_svr.hpp"
#include "resilience/damage_inference.hpp"
#include "resilience/t_resilience.hpp"
#include "resilience/variants.hpp"

namespace tres::harness {

// The one place T-Resilience's presets are defined: "paper" is the paper's set-up
// (resilience::Params{}), "quick" a run of about a minute on two cores with the same trial
// budget (25 + 1). Throws core::InputError for any other name.
resilience::Params preset_params(const std::string& preset);

// A variant's transferability: a Gaussian process, and the variant's switches.
struct GpTransferability {
  regression::GpParams gp;
  resilience::Variant variant;
};

struct TResilienceSettings {
  std::string preset = "paper";
  resilience::Params params;
  nlohmann::ordered_json self_model;  // the platform's self-model settings
  // The paper's linear nu-SVR, or a variant's Gaussian process.
  std::variant<regression::NuSvrParams, GpTransferability> transferability;
  std::optional<IteSearchSettings> opening;  // a variant's: IT&E chooses the first trials
};

// The settings of a run of the family (std::logic_error for another algorithm's run).
const TResilienceSettings& t_resilience_settings(const AdaptConfig& config);

// The transferability GP of every variant: Matern 5/2, length scale by marginal likelihood
// (regression/gaussian_process.hpp), noise variance 6.25e-4 m^2 (a standard deviation of
// 2.5 cm, about the simulated robot's on-board estimate noise on a 0.3 m gait), prior mean
// zero: until the robot says otherwise a behaviour is expected to transfer, as IT&E expects
// its map's performance (a prior at the mean of the learned discrepancies was tried: one
// trial then lowers every prediction alike, and the early stop fires at the first trial).
regression::GpParams transferability_gp();

// The self-model update's settings (resilience/damage_inference.hpp), measured on the undamaged
// robot with its own, right model (docs/algorithms.md, "The self-model updated").
resilience::InferenceParams self_model_update_params();

// The self-model update's settings as config.json records them (its
// "variant.self_model_update" object), validated: core::InputError naming a bad field.
resilience::InferenceParams read_self_model_update(const nlohmann::json& recorded);

// The damages the self-model update's candidates have, beyond the model in use's `items`: each
// of the platform's candidate items not already there that combines with them (a lost leg's
// joints do not), one at a time.
std::vector<std::vector<std::string>> candidate_damages(const platform::Platform& platform,
                                                        const std::vector<std::string>& items);

// A member of the family besides the paper's: its name and switches. Its entry has the
// paper's options; config.json records its GP and switches ("regression", "variant").
struct TResilienceVariant {
  const char* name;   // --algorithm
  const char* title;  // for the header line
  const char* label;  // the report's
  CampaignIdentity campaign;
  resilience::Variant variant;
  bool ite_opening = false;  // IT&E on the map of --map chooses the first trials
};
Algorithm t_resilience_variant_entry(const TResilienceVariant& variant);

}  // namespace tres::harness
