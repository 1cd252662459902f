#include "harness/algorithms/t_resilience.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/number_fields.hpp"
#include "harness/progress.hpp"
#include "resilience/damage_inference.hpp"
#include "resilience/variants.hpp"

namespace tres::harness {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

resilience::Params preset_params(const std::string& preset) {
  check_preset(preset);
  if (preset == "quick") {
    // About a minute on two cores, still 25 + 1 trials (measured: docs/adapt.md, "Timing").
    resilience::Params p;
    p.population = 40;
    p.generations = 200;
    p.transfer_every = 8;
    return p;
  }
  return resilience::Params{};  // the paper's section 4.3
}

const TResilienceSettings& t_resilience_settings(const AdaptConfig& config) {
  return config.settings.as<TResilienceSettings>();
}

resilience::InferenceParams self_model_update_params() {
  return {};
}

regression::GpParams transferability_gp() {
  regression::GpParams p;
  p.noise_variance = 6.25e-4;
  return p;
}

namespace {

// config.json's fields: "params", then "regression" (the paper's SVR or a variant's GP, after
// the constant "type" and its description) and a variant's "variant".
constexpr core::NumberField<resilience::Params> kParamsFields[] = {
    {"population", &resilience::Params::population},
    {"generations", &resilience::Params::generations},
    {"transfer_every", &resilience::Params::transfer_every},
    {"levels", &resilience::Params::levels},
    {"mutation_probability", &resilience::Params::mutation_probability},
    {"transferable_threshold", &resilience::Params::transferable_threshold},
    // Runs made before overlapping trials existed did not overlap.
    {"overlap", &resilience::Params::overlap, 0}};
constexpr core::NumberField<regression::NuSvrParams> kSvrFields[] = {
    {"nu", &regression::NuSvrParams::nu},
    {"c", &regression::NuSvrParams::c},
    {"tolerance", &regression::NuSvrParams::tolerance},
    {"cache_mb", &regression::NuSvrParams::cache_mb},
    {"shrinking", &regression::NuSvrParams::shrinking}};
constexpr core::NumberField<regression::GpParams> kGpFields[] = {
    {"length_scale_factors", &regression::GpParams::length_scale_factors},
    {"min_signal_variance", &regression::GpParams::min_signal_variance},
    {"noise_variance", &regression::GpParams::noise_variance}};
constexpr core::NumberField<resilience::Variant> kVariantFields[] = {
    {"chosen_transfers", &resilience::Variant::chosen_transfers},
    {"kappa", &resilience::Variant::kappa},
    {"learn_lost_trials", &resilience::Variant::learn_lost_trials},
    {"stop_fraction", &resilience::Variant::stop_fraction},
    // Runs made before it existed did not trust the model while blind, and record none.
    {.name = "model_trusted_while_blind",
     .field = &resilience::Variant::model_trusted_while_blind,
     .before_recorded = 0,
     .written_only_when_changed = true}};
using resilience::InferenceParams;
constexpr core::NumberField<InferenceParams> kInferenceFields[] = {
    {"gap_scale", &InferenceParams::gap_scale},
    {"gap_dof", &InferenceParams::gap_dof},
    {"tracked_attitude_scale", &InferenceParams::tracked_attitude_scale},
    {"tracked_attitude_dof", &InferenceParams::tracked_attitude_dof},
    {"lost_attitude_scale", &InferenceParams::lost_attitude_scale},
    {"lost_attitude_dof", &InferenceParams::lost_attitude_dof},
    {"lost_if_predicted_lost", &InferenceParams::lost_if_predicted_lost},
    {"lost_if_predicted_tracked", &InferenceParams::lost_if_predicted_tracked},
    {"current_prior", &InferenceParams::current_prior},
    {"move_posterior", &InferenceParams::move_posterior},
    {"max_moves", &InferenceParams::max_moves},
    // Runs made before the evidence was weighted weighed it fully, and record no weight.
    {.name = "evidence_weight",
     .field = &InferenceParams::evidence_weight,
     .before_recorded = 1,
     .written_only_when_changed = true}};

// config.json's "variant": the fields of the table, then the loss model and the self-model
// update only when set, so that the variants without them record what they did before these
// existed.
ordered_json variant_json(const resilience::Variant& v) {
  ordered_json j = core::numbers_json(v, kVariantFields);
  if (v.loss_model) j["loss_model"] = true;
  if (v.self_model_update)
    j["self_model_update"] = core::numbers_json(*v.self_model_update, kInferenceFields);
  return j;
}

}  // namespace

resilience::InferenceParams read_self_model_update(const nlohmann::json& recorded) {
  const core::FieldReader r(recorded, "the self-model update's settings");
  resilience::InferenceParams p = core::read_numbers(r, "", kInferenceFields);
  resilience::validate(p);
  return p;
}

namespace {

resilience::Variant read_variant(const core::FieldReader& r) {
  resilience::Variant v = core::read_numbers(r, "variant.", kVariantFields);
  v.loss_model = r.find<bool>("variant.loss_model").value_or(false);
  if (r.find<json>("variant.self_model_update"))
    v.self_model_update = core::read_numbers(r, "variant.self_model_update.", kInferenceFields);
  resilience::validate(v);
  return v;
}

constexpr const char* kGenerationsHeader =
    "generation,trials,best_self_performance,best_predicted_discrepancy,evaluations,cache_hits,"
    "elapsed_s";

// The options that resize the preset. A campaign may override them (for smoke tests).
const SizeOption<resilience::Params> kSizeOptions[] = {
    {{"--population", "population size (at least 4; overrides the preset)", false, 4, 10000, true},
     &resilience::Params::population},
    {{"--generations", "generations (overrides the preset)", false, 1, 100000, true},
     &resilience::Params::generations},
    {{"--transfer-every",
      "a robot trial every this many generations, 1..generations (overrides the preset)", false, 1,
      100000, true},
     &resilience::Params::transfer_every}};
const AlgorithmOption kOverlapOption = {
    "--overlap",
    "on: the robot runs each trial while evolution goes on, its measurement learned at the next "
    "transfer (the result still depends on the seed alone); off: evolution waits for each "
    "trial, as in the paper [on with --robot, off with the built-in robot]",
    true,
    1,
    0,
    true};

// What every member of the family records; `transferability` is left as it comes.
TResilienceSettings read_family_config(const core::FieldReader& r, const AdaptConfig& c) {
  TResilienceSettings s;
  s.preset = r.get<std::string>("preset");
  s.params = core::read_numbers(r, "params.", kParamsFields);
  resilience::validate(s.params);
  s.self_model = c.platform->read_self_model_settings(r.get<json>("self_model"), r.what());
  return s;
}

class Harness final : public resilience::Observer {
 public:
  Harness(const TResilienceSettings& settings, const fs::path& dir,
          const adaptation::JournaledRobot& journal, std::FILE* out)
      : settings_(settings),
        journal_(journal),
        out_(out),
        tty_(out && ::isatty(::fileno(out))),
        planned_(resilience::planned_trials(settings.params)),
        generations_(dir / kGenerationsFile, std::string(kGenerationsHeader)),
        transfers_(dir / kTransfersFile, std::nullopt),
        start_(std::chrono::steady_clock::now()) {
    // An empty journal has nothing to confirm: regenerate at once.
    commit();
  }

