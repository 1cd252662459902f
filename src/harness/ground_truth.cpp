// Ground truth, scored by the harness after the run: controllers run again on fresh robots.
#include "harness/adapt.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "adaptation/journal.hpp"
#include "adaptation/robot.hpp"
#include "harness/adapt_detail.hpp"
#include "harness/run_format.hpp"
#include "platform/platform.hpp"

namespace tres::harness {

std::optional<double> true_displacement(const AdaptConfig& config,
                                        const adaptation::Parameters& parameters,
                                        std::uint64_t trial_id) {
  return platform_of(config).true_trial(robot_spec(config), parameters, trial_id).displacement;
}

namespace detail {

// ground_truth.json's content (the report's Fig. 9), after the run.
TrueTrialRecord record_of(const platform::TrueTrial& trial) {
  TrueTrialRecord record{trial.displacement, std::nullopt};
  if (trial.displacement) record.trajectory = trial.trajectory;
  return record;
}

// Only the harness reads ground truth, after the algorithm has finished. The chosen controller
// runs again on a fresh robot with the same damage, sensor seed and trial id: the simulated
// physics is deterministic (a world per trial), so this is exactly what its trial did, and its
// reading equals the journaled one. The reference controller runs on another fresh robot.
GroundTruth ground_truth(const platform::Platform& platform,
                         const std::optional<platform::RobotSpec>& robot,
                         const adaptation::Parameters& chosen, std::uint64_t chosen_trial) {
  GroundTruth truth;
  if (!robot) return truth;
  truth.known = true;
  tbb::parallel_invoke(
      [&] { truth.chosen = platform.true_trial(*robot, chosen, chosen_trial); },
      [&] { truth.reference = platform.true_trial(*robot, platform.reference_controller(), 0); });
  return truth;
}

// Predefined controllers (the report's Fig. 11): the ground truth of every candidate the
// algorithm tried, not only of the chosen one, and on the robot they were learned for when the
// file says which. Each runs again on a fresh robot with its own trial id, exactly as its trial
// did; the algorithm has finished and never sees these.
void score_candidates(const platform::Platform& platform,
                      const std::optional<platform::RobotSpec>& robot,
                      const std::string& learned_on,
                      std::optional<std::vector<Candidate>>& candidates) {
  if (!robot || !candidates) return;
  platform::RobotSpec learned_for = *robot;
  if (!learned_on.empty()) learned_for.damage = platform.parse_damage(learned_on);
  tbb::parallel_for(std::size_t{0}, candidates->size(), [&](std::size_t i) {
    Candidate& c = (*candidates)[i];
    c.scored = true;
    c.true_displacement = platform.true_trial(*robot, c.controller, c.trial_id).displacement;
    c.scored_where_learned = !learned_on.empty();
    if (c.scored_where_learned)
      c.learned_true_displacement =
          platform.true_trial(learned_for, c.controller, c.trial_id).displacement;
  });
}

// Every algorithm: the ground truth of each controller that became the best measured, trial
// by trial, from the journal (the algorithm has finished and never sees these). Each runs again
// on a fresh robot with its own trial id, exactly as its trial did.
std::optional<std::vector<BestSoFar>> score_best_so_far(
    const platform::Platform& platform, const std::optional<platform::RobotSpec>& robot,
    const std::vector<adaptation::JournalEntry>& trials) {
  if (!robot) return std::nullopt;
  std::vector<BestSoFar> records;
  std::vector<const adaptation::Parameters*> controllers;
  for (const adaptation::JournalEntry& t : trials) {
    const std::optional<double>& measured = t.measurement.performance;
    if (!measured || (!records.empty() && *measured <= records.back().measured_displacement))
      continue;
    records.push_back({t.trial_id, *measured, std::nullopt});
    controllers.push_back(&t.parameters);
  }
  tbb::parallel_for(std::size_t{0}, records.size(), [&](std::size_t i) {
    records[i].true_displacement =
        platform.true_trial(*robot, *controllers[i], records[i].trial_id).displacement;
  });
  return records;
}

}  // namespace detail

}  // namespace tres::harness
