// A run's configuration: presets, budgets and options, a new run's, config.json's, a resumed run's.
#include "harness/adapt.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/input_file.hpp"
#include "core/json_input.hpp"
#include "core/rng.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/adapt_detail.hpp"
#include "harness/robots.hpp"
#include "harness/run_format.hpp"
#include "harness/version.hpp"
#include "platform/platform.hpp"
#include "platforms/platforms.hpp"
#include "protocol/connection.hpp"

namespace tres::harness {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------
// Presets, budgets and options

void check_preset(const std::string& preset) {
  if (preset != "paper" && preset != "quick")
    throw core::InputError(
        fmt::format("--preset '{}' is not a preset: use one of {}", preset, kPresetNames));
}

void check_budget(const std::string& budget) {
  if (budget != "tests" && budget != "time")
    throw core::InputError(
        fmt::format("--budget '{}' is not a budget: use one of {}", budget, kBudgetNames));
}

namespace {

// Stream names under the run's seed: the sensor noise must not share the algorithm's.
constexpr std::uint64_t kSensorStream = 0x5e5507;

}  // namespace

std::optional<long long> AdaptOptions::integer(const std::string& flag) const {
  const auto found = algorithm_options.find(flag);
  if (found == algorithm_options.end()) return std::nullopt;
  return std::get<long long>(found->second);
}

std::optional<std::string> AdaptOptions::text(const std::string& flag) const {
  const auto found = algorithm_options.find(flag);
  if (found == algorithm_options.end()) return std::nullopt;
  return std::get<std::string>(found->second);
}

std::uint64_t sensor_seed_for(std::uint64_t run_seed) {
  return core::derive_seed(run_seed, kSensorStream);
}

const platform::Platform& platform_of(const AdaptConfig& config) {
  return *config.platform;
}

platform::RobotSpec robot_spec(const AdaptConfig& config) {
  return {config.damage, config.sensor_seed, config.robot};
}

AdaptConfig new_run_config(const AdaptOptions& o) {
  AdaptConfig config;
  config.platform = platforms::choose(o.platform.value_or(platforms::kDefaultPlatform));
  const platform::Platform& platform = *config.platform;
  config.robot = platform.robot_settings();
  config.algorithm = o.algorithm.value_or(kAlgorithm);
  const Algorithm& algorithm = find_algorithm(config.algorithm);
  check_algorithm_options(o, config.algorithm);
  if (!o.damage)
    throw core::InputError(
        "--damage is required for a new run (e.g. --damage C), or continue one with --resume DIR");
  config.damage_given = *o.damage;
  try {
    config.damage = platform.parse_damage(*o.damage);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("--damage '{}': {}", *o.damage, e.what()));
  }
  config.seed = o.seed.value_or(1);
  config.sensor_seed = sensor_seed_for(config.seed);
  config.budget = o.budget.value_or(kDefaultBudget);
  check_budget(config.budget);
  if (o.reset_time) {
    if (!std::isfinite(*o.reset_time) || *o.reset_time < 0 || *o.reset_time > kMaxResetTime)
      throw core::InputError(
          fmt::format("--reset-time must be a number of seconds from 0 to {} "
                      "(got {})",
                      kMaxResetTime, *o.reset_time));
    config.robot.reset_time = *o.reset_time;
  }
  if (o.robot) {
    if (o.reset_time)
      throw core::InputError(
          "--reset-time cannot be given with --robot: a remote robot reports its own trial "
          "durations (tres robot-server has --reset-time)");
    config.robot_address = protocol::parse_address(*o.robot).text();
    config.robot_session = new_robot_session();
  }
  if (o.own_robot) {
    if (o.robot)
      throw core::InputError(
          "a run has one robot: give either a remote robot (--robot) or your own, not both");
    if (o.reset_time)
      throw core::InputError(
          "--reset-time cannot be given with your own robot: it reports its own trial durations");
    config.own_robot = o.own_robot->name;
  }
  config.settings = algorithm.configure(o, config);
  if (const std::size_t trials = planned_trials(config); trials > kMaxTrials)
    throw core::InputError(fmt::format(
        "this run would make {} robot trials; at most {} are allowed: give smaller sizes", trials,
        kMaxTrials));
  return config;
}

std::size_t planned_trials(const AdaptConfig& config) {
  return find_algorithm(config.algorithm).planned_trials(config);
}

