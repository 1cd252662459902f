#include "resilience/variants.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::resilience {

void validate(const Variant& v) {
  if (!(std::isfinite(v.kappa) && v.kappa >= 0))
    throw core::InputError(
        fmt::format("T-Resilience variant: kappa is {}; it must be >= 0", v.kappa));
  if (v.stop_fraction && !(*v.stop_fraction > 0 && *v.stop_fraction <= 1))
    throw core::InputError(fmt::format(
        "T-Resilience variant: the stop fraction is {}; it must be in (0, 1]", *v.stop_fraction));
  if (v.loss_model && !v.chosen_transfers)
    throw core::InputError(
        "T-Resilience variant: a loss model weights chosen transfers; it needs chosen transfers");
  if (v.model_trusted_while_blind && !v.self_model_update)
    throw core::InputError(
        "T-Resilience variant: trusting the model while blind trusts the damage inferred; it "
        "needs the self-model update");
  if (v.self_model_update) validate(*v.self_model_update);
}

}  // namespace tres::resilience
