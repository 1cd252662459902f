#include "harness/ite_adapter.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/number_fields.hpp"
#include "harness/ite_map_file.hpp"
#include "harness/progress.hpp"
#include "ite/mboa.hpp"

namespace tres::harness {
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr const char* kMapOption = "--map";

void configure_ite(const AdaptOptions& o, AdaptConfig& config) {
  const platform::Platform& platform = platform_of(config);
  config.ite_map = o.text(kMapOption).value_or(default_ite_map_path(platform.name()));
  read_ite_map(config.ite_map, platform);  // a bad map is refused now, not at the first trial
  config.ite_map_fingerprint = file_fingerprint(config.ite_map);
  config.ite = ite::MboaParams{};
  ite::validate(config.ite);
}

std::size_t ite_trials(const AdaptConfig& c) {
  return c.ite.max_trials;  // at most: M-BOA may stop earlier
}

// M-BOA's parameters as config.json's "params" records them (max_trials, a count, besides).
constexpr core::NumberField<ite::MboaParams> kMboaFields[] = {
    {"kappa", &ite::MboaParams::kappa},
    {"stop_fraction", &ite::MboaParams::stop_fraction},
    {"length_scale", &ite::MboaParams::length_scale},
    {"signal_variance", &ite::MboaParams::signal_variance},
    {"noise_variance", &ite::MboaParams::noise_variance}};

ordered_json ite_head(const AdaptConfig& c) {
  ordered_json j;
  j["map"] = c.ite_map;
  j["map_fingerprint"] = c.ite_map_fingerprint;
  j["params"] = core::numbers_json(c.ite, kMboaFields);
  j["params"]["max_trials"] = c.ite.max_trials;
  return j;
}

void read_ite(const core::FieldReader& r, AdaptConfig& c) {
  c.ite_map = r.get<std::string>("map");
  c.ite_map_fingerprint = r.get<std::string>("map_fingerprint");
  c.ite = core::read_numbers(r, "params.", kMboaFields);
  c.ite.max_trials = r.get<std::size_t>("params.max_trials");
  ite::validate(c.ite);
}

std::string ite_header(const AdaptConfig& c) {
  return fmt::format(
      "\n  M-BOA on the map {}: UCB (kappa {}), stops at {} of the best prediction or after {} "
      "trials",
      c.ite_map, c.ite.kappa, c.ite.stop_fraction, c.ite.max_trials);
}

class MboaPrinter final : public ite::MboaObserver {
 public:
  MboaPrinter(const RunContext& run, std::size_t planned)
      : journal_(run.robot), out_(run.out), levels_(run.platform.levels()), planned_(planned) {}
  void on_trial(const ite::MboaTrial& t) override {
    if (!out_) return;
    std::string text = fmt::format("trial {:>2}/{}  {}  map {:+.3f}  predicted {:+.3f} +- {:.3f}",
                                   t.trial_id, planned_, short_form(t.parameters, levels_),
                                   t.map_performance, t.predicted, std::sqrt(t.variance));
    text += t.measurement.performance
                ? fmt::format("  estimate {:+.3f}", *t.measurement.performance)
                : fmt::format("  lost: {}", t.measurement.lost_reason);
    if (t.trial_id <= journal_.opened_with()) text += "  (from journal)";
    fmt::print(out_, "{}\n", text);
    std::fflush(out_);
  }

 private:
  const adaptation::JournaledRobot& journal_;
  std::FILE* out_;
  int levels_;
  std::size_t planned_;
};

AlgorithmOutcome run_ite(RunContext& run) {
  const AdaptConfig& c = run.config;
  if (file_fingerprint(c.ite_map) != c.ite_map_fingerprint)
    throw core::InputError(fmt::format(
        "the IT&E map {} has changed since this run started (fingerprint {} recorded): restore "
        "it to resume",
        c.ite_map, c.ite_map_fingerprint));
  const IteMapFile map = read_ite_map(c.ite_map, run.platform);
  MboaPrinter printer(run, c.ite.max_trials);
  const ite::MboaResult r = ite::mboa(c.ite, map.entries, run.robot, &printer);
  AlgorithmOutcome outcome;
  outcome.best = r.best;
  outcome.best_measured = r.best_measured;
  outcome.best_trial = r.best_trial;
  outcome.trials = r.trials.size();
  outcome.robot_time = r.robot_time;
  outcome.about_best["map_performance"] = r.trials.at(r.best_trial - 1).map_performance;
  outcome.details["stopped"] = ite::text(r.stopped);
  outcome.details["map_entries"] = map.entries.size();
  // What making the map cost, beforehand (prior_compute_time: Table 5 and Fig. 12 count it).
  outcome.details["map_evaluations"] = map.params.evaluations;
  outcome.prior_compute_time = map.compute_time_s;
  ordered_json trials = ordered_json::array();
  for (const ite::MboaTrial& t : r.trials)
    trials.push_back({{"trial_id", t.trial_id},
                      {"map_entry", t.entry},
                      {"map_performance", t.map_performance},
                      {"predicted", t.predicted},
                      {"variance", t.variance}});
  outcome.details["mboa"] = trials;  // per trial: the map entry and the GP before it
  return outcome;
}

}  // namespace

Algorithm ite_algorithm() {
  return {.name = "ite",
          .title = "Intelligent Trial and Error (Cully et al. 2015)",
          .configure = configure_ite,
          .planned_trials = ite_trials,
          .config_head = ite_head,
          .config_tail = no_fields,
          .read_config = read_ite,
          .header = ite_header,
          .run = run_ite,
          .options = {
              {kMapOption, "the behaviour map (tres ite-map) [data/ite-map-PLATFORM.json]", true}}};
}

}  // namespace tres::harness
