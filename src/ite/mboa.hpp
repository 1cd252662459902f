#pragma once
// Intelligent Trial and Error, step 2: the map-based Bayesian optimization algorithm (M-BOA,
// Cully et al. 2015). A Gaussian process over the map's behaviour descriptors, whose prior
// mean is each cell's self-model performance, learns how the robot's performance differs;
// the next trial is the cell of largest upper confidence bound mean + kappa * sigma; the
// search stops when a measured performance reaches `stop_fraction` of the largest predicted
// one, or after `max_trials`. Defaults are the Nature paper's, as its authors' code sets them
// (resibots/ITE, hexa_bomean.cpp: UCB alpha 0.05, Matern 5/2 of sigma 1 and length scale 0.4,
// noise 0.001, MaxPredictedValue ratio 0.9, 20 iterations at most).
//
// Generic: it knows a Robot and a list of map entries, nothing of what they control.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adaptation/robot.hpp"
#include "ite/behaviour_map.hpp"

namespace tres::ite {

struct MboaParams {
  double kappa = 0.05;
  double stop_fraction = 0.9;
  std::size_t max_trials = 20;
  double length_scale = 0.4;
  double signal_variance = 1.0;
  double noise_variance = 0.001;
};
void validate(const MboaParams& params);  // core::InputError naming the bad parameter

struct MboaTrial {
  std::uint64_t trial_id = 0;  // 1-based, in order
  std::size_t entry = 0;       // index into the map
  adaptation::Parameters parameters;
  double map_performance = 0;          // the map's (self-model) performance of the entry
  double predicted = 0, variance = 0;  // the GP's, before the trial
  adaptation::Measurement measurement;
};

enum class StopReason { reached_fraction, max_trials };
std::string text(StopReason reason);  // "reached-fraction", "max-trials"

struct MboaResult {
  adaptation::Parameters best;          // the tried controller with the best measured performance
  std::optional<double> best_measured;  // empty when the robot lost track in every trial
  std::uint64_t best_trial = 0;
  std::vector<MboaTrial> trials;
  StopReason stopped = StopReason::max_trials;
  double robot_time = 0;  // [s]
};

class MboaObserver {
 public:
  virtual ~MboaObserver() = default;
  virtual void on_trial(const MboaTrial&) {}
};

// M-BOA one trial at a time, for a search that makes its trials itself (mboa() below is this
// loop with a robot): next() proposes, learn() takes the robot's answer to it.
class Mboa {
 public:
  // Validates the parameters; core::InputError for an empty map. The map must outlive it.
  Mboa(const MboaParams& params, const std::vector<MapEntry>& map);
  Mboa(Mboa&&) noexcept;
  ~Mboa();

  // The next trial (its trial_id, entry, parameters, map performance and the GP's prediction;
  // no measurement), once the previous one was learned; empty once the search has stopped.
  std::optional<MboaTrial> next();                         // the same until it is learned
  void learn(const adaptation::Measurement& measurement);  // of the trial next() proposed
  std::optional<StopReason> stopped() const;               // empty while it goes on
  const std::vector<MboaTrial>& trials() const;            // learned, in order

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Deterministic: ties go to the lowest entry index. A trial whose tracking was lost is learned
// as a performance of 0 (the robot measured no progress): without an observation the GP would
// propose the same cell again. core::InputError for an empty map.
MboaResult mboa(const MboaParams& params, const std::vector<MapEntry>& map,
                adaptation::Robot& robot, MboaObserver* observer = nullptr);

}  // namespace tres::ite
