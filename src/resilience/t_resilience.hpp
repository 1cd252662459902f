#pragma once
// T-Resilience (Koos, Cully & Mouret 2013, Algorithm 1): optimize, in the self-model, the
// self-model's performance, the predicted self-model/robot discrepancy and diversity with
// NSGA-II; every `transfer_every` generations try a random individual on the robot, learn
// the discrepancy from its behaviour descriptor by regression, and re-predict the
// population. At the end, the best transferable non-dominated solution is tried last; the
// result is the tried controller with the best measured performance.
//
// With `overlap`, a trial runs while the optimizer goes on evolving: its measurement is learned
// at the next transfer (transfer_every generations later), waiting there only if the robot has
// not answered yet. What is learned when is fixed in advance, so the result is a function of
// the seed alone, however fast the robot is.
//
// Generic: it knows a SelfModel, a Robot and a Regressor, nothing of what they model.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adaptation/robot.hpp"
#include "regression/regressor.hpp"
#include "regression/uncertain_regressor.hpp"
#include "resilience/opening.hpp"
#include "resilience/variants.hpp"

namespace tres::resilience {

// Defaults are the paper's (section 4.3).
struct Params {
  std::size_t population = 100;
  std::size_t generations = 1000;
  std::size_t transfer_every = 40;      // one robot trial every this many generations
  int levels = 5;                       // each parameter in {0, 1/(levels-1), ..., 1}
  double mutation_probability = 0.10;   // per parameter and offspring: one level up or down
  double transferable_threshold = 0.1;  // largest predicted discrepancy of the final choice
  bool overlap = false;                 // evolve while the robot runs (see above)
};

// Transfers during the run: one at generation 0, then every transfer_every generations
// while generations remain; plus the final choice.
std::size_t planned_trials(const Params& params);
// Throws core::InputError naming the bad parameter.
void validate(const Params& params);

struct Transfer {
  std::uint64_t trial_id = 0;  // 1-based, in order
  std::size_t generation = 0;  // generations completed when the trial was started
  std::size_t learned_at = 0;  // generations completed when its measurement was learned
  adaptation::Parameters parameters;
  double self_performance = 0;                  // F_self
  std::optional<double> predicted_discrepancy;  // before this trial; empty before any data
  adaptation::Measurement measurement;
  std::optional<double> discrepancy;  // |F_self - F_robot|; empty when the robot lost track
  bool final_choice = false;          // the last trial, chosen on the final Pareto front
  bool opening = false;               // chosen by the variant's opening (opening.hpp)
};

struct GenerationReport {
  std::size_t generation = 0, generations = 0;  // completed, planned
  std::size_t trials = 0;                       // robot trials so far
  double best_self_performance = 0;
  std::optional<double> best_predicted_discrepancy;  // smallest in the population
  std::size_t evaluations = 0;                       // self-model simulations so far
  std::size_t cache_hits = 0;                        // evaluations answered from the cache
};

// The self-model in use replaced by a candidate (a variant's self-model update).
struct ModelUpdate {
  std::uint64_t after_trial = 0;  // the trial whose measurement made the evidence clear
  std::size_t generation = 0;
  std::vector<std::string> items;  // the damage of the new model (damage_inference.hpp)
  double posterior = 0;            // its posterior probability when chosen
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_generation(const GenerationReport&) {}
  virtual void on_transfer(const Transfer&) {}
  virtual void on_model_update(const ModelUpdate&) {}
};

struct ParetoEntry {
  adaptation::Parameters parameters;
  double self_performance = 0;
  std::optional<double> predicted_discrepancy;
};

struct Result {
  adaptation::Parameters best;          // the tried controller with the best measured performance
  std::optional<double> best_measured;  // empty when the robot lost track in every trial
  std::uint64_t best_trial = 0;
  std::vector<Transfer> transfers;  // every robot trial, in order
  std::vector<ParetoEntry> pareto;  // final non-dominated set on (F_self, predicted discrepancy)
  std::size_t evaluations = 0, cache_hits = 0;
  double robot_time = 0;  // sum of the trials' durations [s]
  // Wall time the run spent waiting for the robot [s]: all of its trials' time, less what
  // overlapping trials spent while evolution went on.
  double robot_wait = 0;
  bool stopped_early = false;              // a variant's stop rule ended the run (no final choice)
  std::vector<ModelUpdate> model_updates;  // a variant's self-model updates, in order
};

// `regression` is refitted after every trial that gave a measurement. The seed fixes the
// run whatever the number of threads. With `overlap`, `robot` is called from another thread
// than the caller's, one trial at a time; the observer is always called from the caller's.
Result run(const Params& params, const adaptation::SelfModel& self_model, adaptation::Robot& robot,
           regression::Regressor& regression, std::uint64_t seed, Observer* observer = nullptr);

// A named variant (variants.hpp), with a regressor that also gives a predictive variance,
// (for a self-model update) the candidate models of the robot, and an opening that chooses the
// first trials (opening.hpp; none: T-Resilience chooses them all). run() above is the paper's
// algorithm and stays as it is: Variant{} here behaves like it.
Result run_variant(const Params& params, const Variant& variant,
                   const adaptation::SelfModel& self_model, adaptation::Robot& robot,
                   regression::UncertainRegressor& regression, std::uint64_t seed,
                   Observer* observer = nullptr, const CandidateSource& candidates = {},
                   Opening* opening = nullptr);

}  // namespace tres::resilience
