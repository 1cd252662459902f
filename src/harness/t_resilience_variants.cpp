#include "harness/t_resilience_variants.hpp"

#include "core/number_fields.hpp"

namespace tres::harness {
using nlohmann::json;
using nlohmann::ordered_json;

namespace {
using resilience::InferenceParams;
constexpr core::NumberField<InferenceParams> kInferenceFields[] = {
    {"gap_sd", &InferenceParams::gap_sd},
    {"lost_if_predicted_lost", &InferenceParams::lost_if_predicted_lost},
    {"lost_if_predicted_tracked", &InferenceParams::lost_if_predicted_tracked},
    {"current_prior", &InferenceParams::current_prior},
    {"move_posterior", &InferenceParams::move_posterior}};

resilience::Variant ladder(bool chosen, bool lost, bool stop) {
  resilience::Variant v;
  v.chosen_transfers = chosen;
  v.learn_lost_trials = lost;
  if (stop) v.stop_fraction = 0.9;  // IT&E's alpha (Cully et al. 2015)
  return v;
}

// Beyond t-resilience-lost: a loss model, a self-model update, or both.
resilience::Variant blind_spots(bool loss_model, bool update) {
  resilience::Variant v = ladder(true, true, false);
  v.loss_model = loss_model;
  if (update) v.self_model_update = self_model_update_params();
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
       ladder(true, true, true)},
      {"t-resilience-loss", "T-Resilience, GP, chosen transfers, lost trials learned, loss model",
       blind_spots(true, false)},
      {"t-resilience-update",
       "T-Resilience, GP, chosen transfers, lost trials learned, self-model update",
       blind_spots(false, true)},
      {"t-resilience-loss-update",
       "T-Resilience, GP, chosen transfers, lost trials learned, loss model, self-model update",
       blind_spots(true, true)}};
  return variants;
}

const NamedVariant* find_t_resilience_variant(const std::string& algorithm) {
  for (const NamedVariant& v : t_resilience_variants())
    if (algorithm == v.name) return &v;
  return nullptr;
}

resilience::InferenceParams self_model_update_params() {
  return {};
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
  // Written only when set, so that the earlier variants' config.json stays as it was.
  if (v.loss_model) j["variant"]["loss_model"] = true;
  if (const auto& u = v.self_model_update) {
    ordered_json update = core::numbers_json(*u, kInferenceFields);
    update["max_moves"] = u->max_moves;
    j["variant"]["self_model_update"] = update;
  }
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
  v.loss_model = r.find<bool>("variant.loss_model").value_or(false);
  if (r.find<json>("variant.self_model_update")) {
    const std::string object = "variant.self_model_update.";
    resilience::InferenceParams u = core::read_numbers(r, object, kInferenceFields);
    u.max_moves = r.get<std::size_t>(object + "max_moves");
    v.self_model_update = u;
  }
  resilience::validate(v);
}

}  // namespace tres::harness