  void on_generation(const resilience::GenerationReport& r) override {
    const double elapsed = seconds();
    const bool finite = std::isfinite(r.best_self_performance);
    generations_.add(fmt::format(
        "{},{},{},{},{},{},{:.3f}", r.generation, r.trials,
        finite ? fmt::format("{}", r.best_self_performance) : "",
        r.best_predicted_discrepancy ? fmt::format("{}", *r.best_predicted_discrepancy) : "",
        r.evaluations, r.cache_hits, elapsed));
    if (!out_) return;
    last_ = r;
    const std::size_t step = std::max<std::size_t>(1, r.generations / 10);
    if (tty_) {
      if (elapsed - last_draw_ < 0.1 && r.generation != r.generations) return;
      last_draw_ = elapsed;
      fmt::print(out_, "\r{}\x1b[K", progress_line(r, elapsed));
      drawn_ = true;
    } else if (r.generation % step == 0 || r.generation == r.generations) {
      fmt::print(out_, "{}\n", progress_line(r, elapsed));
    }
    std::fflush(out_);
  }

  void on_transfer(const resilience::Transfer& t) override {
    ordered_json line;
    line["trial_id"] = t.trial_id;
    line["generation"] = t.generation;
    line["learned_at"] = t.learned_at;
    line["controller"] = t.parameters;
    line["self_performance"] = t.self_performance;
    line["predicted_discrepancy"] = optional_json(t.predicted_discrepancy);
    line["performance"] = optional_json(t.measurement.performance);
    line["lost_reason"] = t.measurement.lost_reason;
    line["discrepancy"] = optional_json(t.discrepancy);
    line["final_choice"] = t.final_choice;
    if (t.opening) line["opening"] = true;
    transfers_.add(line.dump());
    // Once the journal has confirmed every trial it held, this is the run it belongs to.
    commit();
    if (!out_) return;
    const bool replayed = t.trial_id <= journal_.opened_with();
    std::string text =
        fmt::format("{} {:>2}/{} gen {:>4}  {}  F_self {:+.3f}", t.final_choice ? "final" : "trial",
                    t.trial_id, planned_, t.generation,
                    short_form(t.parameters, settings_.params.levels), t.self_performance);
    text += t.predicted_discrepancy ? fmt::format("  predicted {:.3f}", *t.predicted_discrepancy)
                                    : std::string("  predicted -");
    if (t.measurement.performance)
      text += fmt::format("  estimate {:+.3f}  discrepancy {:.3f}", *t.measurement.performance,
                          *t.discrepancy);
    else
      text += fmt::format("  lost: {}", t.measurement.lost_reason);
    if (t.opening) text += "  (IT&E)";
    if (replayed) text += "  (from journal)";
    if (tty_ && drawn_) {
      fmt::print(out_, "\r{}\x1b[K\n", text);
      if (last_) {
        last_->trials = t.trial_id;
        fmt::print(out_, "{}\x1b[K", progress_line(*last_, seconds()));
      }
    } else {
      fmt::print(out_, "{}\n", text);
    }
    std::fflush(out_);
  }

