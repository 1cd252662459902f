#include "harness/run_format.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "adaptation/journal.hpp"
#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/parse.hpp"
#include "harness/progress.hpp"
#include "platforms/platforms.hpp"

namespace tres::harness {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

ordered_json final_choice_json(const FinalChoice& c) {
  return {{"trial_id", c.trial_id},
          {"controller", c.controller},
          {"self_performance", c.self_performance},
          {"predicted_discrepancy", optional_json(c.predicted_discrepancy)},
          {"measured_displacement", optional_json(c.measured_displacement)}};
}

ordered_json candidate_json(const Candidate& c) {
  ordered_json j = {{"trial_id", c.trial_id},
                    {"controller", c.controller},
                    {"measured_displacement", optional_json(c.measured_displacement)},
                    {"lost_reason", c.lost_reason}};
  if (c.scored) j["true_displacement"] = optional_json(c.true_displacement);
  if (c.scored_where_learned)
    j["learned_true_displacement"] = optional_json(c.learned_true_displacement);
  return j;
}

ordered_json best_so_far_json(const BestSoFar& b) {
  return {{"trial_id", b.trial_id},
          {"measured_displacement", b.measured_displacement},
          {"true_displacement", optional_json(b.true_displacement)}};
}

BestSoFar best_so_far_from(const json& j, const std::string& what) {
  const core::FieldReader r(j, what, "best_so_far[].");
  return {r.get<std::uint64_t>("trial_id"), r.get<double>("measured_displacement"),
          r.find<double>("true_displacement")};
}

// Fields written by earlier versions may be missing: a reader of results takes what is there.
FinalChoice final_choice_from(const json& j, const std::string& what) {
  const core::FieldReader r(j, what, "final_choice.");
  FinalChoice c;
  c.trial_id = r.find<std::uint64_t>("trial_id").value_or(0);
  c.controller = r.find<adaptation::Parameters>("controller").value_or(adaptation::Parameters{});
  c.self_performance = r.find<double>("self_performance").value_or(0);
  c.predicted_discrepancy = r.find<double>("predicted_discrepancy");
  c.measured_displacement = r.find<double>("measured_displacement");
  return c;
}

Candidate candidate_from(const json& j, const std::string& what) {
  const core::FieldReader r(j, what, "candidates[].");
  Candidate c;
  c.trial_id = r.find<std::uint64_t>("trial_id").value_or(0);
  c.controller = r.find<adaptation::Parameters>("controller").value_or(adaptation::Parameters{});
  c.measured_displacement = r.find<double>("measured_displacement");
  c.lost_reason = r.find<std::string>("lost_reason").value_or("");
  c.scored = j.contains("true_displacement");
  c.true_displacement = r.find<double>("true_displacement");
  c.scored_where_learned = j.contains("learned_true_displacement");
  c.learned_true_displacement = r.find<double>("learned_true_displacement");
  return c;
}

ordered_json poses_json(const std::optional<std::vector<platform::Pose>>& poses) {
  if (!poses) return nullptr;
  ordered_json list = ordered_json::array();
  for (const platform::Pose& p : *poses) list.push_back({p.x, p.y, p.yaw});
  return list;
}

TrueTrialRecord true_trial_from(const json& side, const std::string& what) {
  TrueTrialRecord record;
  if (!side.is_object()) return record;
  const core::FieldReader r(side, what);
  record.true_displacement = r.find<double>("true_displacement");
  if (side.contains("trajectory") && side.at("trajectory").is_array()) {
    record.trajectory.emplace();
    for (const json& pose : side.at("trajectory")) {
      if (!pose.is_array() || pose.size() != 3)
        throw core::InputError(fmt::format("{}: a trajectory pose is not [x, y, yaw]", what));
      record.trajectory->push_back(
          {pose.at(0).get<double>(), pose.at(1).get<double>(), pose.at(2).get<double>()});
    }
  }
  return record;
}

}  // namespace

