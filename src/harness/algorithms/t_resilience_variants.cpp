// The named variants of T-Resilience that `tres adapt --algorithm` offers beside the paper's
// (resilience/variants.hpp), each adding one change to the one before: a ladder, so that a
// comparison says what each change buys. They are algorithm names rather than options of
// t-resilience because campaigns and the report compare runs by algorithm name, and a name
// alone then fixes what ran.
#include <vector>

#include "harness/algorithms/t_resilience.hpp"

namespace tres::harness {

std::vector<Algorithm> t_resilience_variant_entries() {
  const resilience::Variant gp;  // the paper's algorithm but for its GP transferability
  resilience::Variant chosen = gp;
  chosen.chosen_transfers = true;
  resilience::Variant lost = chosen;
  lost.learn_lost_trials = true;
  resilience::Variant stop = lost;
  stop.stop_fraction = 0.9;  // IT&E's alpha (Cully et al. 2015)
  // Beyond t-resilience-lost: a loss model, a self-model update, or both.
  resilience::Variant loss = lost;
  loss.loss_model = true;
  resilience::Variant update = lost;
  update.self_model_update = self_model_update_params();
  update.model_trusted_while_blind = true;
  resilience::Variant loss_update = loss;
  loss_update.self_model_update = self_model_update_params();
  loss_update.model_trusted_while_blind = true;
  const TResilienceVariant ladder[] = {
      {.name = "t-resilience-gp",
       .title = "T-Resilience, GP transferability",
       .label = "T-Resilience + GP",
       .campaign = {.seed_stream = 7},
       .variant = gp},
      {.name = "t-resilience-chosen",
       .title = "T-Resilience, GP, chosen transfers",
       .label = "T-R + GP, chosen transfers",
       .campaign = {.seed_stream = 8},
       .variant = chosen},
      {.name = "t-resilience-lost",
       .title = "T-Resilience, GP, chosen transfers, lost trials learned",
       .label = "T-R + chosen + lost trials learned",
       .campaign = {.seed_stream = 9},
       .variant = lost},
      {.name = "t-resilience-stop",
       .title = "T-Resilience, GP, chosen transfers, lost trials learned, early stopping",
       .label = "T-R + chosen + lost + early stop",
       .campaign = {.seed_stream = 10},
       .variant = stop},
      {.name = "t-resilience-loss",
       .title = "T-Resilience, GP, chosen transfers, lost trials learned, loss model",
       .label = "T-R + lost + loss model",
       .campaign = {.seed_stream = 11},
       .variant = loss},
      {.name = "t-resilience-update",
       .title = "T-Resilience, GP, chosen transfers, lost trials learned, self-model update",
       .label = "T-R + lost + self-model update",
       .campaign = {.seed_stream = 12},
       .variant = update},
      {.name = "t-resilience-ite",
       .title = "T-Resilience, GP, chosen transfers, lost trials learned, self-model update, "
                "IT&E's first trials",
       .label = "IT&E, then T-R + lost + update",
       .campaign = {.seed_stream = 14},
       .variant = update,
       .ite_opening = true},
      {.name = "t-resilience-loss-update",
       .title =
           "T-Resilience, GP, chosen transfers, lost trials learned, loss model, self-model update",
       .label = "T-R + lost + loss model + update",
       .campaign = {.seed_stream = 13},
       .variant = loss_update}};
  std::vector<Algorithm> entries;
  for (const TResilienceVariant& v : ladder) entries.push_back(t_resilience_variant_entry(v));
  return entries;
}

}  // namespace tres::harness