  void on_model_update(const resilience::ModelUpdate& u) override {
    if (!out_) return;
    const std::string text = fmt::format(
        "after trial {}, gen {}: the self-model becomes the robot with damage {} (posterior "
        "{:.3f})",
        u.after_trial, u.generation, resilience::damage_text(u.items), u.posterior);
    if (tty_ && drawn_)
      fmt::print(out_, "\r{}\x1b[K\n", text);
    else
      fmt::print(out_, "{}\n", text);
    std::fflush(out_);
  }

  // Ends the progress line on a terminal.
  void finish_line() {
    if (out_ && tty_ && drawn_) fmt::print(out_, "\n");
    drawn_ = false;
  }

  // Replaces the derived files once the journal has confirmed every trial it held: a journal
  // holding more trials than the run makes belongs to another run, which the harness refuses
  // with the directory left byte for byte as it was.
  void commit() {
    if (journal_.replayed() < journal_.opened_with()) return;
    generations_.commit();
    transfers_.commit();
  }
  bool committed() const { return generations_.committed(); }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string progress_line(const resilience::GenerationReport& r, double elapsed) const {
    const double rate = elapsed > 0 ? r.evaluations / elapsed : 0;
    const double eta =
        r.generation > 0 ? elapsed / r.generation * (r.generations - r.generation) : 0;
    return fmt::format(
        "gen {:>4}/{}  trials {:>2}/{}  best F_self {:+.3f}  best predicted discrepancy {}  "
        "{:.0f} eval/s  ETA {}",
        r.generation, r.generations, r.trials, planned_, r.best_self_performance,
        r.best_predicted_discrepancy ? fmt::format("{:.3f}", *r.best_predicted_discrepancy) : "-",
        rate, clock_text(eta));
  }