ordered_json result_json(const RunResult& r) {
  ordered_json j;
  j["algorithm"] = r.algorithm;
  j["damage"] = r.damage;
  j["seed"] = r.seed;
  if (r.budget) j["budget"] = *r.budget;
  for (const auto& [key, value] : r.settings.items()) j[key] = value;
  j["trials"] = r.trials;
  j["planned_trials"] = r.planned_trials;
  j["robot_time_s"] = r.robot_time_s;
  j["controller"] = r.controller;
  j["best_trial"] = r.best_trial;
  for (const auto& [key, value] : r.about_best.items()) j[key] = value;
  j["measured_displacement"] = optional_json(r.measured_displacement);
  j["true_displacement"] = optional_json(r.true_displacement);
  j["reference_true_displacement"] = optional_json(r.reference_true_displacement);
  if (r.final_choice) j["final_choice"] = final_choice_json(*r.final_choice);
  if (r.candidates) {
    j["candidates"] = ordered_json::array();
    for (const Candidate& c : *r.candidates) j["candidates"].push_back(candidate_json(c));
  }
  if (r.best_so_far) {
    j["best_so_far"] = ordered_json::array();
    for (const BestSoFar& b : *r.best_so_far) j["best_so_far"].push_back(best_so_far_json(b));
  }
  for (const auto& [key, value] : r.details.items()) j[key] = value;
  j["tres_version"] = r.tres_version;
  j["compute_time_s"] = r.compute_time_s;
  j["wall_time_s"] = r.wall_time_s;
  if (r.prior_compute_time_s) j["prior_compute_time_s"] = *r.prior_compute_time_s;
  j["finished"] = r.finished;
  return j;
}

// The algorithm's own fields stand between the common ones, where result_json puts them: its
// settings after "budget" (or "seed"), what it says of the best after "best_trial", its details
// after the last ground-truth field and before "tres_version".
void read_algorithm_fields(const ordered_json& j, RunResult& result) {
  static const std::set<std::string> common = {"algorithm",
                                               "damage",
                                               "seed",
                                               "budget",
                                               "trials",
                                               "planned_trials",
                                               "robot_time_s",
                                               "controller",
                                               "best_trial",
                                               "measured_displacement",
                                               "true_displacement",
                                               "reference_true_displacement",
                                               "final_choice",
                                               "candidates",
                                               "best_so_far",
                                               "tres_version",
                                               "compute_time_s",
                                               "wall_time_s",
                                               "prior_compute_time_s",
                                               "finished"};
  ordered_json* part = &result.settings;
  for (const auto& [key, value] : j.items()) {
    if (key == "trials") part = nullptr;
    if (key == "best_trial") part = &result.about_best;
    if (key == "measured_displacement") part = nullptr;
    if (key == "reference_true_displacement") part = &result.details;
    if (key == "tres_version") part = nullptr;
    if (!common.contains(key) && part) (*part)[key] = value;
  }
}

RunResult result_from_json(const ordered_json& ordered, const std::string& what) {
  const json j = ordered;
  if (!j.is_object()) throw core::InputError(fmt::format("{} is not a JSON object", what));
  const core::FieldReader r(j, what);
  RunResult result;
  read_algorithm_fields(ordered, result);
  result.algorithm = r.get<std::string>("algorithm");
  result.damage = r.get<std::string>("damage");
  result.seed = r.get<std::uint64_t>("seed");
  result.budget = r.find<std::string>("budget");
  result.trials = r.get<std::size_t>("trials");
  result.planned_trials = r.find<std::size_t>("planned_trials").value_or(0);
  result.robot_time_s = r.get<double>("robot_time_s");
  result.controller =
      r.find<adaptation::Parameters>("controller").value_or(adaptation::Parameters{});
  result.best_trial = r.find<std::uint64_t>("best_trial").value_or(0);
  result.measured_displacement = r.find<double>("measured_displacement");
  result.true_displacement = r.find<double>("true_displacement");
  result.reference_true_displacement = r.find<double>("reference_true_displacement");
  if (j.contains("final_choice"))
    result.final_choice = final_choice_from(j.at("final_choice"), what);
  if (j.contains("candidates")) {
    if (!j.at("candidates").is_array())
      throw core::InputError(fmt::format("{}: field 'candidates' is not a list", what));
    result.candidates.emplace();
    for (const json& c : j.at("candidates")) result.candidates->push_back(candidate_from(c, what));
  }
  if (j.contains("best_so_far")) {
    if (!j.at("best_so_far").is_array())
      throw core::InputError(fmt::format("{}: field 'best_so_far' is not a list", what));
    result.best_so_far.emplace();
    for (const json& b : j.at("best_so_far"))
      result.best_so_far->push_back(best_so_far_from(b, what));
  }
  result.tres_version = r.find<std::string>("tres_version").value_or("");
  result.compute_time_s = r.get<double>("compute_time_s");
  result.wall_time_s = r.find<double>("wall_time_s").value_or(0);
  result.prior_compute_time_s = r.find<double>("prior_compute_time_s");
  result.finished = r.find<std::string>("finished").value_or("");
  return result;
}

