#include "harness/algorithms/controllers.hpp"

#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/algorithms/compared.hpp"
#include "harness/predefined_controllers.hpp"

namespace tres::harness {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

std::vector<adaptation::Parameters> read_controller_list(const platform::Platform& platform,
                                                         const json& list,
                                                         const std::string& what) {
  if (!list.is_array() || list.empty())
    throw core::InputError(fmt::format("{}: not a non-empty list of controllers", what));
  std::vector<adaptation::Parameters> controllers;
  for (const json& item : list) {
    if (!item.is_array())
      throw core::InputError(fmt::format("{}: a controller is not a list of numbers", what));
    adaptation::Parameters p;
    for (const json& value : item) {
      if (!value.is_number())
        throw core::InputError(fmt::format("{}: a controller value is not a number", what));
      p.push_back(value.get<double>());
    }
    try {
      platform.check_controller(p);
    } catch (const core::InputError& e) {
      throw core::InputError(
          fmt::format("{}: controller {}: {}", what, controllers.size() + 1, e.what()));
    }
    controllers.push_back(std::move(p));
  }
  return controllers;
}

// config.json's "params" of both.
ordered_json controllers_params(const std::vector<adaptation::Parameters>& controllers) {
  return {{"controllers", controllers}};
}
std::vector<adaptation::Parameters> read_controllers_params(const core::FieldReader& r,
                                                            const AdaptConfig& c) {
  return read_controller_list(*c.platform, r.get<json>("params.controllers"), "params.controllers");
}

baselines::Result try_each(RunContext& run,
                           const std::vector<adaptation::Parameters>& controllers) {
  TrialPrinter printer(run, controllers.size());
  return baselines::try_controllers(run.robot, controllers, &printer);
}

// ---- the reference gait

using Gait = std::vector<adaptation::Parameters>;  // the one reference controller

struct Reference {
  using Settings = Gait;
  static Gait configure(const AdaptOptions&, const AdaptConfig& c) {
    return {c.platform->reference_controller()};
  }
  static Gait read_config(const core::FieldReader& r, const AdaptConfig& c) {
    return read_controllers_params(r, c);
  }
  static ordered_json config_head(const AdaptConfig&, const Gait& gait) {
    return {{"params", controllers_params(gait)}};
  }
  static std::size_t planned_trials(const Gait& gait) { return gait.size(); }
  static std::string header(const AdaptConfig&, const Gait&) {
    return "\n  one trial of the reference tripod gait (appendix C), no adaptation";
  }
  static AlgorithmOutcome run(RunContext& run, const Gait& gait) {
    return common_outcome(try_each(run, gait));
  }
};

// ---- predefined controllers

struct Predefined {
  std::string source;      // the file they were read from
  std::string learned_on;  // the damage they were learned for ("": unsaid)
  std::vector<adaptation::Parameters> controllers;
};

struct PredefinedControllers {
  using Settings = Predefined;

  static Predefined configure(const AdaptOptions& o, const AdaptConfig& c) {
    Predefined p;
    json file;
    if (const std::optional<std::string> path = o.text("--controllers")) {
      p.source = *path;
      file = read_predefined_file(*path);
    } else {
      p.source = fmt::format("{} (built in)", kDefaultPredefinedFile);
      file = json::parse(kBuiltInPredefinedControllers);
    }
    p.controllers = controllers_of(*c.platform, file, p.source);
    // Only the harness uses it: to score the candidates on the robot they were learned for.
    p.learned_on = file.value("learned_on", std::string{});
    if (!p.learned_on.empty())  // refused now, not after the trials
      c.platform->parse_damage(p.learned_on);
    return p;
  }
  static Predefined read_config(const core::FieldReader& r, const AdaptConfig& c) {
    Predefined p;
    p.controllers = read_controllers_params(r, c);
    p.source = r.get<std::string>("source");
    p.learned_on = r.get<std::string>("learned_on");
    return p;
  }
  static ordered_json config_head(const AdaptConfig&, const Predefined& p) {
    ordered_json j;
    j["source"] = p.source;
    j["learned_on"] = p.learned_on;
    j["params"] = controllers_params(p.controllers);
    return j;
  }
  static std::size_t planned_trials(const Predefined& p) { return p.controllers.size(); }
  static std::string header(const AdaptConfig&, const Predefined& p) {
    return fmt::format(
        "\n  {} predefined controllers from {}, each tried once; the best measured is the result",
        p.controllers.size(), p.source);
  }
  // Every candidate, for the harness to score (the report's Fig. 11).
  static AlgorithmOutcome run(RunContext& run, const Predefined& p) {
    const baselines::Result result = try_each(run, p.controllers);
    AlgorithmOutcome outcome = common_outcome(result);
    outcome.candidates.emplace();
    for (const baselines::Trial& t : result.trials) {
      Candidate c;
      c.trial_id = t.trial_id;
      c.controller = t.parameters;
      c.measured_displacement = t.measurement.performance;
      c.lost_reason = t.measurement.lost_reason;
      outcome.candidates->push_back(std::move(c));
    }
    outcome.candidates_learned_on = p.learned_on;
    return outcome;
  }
};

}  // namespace

json read_predefined_file(const std::string& path) {
  if (!core::path_exists(path))
    throw core::InputError(fmt::format(
        "--controllers '{}': there is no such file (make it with: tres predefined learn --out {})",
        path, path));
  return core::read_json_file(path, "predefined controllers");
}

std::vector<adaptation::Parameters> read_controllers_file(const platform::Platform& platform,
                                                          const std::string& path) {
  return controllers_of(platform, read_predefined_file(path), path);
}

std::vector<adaptation::Parameters> controllers_of(const platform::Platform& platform,
                                                   const json& file, const std::string& path) {
  if (!file.is_object() || !file.contains("controllers") || !file["controllers"].is_array())
    throw core::InputError(
        fmt::format("{}: not a predefined-controllers file (no list 'controllers')", path));
  json list = json::array();
  for (const json& entry : file["controllers"]) {
    if (!entry.is_object() || !entry.contains("controller"))
      throw core::InputError(
          fmt::format("{}: an entry of 'controllers' has no 'controller'", path));
    list.push_back(entry["controller"]);
  }
  return read_controller_list(platform, list, path);
}

Algorithm reference_entry() {
  return {.name = "reference",
          .title = "reference gait",
          .label = "Reference gait",
          .campaign = {.seed_stream = 4, .paper = true},
          .options = {},
          .adapter = adapter_of<Reference>()};
}

Algorithm predefined_entry() {
  return {.name = "predefined",
          .title = "predefined controllers",
          .label = "Predefined controllers",
          .campaign = {.seed_stream = 5, .paper = true},
          .options = {{"--controllers",
                       "the controllers file (tres predefined learn) [data/predefined-G.json, "
                       "built in]",
                       true}},
          .adapter = adapter_of<PredefinedControllers>()};
}

}  // namespace tres::harness
