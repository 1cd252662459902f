#include "harness/algorithms/compared.hpp"

#include <fmt/format.h>

#include "harness/progress.hpp"

namespace tres::harness {

void TrialPrinter::on_trial(const baselines::Trial& t) {
  if (t.new_best) best_ = t.measurement.performance;
  if (!out_) return;
  std::string text = fmt::format("trial {:>2}/{}", t.trial_id, planned_);
  if (per_iteration_ > 0)
    text += fmt::format("  iteration {}/{}", (t.trial_id - 1) / per_iteration_ + 1,
                        planned_ / per_iteration_);
  text += fmt::format("  {}", short_form(t.parameters, levels_));
  text += t.measurement.performance ? fmt::format("  estimate {:+.3f}", *t.measurement.performance)
                                    : fmt::format("  lost: {}", t.measurement.lost_reason);
  text += fmt::format("  best {}", best_ ? fmt::format("{:+.3f}", *best_) : std::string("-"));
  if (t.new_best) text += " (new)";
  if (t.trial_id <= journal_.opened_with()) text += "  (from journal)";
  fmt::print(out_, "{}\n", text);
  std::fflush(out_);
}

AlgorithmOutcome common_outcome(const baselines::Result& result) {
  AlgorithmOutcome outcome;
  outcome.best = result.best;
  outcome.best_measured = result.best_measured;
  outcome.best_trial = result.best_trial;
  outcome.trials = result.trials.size();
  outcome.robot_time = result.robot_time;
  return outcome;
}

}  // namespace tres::harness
