#include "harness/t_resilience_variants.hpp"

namespace tres::harness {
using nlohmann::ordered_json;

namespace {
resilience::Variant ladder(bool chosen, bool lost, bool stop) {
  resilience::Variant v;
  v.chosen_transfers = chosen;
  v.learn_lost_trials = lost;
  if (stop) v.stop_fraction = 0.9;  // IT&E's alpha (Cully et al. 2015)
  return v;
}
}  // namespace

const std::vector<NamedVariant>& t_resilience_variants() {
  static const std::vector<NamedVariant> variants = {
      {"t-resilience-gp", "T-Resilience, GP transferability", ladder(false, false, false)},
      {"t-resilience-chosen", "T-Resilience, GP, chosen transfers", ladder(true, false, false)},
      {"t-resilience-lost", "T-Resilience, GP, chosen transfers, lost trials learned",
       ladder(true, true, false)},
      {"t-resilience-stop",
       "T-Resilience, GP, chosen transfers, lost trials learned, early stopping",
       ladder(true, true, true)}};
  return variants;
}

const NamedVariant* find_t_resilience_variant(const std::string& algorithm) {
  for (const NamedVariant& v : t_resilience_variants())
    if (algorithm == v.name) return &v;
  return nullptr;
}

regression::GpParams transferability_gp() {
  regression::GpParams p;
  p.noise_variance = 6.25e-4;
  return p;
}

ordered_json variant_config_json(const resilience::Variant& v, const regression::GpParams& gp) {
  ordered_json j;
  j["regression"] = {{"type", "gaussian-process"},
                     {"kernel", "matern-5/2"},
                     {"length_scale_factors", gp.length_scale_factors},
                     {"min_signal_variance", gp.min_signal_variance},
                     {"noise_variance", gp.noise_variance}};
  j["variant"] = {
      {"chosen_transfers", v.chosen_transfers},
      {"kappa", v.kappa},
      {"learn_lost_trials", v.learn_lost_trials},
      {"stop_fraction", v.stop_fraction ? ordered_json(*v.stop_fraction) : ordered_json(nullptr)}};
  return j;
}

void read_variant_config(const core::FieldReader& r, resilience::Variant& v,
                         regression::GpParams& gp) {
  gp = transferability_gp();
  gp.length_scale_factors = r.get<std::vector<double>>("regression.length_scale_factors");
  gp.min_signal_variance = r.get<double>("regression.min_signal_variance");
  gp.noise_variance = r.get<double>("regression.noise_variance");
  regression::validate(gp);
  v.chosen_transfers = r.get<bool>("variant.chosen_transfers");
  v.kappa = r.get<double>("variant.kappa");
  v.learn_lost_trials = r.get<bool>("variant.learn_lost_trials");
  v.stop_fraction = r.find<double>("variant.stop_fraction");
  resilience::validate(v);
}

}  // namespace tres::harness
