// `tres adapt --algorithm ite`: Intelligent Trial and Error (src/ite) on the run's robot, from
// a behaviour map file made beforehand by `tres ite-map` (harness/ite_map_file.hpp).
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/number_fields.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/algorithms/ite_search.hpp"
#include "harness/progress.hpp"
#include "ite/mboa.hpp"

namespace tres::harness {
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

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

struct Ite {
  using Settings = IteSearchSettings;

  static Settings configure(const AdaptOptions& o, const AdaptConfig& c) {
    return configure_ite_search(o, *c.platform);
  }

  static std::size_t planned_trials(const Settings& s) {
    return s.params.max_trials;  // at most: M-BOA may stop earlier
  }

  static ordered_json config_head(const AdaptConfig&, const Settings& s) {
    return ite_search_json(s);
  }

  static Settings read_config(const core::FieldReader& r, const AdaptConfig&) {
    return read_ite_search(r, "");
  }

  static std::string header(const AdaptConfig&, const Settings& s) {
    return "\n  " + ite_search_header(s);
  }

  static AlgorithmOutcome run(RunContext& run, const Settings& s) {
    const IteMapFile map = open_ite_map(s, run.platform);
    MboaPrinter printer(run, s.params.max_trials);
    const ite::MboaResult r = ite::mboa(s.params, map.entries, run.robot, &printer);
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
};

}  // namespace

Algorithm ite_entry() {
  return {.name = "ite",
          .title = "Intelligent Trial and Error (Cully et al. 2015)",
          .label = "IT&E",
          .campaign = {.seed_stream = 6},
          .options = {kMapOption},
          .adapter = adapter_of<Ite>()};
}

}  // namespace tres::harness