  const TResilienceSettings& settings_;
  const adaptation::JournaledRobot& journal_;
  std::FILE* out_;
  bool tty_;
  std::size_t planned_;
  DerivedFile generations_, transfers_;
  std::chrono::steady_clock::time_point start_;
  std::optional<resilience::GenerationReport> last_;
  double last_draw_ = -1;
  bool drawn_ = false;
};

std::vector<ParetoPoint> pareto_of(const resilience::Result& result) {
  std::vector<ParetoPoint> front;
  for (const resilience::ParetoEntry& e : result.pareto)
    front.push_back({e.parameters, e.self_performance, e.predicted_discrepancy});
  return front;
}

}  // namespace

std::vector<std::vector<std::string>> candidate_damages(const platform::Platform& platform,
                                                        const std::vector<std::string>& items) {
  std::vector<std::vector<std::string>> candidates;
  for (const std::string& item : platform.candidate_damage_items()) {
    if (std::find(items.begin(), items.end(), item) != items.end()) continue;
    std::vector<std::string> extended = items;
    extended.push_back(item);
    try {
      platform.parse_damage(resilience::damage_text(extended));
    } catch (const core::InputError&) {
      continue;  // does not combine with the items already there (e.g. a lost leg's joint)
    }
    candidates.push_back(std::move(extended));
  }
  return candidates;
}

namespace {

// The candidate models of a self-model update: the platform's self-model with each of
// candidate_damages put in.
resilience::CandidateSource candidate_models(const platform::Platform& platform,
                                             const nlohmann::json& settings) {
  return [&platform, settings](const std::vector<std::string>& items) {
    std::vector<resilience::CandidateModel> candidates;
    for (std::vector<std::string>& damage : candidate_damages(platform, items)) {
      const platform::Damage parsed = platform.parse_damage(resilience::damage_text(damage));
      candidates.push_back({std::move(damage), platform.self_model(settings, parsed)});
    }
    return candidates;
  };
}

struct TResilience {
  using Settings = TResilienceSettings;

  // The paper's settings: its presets resized by the options; a variant's transferability then
  // replaces the SVR.
  static TResilienceSettings configure(const AdaptOptions& o, const AdaptConfig& config) {
    TResilienceSettings s;
    s.self_model = config.platform->self_model_settings();
    s.preset = o.text(kPresetOption.flag).value_or("paper");
    s.params = with_sizes(o, kSizeOptions, preset_params(s.preset));
    // A remote robot takes real time, which overlapping turns into evolution for no loss of
    // quality measured (docs/results/README.md, "Adaptation in robot time"); the built-in one
    // answers at once, and keeps the paper's schedule.
    s.params.overlap = on_off_option(o, kOverlapOption.flag, o.robot.has_value());
    if (s.params.transfer_every > s.params.generations)
      throw core::InputError(fmt::format(
          "--transfer-every ({}) must not exceed --generations ({}): there would be no transfer "
          "during the run",
          s.params.transfer_every, s.params.generations));
    resilience::validate(s.params);
    return s;
  }

  static TResilienceSettings read_config(const core::FieldReader& r, const AdaptConfig& c) {
    TResilienceSettings s = read_family_config(r, c);
    s.transferability = core::read_numbers(r, "regression.", kSvrFields);
    return s;
  }

  static ordered_json config_head(const AdaptConfig&, const TResilienceSettings& s) {
    ordered_json j;
    j["preset"] = s.preset;
    j["params"] = core::numbers_json(s.params, kParamsFields);
    return j;
  }

