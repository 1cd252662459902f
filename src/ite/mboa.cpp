#include "ite/mboa.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"
#include "regression/gaussian_process.hpp"

namespace tres::ite {

void validate(const MboaParams& p) {
  auto refuse = [](const std::string& what) { throw core::InputError("M-BOA: " + what); };
  if (!(std::isfinite(p.kappa) && p.kappa >= 0)) refuse("kappa must be finite and at least 0");
  if (!(p.stop_fraction > 0 && p.stop_fraction <= 1))
    refuse(fmt::format("the stop fraction is {}; it must be in (0, 1]", p.stop_fraction));
  if (p.max_trials < 1) refuse("at least one trial is needed");
  regression::GpParams gp;
  gp.length_scale = p.length_scale;
  gp.signal_variance = p.signal_variance;
  gp.noise_variance = p.noise_variance;
  regression::validate(gp);
}

std::string text(StopReason reason) {
  return reason == StopReason::reached_fraction ? "reached-fraction" : "max-trials";
}

namespace {

regression::GaussianProcess map_prior_gp(const MboaParams& p, const std::vector<MapEntry>& map) {
  // Every row the GP sees is a map entry's descriptor (one entry per cell, so descriptors
  // differ): its prior mean is that entry's self-model performance.
  auto performance = std::make_shared<std::map<std::vector<double>, double>>();
  for (const MapEntry& e : map) performance->emplace(e.descriptor, e.performance);
  regression::GpParams gp;
  gp.length_scale = p.length_scale;
  gp.signal_variance = p.signal_variance;
  gp.noise_variance = p.noise_variance;
  gp.prior_mean = [performance](std::span<const double> row) {
    const auto found = performance->find(std::vector<double>(row.begin(), row.end()));
    if (found == performance->end())
      throw std::logic_error("M-BOA: a prior mean asked of a row that is not in the map");
    return found->second;
  };
  return regression::GaussianProcess(gp);
}

struct Choice {
  std::size_t entry = 0;
  regression::Posterior posterior;
};

// The entry of largest mean + kappa * sigma (the map's performance before any trial).
Choice next_entry(const MboaParams& p, const std::vector<MapEntry>& map,
                  const regression::GaussianProcess& gp) {
  std::optional<Choice> best;
  double best_bound = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const regression::Posterior post =
        gp.fitted() ? gp.posterior(map[i].descriptor)
                    : regression::Posterior{map[i].performance, p.signal_variance};
    const double bound = post.mean + p.kappa * std::sqrt(post.variance);
    if (!best || bound > best_bound) {
      best = Choice{i, post};
      best_bound = bound;
    }
  }
  return *best;
}

double largest_prediction(const std::vector<MapEntry>& map, const regression::GaussianProcess& gp) {
  double largest = -INFINITY;
  for (const MapEntry& e : map) largest = std::max(largest, gp.predict(e.descriptor));
  return largest;
}

}  // namespace

struct Mboa::State {
  MboaParams params;
  const std::vector<MapEntry>* map;
  regression::GaussianProcess gp;
  std::vector<regression::Row> rows = {};
  std::vector<double> observed = {};
  std::vector<MboaTrial> trials = {};
  std::optional<double> best_measured = {};
  std::optional<StopReason> stopped = {};
  std::optional<MboaTrial> proposed = {};  // by next(), not yet learned: the choice is made once
};

Mboa::Mboa(const MboaParams& params, const std::vector<MapEntry>& map) {
  validate(params);
  if (map.empty()) throw core::InputError("M-BOA: the map has no entry");
  state_ = std::make_unique<State>(
      State{.params = params, .map = &map, .gp = map_prior_gp(params, map)});
}
Mboa::Mboa(Mboa&&) noexcept = default;
Mboa::~Mboa() = default;

std::optional<MboaTrial> Mboa::next() {
  if (state_->stopped) return std::nullopt;
  if (state_->proposed) return state_->proposed;
  const std::vector<MapEntry>& map = *state_->map;
  const Choice choice = next_entry(state_->params, map, state_->gp);
  MboaTrial t;
  t.trial_id = state_->trials.size() + 1;
  t.entry = choice.entry;
  t.parameters = map[choice.entry].parameters;
  t.map_performance = map[choice.entry].performance;
  t.predicted = choice.posterior.mean;
  t.variance = choice.posterior.variance;
  state_->proposed = t;
  return t;
}

void Mboa::learn(const adaptation::Measurement& measurement) {
  State& s = *state_;
  std::optional<MboaTrial> t = next();
  if (!t) throw std::logic_error("M-BOA: a trial learned after the search stopped");
  s.proposed.reset();
  t->measurement = measurement;
  const std::optional<double>& measured = measurement.performance;
  if (measured && (!s.best_measured || *measured > *s.best_measured)) s.best_measured = measured;
  s.rows.push_back((*s.map)[t->entry].descriptor);
  s.observed.push_back(measured.value_or(0.0));
  s.gp.fit(s.rows, s.observed);
  s.trials.push_back(std::move(*t));
  if (s.best_measured &&
      *s.best_measured >= s.params.stop_fraction * largest_prediction(*s.map, s.gp))
    s.stopped = StopReason::reached_fraction;
  else if (s.trials.size() >= s.params.max_trials)
    s.stopped = StopReason::max_trials;
}

std::optional<StopReason> Mboa::stopped() const {
  return state_->stopped;
}
const std::vector<MboaTrial>& Mboa::trials() const {
  return state_->trials;
}

MboaResult mboa(const MboaParams& params, const std::vector<MapEntry>& map,
                adaptation::Robot& robot, MboaObserver* observer) {
  Mboa search(params, map);
  MboaResult result;
  while (const std::optional<MboaTrial> proposed = search.next()) {
    search.learn(robot.trial(proposed->parameters, proposed->trial_id));
    const MboaTrial& t = search.trials().back();
    result.robot_time += t.measurement.duration;
    const std::optional<double>& measured = t.measurement.performance;
    if (measured && (!result.best_measured || *measured > *result.best_measured)) {
      result.best_measured = measured;
      result.best = t.parameters;
      result.best_trial = t.trial_id;
    }
    if (observer) observer->on_trial(t);
  }
  result.trials = search.trials();
  result.stopped = *search.stopped();
  if (!result.best_measured) {  // every trial lost: keep the last one tried
    result.best = result.trials.back().parameters;
    result.best_trial = result.trials.back().trial_id;
  }
  return result;
}

}  // namespace tres::ite
