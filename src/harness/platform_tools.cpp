#include "harness/platform_tools.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"
#include "core/thread_cap.hpp"
#include "harness/adapt.hpp"
#include "platforms/platforms.hpp"
#include "stats/descriptive.hpp"

namespace tres::harness {
namespace {

using nlohmann::json;

adaptation::Parameters list_of(const platform::Platform& platform, const std::string& text) {
  adaptation::Parameters p;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    // Every comma separates two numbers: "0,...,1," is refused, not read as one number fewer.
    if (item.find_first_not_of(" \t") == std::string::npos)
      throw core::InputError(
          fmt::format("--controller: parameter {} is empty (two commas in a row, or one at an "
                      "end?); give {} numbers separated by commas",
                      p.size(), platform.parameter_count()));
    const std::optional<double> value = core::parse_number(item);
    if (!value)
      throw core::InputError(
          fmt::format("--controller: parameter {} is '{}', not a decimal number; give reference, "
                      "random:SEED, FILE.json or {} numbers separated by commas",
                      p.size(), item.substr(0, 40), platform.parameter_count()));
    p.push_back(*value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return p;
}

platform::Damage damage_of(const platform::Platform& platform, const std::string& text) {
  try {
    return platform.parse_damage(text);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("--damage '{}': {}", text, e.what()));
  }
}

platform::RobotSpec spec_of(const platform::Platform& platform, const platform::Damage& damage,
                            std::uint64_t seed) {
  return {damage, sensor_seed_for(seed), platform.robot_settings()};
}

std::string distance(const std::optional<double>& d) {
  return d ? fmt::format("{:+.3f} m", *d) : "none (the simulation diverged)";
}

json attitude_or_null(const std::optional<adaptation::Attitude>& a) {
  return a ? json(adaptation::attitude_json(*a)) : json();
}

// Which way a trial went, so that a description's forward axis can be checked on its
// reference gait.
std::string direction(double displacement) {
  return displacement >= 0 ? "forward (along the platform's forward axis)"
                           : "backward (against the platform's forward axis: if the robot walked "
                             "the way it faces, that axis has the other sign)";
}

void print_table(const platform::Platform& platform, const PlatformEvalOptions& o, std::FILE* out) {
  const adaptation::Parameters gait = platform.reference_controller();
  const json settings = platform.self_model_settings();
  std::vector<std::pair<std::string, platform::Damage>> cases = {
      {"none", platform.parse_damage("none")}};
  for (const platform::NamedCase& c : platform.named_cases()) cases.push_back({c.name, c.damage});
  json rows = json::array();
  if (!o.json)
    fmt::print(out,
               "Reference controller of {}, one trial each: the self-model with each case's "
               "damage put in (the exact model the harness compares with; the algorithms' "
               "self-model stays undamaged) and the damaged simulated robot (ground truth and "
               "on-board estimate).\n{:<16} {:<28} {:>13} {:>13} {:>10}\n",
               platform.name(), "case", "damage", "damaged model", "ground truth", "estimate");
  for (const auto& [name, damage] : cases) {
    const auto prediction = platform.self_model(settings, damage)->predict(gait);
    const platform::TrueTrial truth =
        platform.true_trial(spec_of(platform, damage, o.seed), gait, 0);
    rows.push_back(
        {{"case", name},
         {"damage", damage.text},
         {"self_model_displacement", prediction ? json(prediction->performance) : json()},
         {"true_displacement", truth.displacement ? json(*truth.displacement) : json()},
         {"displacement", truth.estimate ? json(*truth.estimate) : json()}});
    if (!o.json)
      fmt::print(out, "{:<16} {:<28} {:>13} {:>13} {:>10}\n", name, damage.text.substr(0, 28),
                 prediction ? fmt::format("{:+.3f}", prediction->performance) : "diverged",
                 truth.displacement ? fmt::format("{:+.3f}", *truth.displacement) : "diverged",
                 truth.estimate ? fmt::format("{:+.3f}", *truth.estimate) : "lost");
  }
  if (o.json) fmt::print(out, "{}\n", json{{"platform", platform.name()}, {"cases", rows}}.dump());
}

}  // namespace

adaptation::Parameters random_parameters(std::size_t parameter_count, int levels,
                                         std::uint64_t seed) {
  core::Rng rng(seed);
  adaptation::Parameters p(parameter_count);
  for (double& v : p)
    v = static_cast<double>(rng.below(static_cast<std::uint64_t>(levels))) / (levels - 1);
  return p;
}

adaptation::Parameters platform_controller(const platform::Platform& platform,
                                           const std::string& text) {
  adaptation::Parameters p;
  if (text == "reference") {
    p = platform.reference_controller();
  } else if (text.starts_with("random:")) {
    const auto seed = core::parse_integer<std::uint64_t>(text.substr(7));
    if (!seed)
      throw core::InputError(
          fmt::format("--controller '{}': random:SEED takes a whole number >= 0", text));
    p = random_parameters(platform.parameter_count(), platform.levels(), *seed);
  } else if (text.ends_with(".json")) {
    const json j = core::read_json_file(text, "controller file");
    const json& list = j.is_object() && j.contains("controller") ? j["controller"] : j;
    if (!list.is_array())
      throw core::InputError(fmt::format(
          "controller file '{}' is neither a list of numbers nor {{\"controller\": [...]}}", text));
    for (const json& v : list) {
      if (!v.is_number())
        throw core::InputError(fmt::format("controller file '{}': not a list of numbers", text));
      p.push_back(v.get<double>());
    }
  } else {
    p = list_of(platform, text);
  }
  platform.check_controller(p);
  return p;
}

std::string controller_syntax(const platform::Platform& platform) {
  const std::size_t n = platform.parameter_count();
  return fmt::format("reference | random:SEED | FILE.json | \"c0,...,c{}\" ({} numbers in [0, 1])",
                     n - 1, n);
}

PlatformHelp platform_help(const std::string& name) {
  const platforms::Choice choice = platforms::choose(name);
  PlatformHelp help{controller_syntax(*choice), choice->damage_syntax(), ""};
  for (const platform::NamedCase& c : choice->named_cases())
    help.cases += (help.cases.empty() ? "" : ", ") + c.name;
  return help;
}

void print_attitude(const std::optional<adaptation::Attitude>& a, std::FILE* out) {
  if (a)
    fmt::print(
        out, "  mean attitude   up in the body's axes: forward {:+.3f}, left {:+.3f}, up {:+.3f}\n",
        a->forward, a->left, a->up);
}

void eval_on_platform(const PlatformEvalOptions& o, std::FILE* out) {
  const platforms::Choice choice = platforms::choose(o.platform);
  const platform::Platform& platform = *choice;
  if (o.table) return print_table(platform, o, out);
  const adaptation::Parameters p = platform_controller(platform, o.controller);
  const platform::Damage damage = damage_of(platform, o.damage);
  if (o.on == "self-model") {
    if (damage.text != "none")
      throw core::InputError(
          "--damage applies to the robot only: the self-model the algorithms use is always the "
          "undamaged robot (use --on robot; --table gives the reference controller on the "
          "self-model with each damage case put in)");
    const auto prediction = platform.self_model(platform.self_model_settings())->predict(p);
    if (!prediction)
      throw std::runtime_error("the self-model's simulation diverged; there is no displacement");
    if (o.json) {
      fmt::print(out, "{}\n",
                 json{{"on", "self-model"},
                      {"platform", platform.name()},
                      {"displacement", prediction->performance},
                      {"descriptor", prediction->descriptor},
                      {"attitude", attitude_or_null(prediction->attitude)},
                      {"controller", p}}
                     .dump());
      return;
    }
    fmt::print(out, "self-model of {} (undamaged), controller {}\n", platform.name(),
               platform.controller_text(p));
    fmt::print(out, "  displacement    {:+.3f} m in {} s, {}\n", prediction->performance,
               platform.trial_duration(), direction(prediction->performance));
    fmt::print(out, "  descriptor      {}, {:.2f} of them 1\n", platform.descriptor_text(),
               stats::mean(prediction->descriptor));
    print_attitude(prediction->attitude, out);
    return;
  }
  const platform::RobotSpec spec = spec_of(platform, damage, o.seed);
  const adaptation::Measurement reading = platform.simulated_robot(spec).robot->trial(p, 0);
  const platform::TrueTrial truth = platform.true_trial(spec, p, 0);
  if (o.json) {
    json trajectory = json::array();
    for (const platform::Pose& pose : truth.trajectory)
      trajectory.push_back({pose.x, pose.y, pose.yaw});
    json j = {{"on", "robot"},
              {"platform", platform.name()},
              {"damage", damage.text},
              {"displacement", reading.performance ? json(*reading.performance) : json()},
              {"true_displacement", truth.displacement ? json(*truth.displacement) : json()},
              {"trajectory", trajectory},
              {"duration", reading.duration},
              {"attitude", attitude_or_null(reading.attitude)},
              {"controller", p}};
    if (!reading.performance) j["lost_reason"] = reading.lost_reason;
    fmt::print(out, "{}\n", j.dump());
    return;
  }
  fmt::print(out, "{}, damage {}, controller {}\n", platform.simulated_robot_name(), damage.text,
             platform.controller_text(p));
  if (reading.performance)
    fmt::print(out, "  estimate        {:+.3f} m (on-board)\n", *reading.performance);
  else
    fmt::print(out, "  estimate        lost ({})\n", reading.lost_reason);
  print_attitude(reading.attitude, out);
  fmt::print(out, "  ground truth    {}{}\n", distance(truth.displacement),
             truth.displacement ? ", " + direction(*truth.displacement) : "");
  if (!truth.trajectory.empty())
    fmt::print(out, "  final pose      x {:+.3f} m  y {:+.3f} m  yaw {:.0f} deg\n",
               truth.trajectory.back().x, truth.trajectory.back().y,
               truth.trajectory.back().yaw * 180 / 3.141592653589793);
}

void render_on_platform(const PlatformEvalOptions& o, const std::string& directory,
                        std::FILE* out) {
  const platforms::Choice choice = platforms::choose(o.platform);
  const platform::Platform& platform = *choice;
  const platform::Renderer* renderer = platform.renderer();
  if (!renderer)
    throw core::InputError(fmt::format("the {} platform draws no trials", platform.name()));
  namespace fs = std::filesystem;
  const fs::path target(directory);
  std::string extension = target.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  // FILE.mp4 or FILE.png: that one file; anything else is a directory for both.
  const bool one_file = extension == ".mp4" || extension == ".png";
  if (!one_file && !extension.empty() && !fs::is_directory(target))
    throw core::InputError(fmt::format(
        "--out '{}': give FILE.mp4 (the two trials side by side), FILE.png (a strip of frames of "
        "each) or a directory for both",
        directory));
  const adaptation::Parameters p = platform_controller(platform, o.controller);
  const platform::RobotSpec spec = spec_of(platform, damage_of(platform, o.damage), o.seed);
  if (!one_file) {
    fs::create_directories(target);
    for (const fs::path& file : renderer->render_comparison(target, spec, p))
      fmt::print(out, "wrote {}\n", file.string());
    return;
  }
  // The platform draws both into a directory: a scratch one beside the file, then the one kept.
  const fs::path parent = fs::absolute(target).parent_path();
  if (!fs::is_directory(parent))
    throw core::InputError(
        fmt::format("--out '{}': directory '{}' does not exist", directory, parent.string()));
  const fs::path scratch = parent / fmt::format(".{}.partial", target.filename().string());
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  bool kept = false;
  try {
    for (const fs::path& file : renderer->render_comparison(scratch, spec, p))
      if (file.extension() == extension) {
        fs::rename(file, target);
        kept = true;
      }
  } catch (...) {
    fs::remove_all(scratch);
    throw;
  }
  fs::remove_all(scratch);
  if (!kept)
    throw std::runtime_error(
        fmt::format("the {} platform drew no {} file", platform.name(), extension));
  fmt::print(out, "wrote {}\n", target.string());
}

void reality_gap_on_platform(const RealityGapOptions& o, std::FILE* out) {
  if (o.controllers < 3)
    throw core::InputError(fmt::format("--controllers must be at least 3 (got {})", o.controllers));
  const platforms::Choice choice = platforms::choose(o.platform);
  const platform::Platform& platform = *choice;
  const core::ThreadCap cap(o.threads);
  const auto model = platform.self_model(platform.self_model_settings());
  const platform::RobotSpec spec = spec_of(platform, platform.parse_damage("none"), o.seed);
  const std::size_t n = static_cast<std::size_t>(o.controllers);
  std::vector<std::optional<double>> self(n), robot(n);
  std::vector<bool> tracked(n);
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const adaptation::Parameters p = random_parameters(
        platform.parameter_count(), platform.levels(), core::derive_seed(o.seed, i));
    if (const auto prediction = model->predict(p)) self[i] = prediction->performance;
    const platform::TrueTrial truth = platform.true_trial(spec, p, i);
    robot[i] = truth.displacement;
    tracked[i] = truth.estimate.has_value();
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<double> a, b, upright_a, upright_b;
  double abs_diff = 0;
  int diverged = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!self[i] || !robot[i]) {
      ++diverged;
      continue;
    }
    a.push_back(*self[i]);
    b.push_back(*robot[i]);
    abs_diff += std::abs(*self[i] - *robot[i]);
    if (tracked[i]) {
      upright_a.push_back(*self[i]);
      upright_b.push_back(*robot[i]);
    }
  }
  if (a.size() < 3) throw std::runtime_error("fewer than 3 random controllers ran on both");
  fmt::print(out,
             "Reality gap of {}: the self-model against the undamaged simulated robot (ground "
             "truth), {} random controllers (seed {}), {:.1f} s\n",
             platform.name(), n, o.seed, seconds);
  fmt::print(out, "  correlation          {:.3f} (all {} that ran on both)\n", stats::pearson(a, b),
             a.size());
  if (upright_a.size() >= 3)
    fmt::print(out, "  correlation upright  {:.3f} ({} the robot's sensors kept tracking)\n",
               stats::pearson(upright_a, upright_b), upright_a.size());
  fmt::print(out, "  mean |difference|    {:.3f} m; diverged in one or the other: {}\n",
             abs_diff / a.size(), diverged);
}

}  // namespace tres::harness