ordered_json config_json(const AdaptConfig& c) {
  const Algorithm& algorithm = find_algorithm(c.algorithm);
  ordered_json j;
  j["format"] = kRunFormat;
  j["platform"] = c.platform->name();
  if (c.platform.file)
    j["platform_file"] = {{"path", c.platform.file->path},
                          {"fingerprint", c.platform.file->fingerprint}};
  j["algorithm"] = c.algorithm;
  j["tres_version"] = kVersion;
  j["damage"] = c.damage.text;
  j["damage_json"] = c.damage.json;
  j["damage_given"] = c.damage_given;
  j["seed"] = c.seed;
  j["sensor_seed"] = c.sensor_seed;
  j["budget"] = c.budget;
  const ordered_json head = algorithm.adapter.config_head(c),
                     tail = algorithm.adapter.config_tail(c);
  for (const auto& [key, value] : head.items()) j[key] = value;
  j["planned_trials"] = algorithm.planned_trials(c);
  j["robot"] = platform_of(c).robot_settings_json(c.robot);
  if (c.robot_address)
    j["remote_robot"] = {{"address", *c.robot_address}, {"session", c.robot_session}};
  if (c.own_robot) j["own_robot"] = {{"name", *c.own_robot}};
  for (const auto& [key, value] : tail.items()) j[key] = value;
  return j;
}

namespace detail {

std::string config_text(const AdaptConfig& c) {
  return config_json(c).dump(2) + "\n";
}

}  // namespace detail

AdaptConfig config_from_json(const json& j, const std::string& what) {
  const core::FieldReader r(j, what);
  if (!j.is_object()) throw core::InputError(fmt::format("{} is not a JSON object", what));
  AdaptConfig c;
  c.algorithm = r.get<std::string>("algorithm");
  const Algorithm* algorithm = nullptr;
  try {
    algorithm = &find_algorithm(c.algorithm);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{} is a run of '{}': tres adapt cannot resume it ({})",
                                       what, c.algorithm, e.what()));
  }
  const int format = r.get<int>("format");
  if (format != kRunFormat && format != 1)
    throw core::InputError(
        fmt::format("{} has format {}; this tres ({}) reads run directories of formats 1 to {}",
                    what, format, kVersion, kRunFormat));
  // Format 1 was written before platforms, by the hexapod's program.
  std::optional<platforms::DescriptionFile> file;
  if (j.contains("platform_file"))
    file = platforms::DescriptionFile{r.get<std::string>("platform_file.path"),
                                      r.get<std::string>("platform_file.fingerprint")};
  try {
    c.platform = platforms::reopen(
        format == 1 ? std::string(platforms::kDefaultPlatform) : r.get<std::string>("platform"),
        file);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: {}", what, e.what()));
  }
  const platform::Platform& platform = *c.platform;
  c.damage_given = r.get<std::string>("damage_given");
  try {
    c.damage = platform.damage_from_json(r.get<json>("damage_json"));
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: field 'damage_json': {}", what, e.what()));
  }
  if (c.damage.text != r.get<std::string>("damage"))
    throw core::InputError(fmt::format("{}: fields 'damage' and 'damage_json' disagree", what));
  c.seed = r.get<std::uint64_t>("seed");
  c.sensor_seed = r.get<std::uint64_t>("sensor_seed");
  // Runs written before --budget existed were T-Resilience runs, whose budget is "tests".
  c.budget = j.contains("budget") ? r.get<std::string>("budget") : std::string(kDefaultBudget);
  try {
    check_budget(c.budget);
    c.settings = algorithm->read_config(r, c);
  } catch (const core::InputError& e) {
    if (std::string(e.what()).starts_with(what)) throw;
    throw core::InputError(fmt::format("{}: {}", what, e.what()));
  }
  c.robot = platform.read_robot_settings(r.get<json>("robot"), what);
  if (j.contains("remote_robot")) {
    c.robot_address = r.get<std::string>("remote_robot.address");
    c.robot_session = r.get<std::string>("remote_robot.session");
  }
  if (j.contains("own_robot")) c.own_robot = r.get<std::string>("own_robot.name");
  return c;
}

namespace detail {

AdaptConfig read_run_directory(const fs::path& dir) {
  if (core::path_kind(dir, "--resume") != core::PathKind::directory)
    throw core::InputError(fmt::format("--resume '{}': there is no such directory", dir.string()));
  const fs::path config = dir / kConfigFile;
  if (core::path_kind(config, "--resume") == core::PathKind::missing)
    throw core::InputError(
        fmt::format("--resume '{}' is not a tres adapt run directory: it has no {}", dir.string(),
                    kConfigFile));
  if (core::path_kind(dir / kResultFile, "--resume") != core::PathKind::missing)
    throw core::InputError(
        fmt::format("--resume '{}': this run is finished ({} exists); start a new run instead",
                    dir.string(), kResultFile));
  AdaptConfig read =
      config_from_json(core::read_json_file(config.string(), "run configuration"), config.string());
  if (const std::size_t trials = planned_trials(read); trials > kMaxTrials)
    throw core::InputError(
        fmt::format("--resume '{}': its {} plans {} robot trials; at most {} "
                    "are allowed",
                    dir.string(), kConfigFile, trials, kMaxTrials));
  return read;
}

}  // namespace detail

}  // namespace tres::harness