  static ordered_json config_tail(const AdaptConfig& c, const TResilienceSettings& s) {
    ordered_json j;
    j["self_model"] = s.self_model;
    if (const auto* gp = std::get_if<GpTransferability>(&s.transferability)) {
      j["regression"] = {{"type", "gaussian-process"}, {"kernel", "matern-5/2"}};
      j["regression"].update(core::numbers_json(gp->gp, kGpFields));
      j["variant"] = variant_json(gp->variant);
      if (s.opening) j["opening"] = ite_search_json(*s.opening);
      return j;
    }
    j["regression"] = {{"type", "linear-nu-svr"}, {"descriptor", c.platform->descriptor_text()}};
    j["regression"].update(
        core::numbers_json(std::get<regression::NuSvrParams>(s.transferability), kSvrFields));
    return j;
  }

  static std::size_t planned_trials(const TResilienceSettings& s) {
    return resilience::planned_trials(s.params);
  }

  static std::string header(const AdaptConfig&, const TResilienceSettings& s) {
    std::string text = plan_text(s);
    if (s.opening) text += "\n  the first trials: " + ite_search_header(*s.opening);
    return text;
  }

  static std::string plan_text(const TResilienceSettings& s) {
    const std::size_t planned = resilience::planned_trials(s.params);
    const resilience::Params preset = preset_params(s.preset);
    const bool resized = preset.population != s.params.population ||
                         preset.generations != s.params.generations ||
                         preset.transfer_every != s.params.transfer_every;
    return fmt::format(
        ", preset {}{}\n  population {}, {} generations, a robot trial every {} generations: {} "
        "trials ({} + the final choice){}",
        s.preset, resized ? " resized by the options below" : "", s.params.population,
        s.params.generations, s.params.transfer_every, planned, planned - 1,
        s.params.overlap ? ", each learned at the next transfer (overlapping)" : "");
  }

