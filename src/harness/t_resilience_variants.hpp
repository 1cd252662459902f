#pragma once
// The named variants of T-Resilience that `tres adapt --algorithm` offers beside the paper's
// (resilience/variants.hpp), each adding one change to the one before: a ladder, so that a
// comparison says what each change buys. They are algorithm names rather than options of
// t-resilience because campaigns and the report compare runs by algorithm name, and a name
// alone then fixes what ran. Their transferability is a Gaussian process (its settings here).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/field_reader.hpp"
#include "regression/gaussian_process.hpp"
#include "resilience/variants.hpp"

namespace tres::harness {

struct AdaptConfig;

struct NamedVariant {
  const char* name;   // --algorithm
  const char* title;  // for the header line
  resilience::Variant variant;
};
const std::vector<NamedVariant>& t_resilience_variants();
// The variant an algorithm name stands for; nullptr for the paper's and any other name.
const NamedVariant* find_t_resilience_variant(const std::string& algorithm);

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

// config.json's "regression" and "variant" of a variant's run, and their reader
// (core::InputError naming the field).
nlohmann::ordered_json variant_config_json(const resilience::Variant& variant,
                                           const regression::GpParams& gp);
void read_variant_config(const core::FieldReader& reader, resilience::Variant& variant,
                         regression::GpParams& gp);

}  // namespace tres::harness