RunResult read_result(const fs::path& directory) {
  const fs::path file = directory / kResultFile;
  // Ordered: where a field stands says whose it is (read_algorithm_fields).
  return result_from_json(core::read_json_file<ordered_json>(file.string(), "run result"),
                          file.string());
}

ordered_json ground_truth_json(const GroundTruthRecord& truth) {
  ordered_json j;
  j["chosen"] = {{"true_displacement", optional_json(truth.chosen.true_displacement)},
                 {"trajectory", poses_json(truth.chosen.trajectory)}};
  j["reference"] = {{"true_displacement", optional_json(truth.reference.true_displacement)},
                    {"trajectory", poses_json(truth.reference.trajectory)}};
  return j;
}

GroundTruthRecord read_ground_truth(const fs::path& directory) {
  const fs::path file = directory / kGroundTruthFile;
  const json truth = core::read_json_file(file.string(), "ground truth");
  GroundTruthRecord record;
  if (truth.contains("chosen")) record.chosen = true_trial_from(truth.at("chosen"), file.string());
  if (truth.contains("reference"))
    record.reference = true_trial_from(truth.at("reference"), file.string());
  return record;
}

ordered_json pareto_json(const std::vector<ParetoPoint>& front) {
  ordered_json list = ordered_json::array();
  for (const ParetoPoint& p : front)
    list.push_back({{"controller", p.controller},
                    {"self_performance", p.self_performance},
                    {"predicted_discrepancy", optional_json(p.predicted_discrepancy)}});
  return list;
}

std::vector<ParetoPoint> read_pareto(const fs::path& directory) {
  const fs::path file = directory / kParetoFile;
  const json list = core::read_json_file(file.string(), "Pareto front");
  if (!list.is_array()) throw core::InputError(fmt::format("{} is not a list", file.string()));
  std::vector<ParetoPoint> front;
  for (const json& point : list) {
    const core::FieldReader r(point, file.string(), "[].");
    ParetoPoint p;
    p.controller = r.find<adaptation::Parameters>("controller").value_or(adaptation::Parameters{});
    p.self_performance = r.get<double>("self_performance");
    p.predicted_discrepancy = r.find<double>("predicted_discrepancy");
    front.push_back(std::move(p));
  }
  return front;
}

RunLabels read_labels(const fs::path& directory) {
  const fs::path file = directory / kConfigFile;
  const json config = core::read_json_file(file.string(), "run configuration");
  if (!config.is_object())
    throw core::InputError(fmt::format("{} is not a JSON object", file.string()));
  const core::FieldReader r(config, file.string());
  RunLabels labels;
  // Runs written before platforms (format 1) are the hexapod's.
  labels.platform = r.find<std::string>("platform").value_or(platforms::kDefaultPlatform);
  labels.platform_file = r.find<std::string>("platform_file.path");
  labels.damage_given = r.find<std::string>("damage_given").value_or("");
  labels.preset = r.find<std::string>("preset").value_or("");
  if (config.contains("params")) labels.params = config.at("params");
  return labels;
}

std::optional<std::size_t> read_lost_trials(const fs::path& directory) {
  const fs::path file = directory / kTrialsFile;
  if (!core::path_exists(file)) return std::nullopt;
  const std::vector<adaptation::JournalEntry> trials = adaptation::read_finished_journal(file);
  return static_cast<std::size_t>(std::count_if(trials.begin(), trials.end(), [](const auto& t) {
    return !t.measurement.performance.has_value();
  }));
}

}  // namespace tres::harness