  static AlgorithmOutcome run(RunContext& run, const TResilienceSettings& s) {
    const std::unique_ptr<adaptation::SelfModel> self_model = run.platform.self_model(s.self_model);
    const auto* gp = std::get_if<GpTransferability>(&s.transferability);
    Harness harness(s, run.directory, run.robot, run.out);
    resilience::Result result;
    try {
      if (gp) {
        regression::GaussianProcess transferability(gp->gp);
        const auto& update = gp->variant.self_model_update;
        std::optional<MboaOpening> opening;
        if (s.opening) opening.emplace(s.opening->params, open_ite_map(*s.opening, run.platform));
        result = resilience::run_variant(
            s.params, gp->variant, *self_model, run.robot, transferability, run.config.seed,
            &harness,
            update ? candidate_models(run.platform, s.self_model) : resilience::CandidateSource{},
            opening ? &*opening : nullptr);
      } else {
        regression::LinearNuSvr regression(std::get<regression::NuSvrParams>(s.transferability));
        result = resilience::run(s.params, *self_model, run.robot, regression, run.config.seed,
                                 &harness);
      }
    } catch (...) {
      harness.finish_line();
      throw;
    }
    harness.finish_line();
    harness.commit();

    AlgorithmOutcome outcome;
    outcome.best = result.best;
    outcome.best_measured = result.best_measured;
    outcome.best_trial = result.best_trial;
    outcome.trials = result.transfers.size();
    outcome.robot_time = result.robot_time;
    outcome.robot_wait = result.robot_wait;
    outcome.settings["preset"] = s.preset;
    outcome.settings["population"] = s.params.population;
    outcome.settings["generations"] = s.params.generations;
    outcome.settings["transfer_every"] = s.params.transfer_every;
    outcome.settings["overlap"] = s.params.overlap;
    const resilience::Transfer& best = result.transfers.at(result.best_trial - 1);
    const resilience::Transfer& final_transfer = result.transfers.back();
    outcome.about_best["self_performance"] = best.self_performance;
    if (!result.stopped_early)  // otherwise there was no final choice
      outcome.final_choice = FinalChoice{
          final_transfer.trial_id, final_transfer.parameters, final_transfer.self_performance,
          final_transfer.predicted_discrepancy, final_transfer.measurement.performance};
    if (gp) outcome.details["stopped_early"] = result.stopped_early;
    if (gp && gp->variant.self_model_update) {
      ordered_json updates = ordered_json::array();
      for (const resilience::ModelUpdate& u : result.model_updates)
        updates.push_back({{"after_trial", u.after_trial},
                           {"generation", u.generation},
                           {"damage", resilience::damage_text(u.items)},
                           {"posterior", u.posterior}});
      outcome.details["model_updates"] = updates;
      outcome.details[kInferredDamageField] =
          result.model_updates.empty() ? "none"
                                       : resilience::damage_text(result.model_updates.back().items);
    }
    if (s.opening)
      outcome.details["opening_trials"] =
          std::count_if(result.transfers.begin(), result.transfers.end(),
                        [](const resilience::Transfer& t) { return t.opening; });
    outcome.details["pareto_size"] = result.pareto.size();
    outcome.details["evaluations"] = result.evaluations;
    outcome.details["cache_hits"] = result.cache_hits;
    outcome.files.emplace_back(kParetoFile, pareto_json(pareto_of(result)).dump(2) + "\n");
    return outcome;
  }
};

Algorithm family_entry(const char* name, const char* title, const char* label,
                       CampaignIdentity campaign, ErasedAdapter adapter,
                       std::vector<AlgorithmOption> own = {}) {
  std::vector<AlgorithmOption> last = {kOverlapOption};
  last.insert(last.end(), own.begin(), own.end());
  return {.name = name,
          .title = title,
          .label = label,
          .campaign = campaign,
          .options = options_of({kPresetOption}, kSizeOptions, last),
          .adapter = std::move(adapter)};
}

// IT&E's search as the opening of a run of T-Resilience: its controllers must be on the run's
// grid.
IteSearchSettings configure_opening(const AdaptOptions& o, const AdaptConfig& c,
                                    const resilience::Params& params) {
  IteSearchSettings opening = configure_ite_search(o, *c.platform);
  const IteMapFile map = read_ite_map(opening.map, *c.platform);
  if (map.params.levels != params.levels)
    throw core::InputError(fmt::format(
        "the IT&E map {} holds controllers of {} levels a parameter, T-Resilience's are of {}: "
        "make a map of {} levels with tres ite-map",
        opening.map, map.params.levels, params.levels, params.levels));
  return opening;
}

}  // namespace

Algorithm t_resilience_entry() {
  return family_entry(kAlgorithm, "T-Resilience", "T-Resilience", {.seed_stream = 0, .paper = true},
                      adapter_of<TResilience>());
}

Algorithm t_resilience_variant_entry(const TResilienceVariant& v) {
  ErasedAdapter adapter = adapter_of<TResilience>();
  adapter.configure = [switches = v.variant, ite = v.ite_opening](const AdaptOptions& o,
                                                                  const AdaptConfig& c) {
    TResilienceSettings s = TResilience::configure(o, c);
    s.transferability = GpTransferability{transferability_gp(), switches};
    if (ite) s.opening = configure_opening(o, c, s.params);
    return AlgorithmSettings(s);
  };
  adapter.read_config = [ite = v.ite_opening](const core::FieldReader& r, const AdaptConfig& c) {
    TResilienceSettings s = read_family_config(r, c);
    GpTransferability gp;
    gp.gp = core::read_numbers(r, "regression.", kGpFields, transferability_gp());
    regression::validate(gp.gp);
    gp.variant = read_variant(r);
    s.transferability = gp;
    if (ite) s.opening = read_ite_search(r, "opening.");
    return AlgorithmSettings(s);
  };
  return family_entry(v.name, v.title, v.label, v.campaign, std::move(adapter),
                      v.ite_opening ? std::vector{kMapOption} : std::vector<AlgorithmOption>{});
}

}  // namespace tres::harness
