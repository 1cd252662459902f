#include "app/adapt.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_invoke.h>

#include "adaptation/journal.hpp"
#include "app/hexapod_bindings.hpp"
#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"

#ifndef TRES_VERSION
#define TRES_VERSION "unknown"
#endif

namespace tres::app {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------
// Presets and options

resilience::Params preset_params(const std::string& preset) {
  if (preset == "paper") return resilience::Params{};  // the paper's section 4.3
  if (preset == "quick") {
    // About a minute on two cores, still 25 + 1 trials (measured: README, "tres adapt").
    resilience::Params p;
    p.population = 40;
    p.generations = 200;
    p.transfer_every = 8;
    return p;
  }
  throw core::InputError(
      fmt::format("--preset '{}' is not a preset: use one of {}", preset, kPresetNames));
}

namespace {

// Stream names under the run's seed: the sensor noise must not share the algorithm's.
constexpr std::uint64_t kSensorStream = 0x5e5507;

constexpr const char* kConfigFile = "config.json";
constexpr const char* kTrialsFile = "trials.jsonl";
constexpr const char* kTransfersFile = "transfers.jsonl";
constexpr const char* kGenerationsFile = "generations.csv";
constexpr const char* kParetoFile = "pareto.json";
constexpr const char* kResultFile = "result.json";
constexpr const char* kGenerationsHeader =
    "generation,trials,best_self_performance,best_predicted_discrepancy,evaluations,cache_hits,"
    "elapsed_s";

std::size_t positive_option(const std::optional<long long>& value, std::size_t preset,
                            const char* option, long long minimum) {
  if (!value) return preset;
  if (*value < minimum)
    throw core::InputError(fmt::format("{} must be at least {} (got {})", option, minimum, *value));
  return static_cast<std::size_t>(*value);
}

bool empty_directory(const fs::path& path) {
  return fs::is_directory(path) && fs::directory_iterator(path) == fs::directory_iterator();
}

}  // namespace

AdaptConfig new_run_config(const AdaptOptions& o) {
  if (!o.damage)
    throw core::InputError(
        "--damage is required for a new run (e.g. --damage C), or continue one with --resume DIR");
  AdaptConfig config;
  config.damage_given = *o.damage;
  try {
    config.damage = hexapod::parse_damage(*o.damage);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("--damage '{}': {}", *o.damage, e.what()));
  }
  config.seed = o.seed.value_or(1);
  config.sensor_seed = core::derive_seed(config.seed, kSensorStream);
  config.preset = o.preset.value_or("paper");
  config.params = preset_params(config.preset);
  config.params.population =
      positive_option(o.population, config.params.population, "--population", 4);
  config.params.generations =
      positive_option(o.generations, config.params.generations, "--generations", 1);
  config.params.transfer_every =
      positive_option(o.transfer_every, config.params.transfer_every, "--transfer-every", 1);
  if (config.params.transfer_every > config.params.generations)
    throw core::InputError(fmt::format(
        "--transfer-every ({}) must not exceed --generations ({}): there would be no transfer "
        "during the run",
        config.params.transfer_every, config.params.generations));
  if (o.reset_time) {
    if (!std::isfinite(*o.reset_time) || *o.reset_time < 0)
      throw core::InputError(
          fmt::format("--reset-time must be a number of seconds >= 0 (got {})", *o.reset_time));
    config.sensors.reset_time = *o.reset_time;
  }
  resilience::validate(config.params);
  return config;
}

ordered_json config_json(const AdaptConfig& c) {
  ordered_json j;
  j["format"] = kRunFormat;
  j["algorithm"] = kAlgorithm;
  j["tres_version"] = TRES_VERSION;
  j["damage"] = hexapod::to_string(c.damage);
  j["damage_json"] = hexapod::to_json(c.damage);
  j["damage_given"] = c.damage_given;
  j["seed"] = c.seed;
  j["sensor_seed"] = c.sensor_seed;
  j["preset"] = c.preset;
  j["params"] = {{"population", c.params.population},
                 {"generations", c.params.generations},
                 {"transfer_every", c.params.transfer_every},
                 {"levels", c.params.levels},
                 {"mutation_probability", c.params.mutation_probability},
                 {"transferable_threshold", c.params.transferable_threshold}};
  j["planned_trials"] = resilience::planned_trials(c.params);
  j["robot"] = {{"engine", "ode"},
                {"reset_time", c.sensors.reset_time},
                {"sensors",
                 {{"noise_sd", c.sensors.noise_sd},
                  {"relative_noise_sd", c.sensors.relative_noise_sd},
                  {"lost_tilt", c.sensors.lost_tilt}}},
                {"physics",
                 {{"timestep", c.physics.timestep},
                  {"contact_slip", c.physics.contact_slip},
                  {"contact_erp", c.physics.contact_erp},
                  {"contact_cfm", c.physics.contact_cfm},
                  {"world_erp", c.physics.world_erp},
                  {"world_cfm", c.physics.world_cfm}}}};
  j["self_model"] = {{"engine", "mujoco"},
                     {"timestep", c.self_model.timestep},
                     {"servo_velocity_gain", c.self_model.servo_velocity_gain}};
  j["regression"] = {{"type", "linear-nu-svr"},
                     {"descriptor", "foot contacts, 6 x 100"},
                     {"nu", c.regression.nu},
                     {"c", c.regression.c},
                     {"tolerance", c.regression.tolerance},
                     {"cache_mb", c.regression.cache_mb},
                     {"shrinking", c.regression.shrinking}};
  return j;
}

namespace {

std::string config_text(const AdaptConfig& c) {
  return config_json(c).dump(2) + "\n";
}

// Reads dotted fields ("params.population") of a JSON object, naming the file and the field
// when one is missing or of the wrong type.
class ConfigReader {
 public:
  ConfigReader(const json& root, std::string what) : root_(root), what_(std::move(what)) {}

  template <class T>
  T get(const std::string& dotted) const {
    const json* node = &root_;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = dotted.find('.', start);
      const std::string key = dotted.substr(start, dot - start);
      if (!node->is_object() || !node->contains(key)) throw bad(dotted, "missing");
      node = &(*node)[key];
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    try {
      if constexpr (std::is_same_v<T, json>) {
        return *node;
      } else if constexpr (std::is_same_v<T, std::string>) {
        if (!node->is_string()) throw bad(dotted, "not a string");
        return node->get<std::string>();
      } else if constexpr (std::is_same_v<T, bool>) {
        if (!node->is_boolean()) throw bad(dotted, "not true or false");
        return node->get<bool>();
      } else if constexpr (std::is_integral_v<T>) {
        if (std::is_unsigned_v<T> ? !node->is_number_unsigned() : !node->is_number_integer())
          throw bad(dotted,
                    std::is_unsigned_v<T> ? "not a whole number >= 0" : "not a whole number");
        return node->get<T>();
      } else {
        if (!node->is_number()) throw bad(dotted, "not a number");
        return node->get<T>();
      }
    } catch (const json::exception& e) {
      throw bad(dotted, e.what());
    }
  }

 private:
  core::InputError bad(const std::string& field, const std::string& why) const {
    return core::InputError(fmt::format("{}: field '{}' is {}", what_, field, why));
  }
  const json& root_;
  std::string what_;
};

}  // namespace

AdaptConfig config_from_json(const json& j, const std::string& what) {
  const ConfigReader r(j, what);
  if (!j.is_object()) throw core::InputError(fmt::format("{} is not a JSON object", what));
  const std::string algorithm = r.get<std::string>("algorithm");
  if (algorithm != kAlgorithm)
    throw core::InputError(
        fmt::format("{} is a run of '{}', not of {}: tres adapt cannot resume it", what, algorithm,
                    kAlgorithm));
  const int format = r.get<int>("format");
  if (format != kRunFormat)
    throw core::InputError(
        fmt::format("{} has format {}; this tres ({}) reads run directories of format {} only",
                    what, format, TRES_VERSION, kRunFormat));
  AdaptConfig c;
  c.damage_given = r.get<std::string>("damage_given");
  try {
    c.damage = hexapod::damage_from_json(r.get<json>("damage_json"));
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: field 'damage_json': {}", what, e.what()));
  }
  if (hexapod::to_string(c.damage) != r.get<std::string>("damage"))
    throw core::InputError(fmt::format("{}: fields 'damage' and 'damage_json' disagree", what));
  c.seed = r.get<std::uint64_t>("seed");
  c.sensor_seed = r.get<std::uint64_t>("sensor_seed");
  c.preset = r.get<std::string>("preset");
  c.params.population = r.get<std::size_t>("params.population");
  c.params.generations = r.get<std::size_t>("params.generations");
  c.params.transfer_every = r.get<std::size_t>("params.transfer_every");
  c.params.levels = r.get<int>("params.levels");
  c.params.mutation_probability = r.get<double>("params.mutation_probability");
  c.params.transferable_threshold = r.get<double>("params.transferable_threshold");
  try {
    resilience::validate(c.params);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: {}", what, e.what()));
  }
  c.sensors.reset_time = r.get<double>("robot.reset_time");
  c.sensors.noise_sd = r.get<double>("robot.sensors.noise_sd");
  c.sensors.relative_noise_sd = r.get<double>("robot.sensors.relative_noise_sd");
  c.sensors.lost_tilt = r.get<double>("robot.sensors.lost_tilt");
  c.physics.timestep = r.get<double>("robot.physics.timestep");
  c.physics.contact_slip = r.get<double>("robot.physics.contact_slip");
  c.physics.contact_erp = r.get<double>("robot.physics.contact_erp");
  c.physics.contact_cfm = r.get<double>("robot.physics.contact_cfm");
  c.physics.world_erp = r.get<double>("robot.physics.world_erp");
  c.physics.world_cfm = r.get<double>("robot.physics.world_cfm");
  c.self_model.timestep = r.get<double>("self_model.timestep");
  c.self_model.servo_velocity_gain = r.get<double>("self_model.servo_velocity_gain");
  c.regression.nu = r.get<double>("regression.nu");
  c.regression.c = r.get<double>("regression.c");
  c.regression.tolerance = r.get<double>("regression.tolerance");
  c.regression.cache_mb = r.get<double>("regression.cache_mb");
  c.regression.shrinking = r.get<bool>("regression.shrinking");
  return c;
}

namespace {

// ---------------------------------------------------------------------------------------
// Files

// While alive, SIGINT, SIGTERM and SIGHUP wait: a file being replaced is never left half
// done by Ctrl-C. The signal is delivered (default action) when the guard ends.
class DeferSignals {
 public:
  DeferSignals() {
    pending_ = 0;
    struct sigaction deferring {};
    deferring.sa_handler = [](int signal) { pending_ = signal; };
    sigemptyset(&deferring.sa_mask);
    for (std::size_t i = 0; i < kSignals.size(); ++i)
      sigaction(kSignals[i], &deferring, &previous_[i]);
  }
  ~DeferSignals() {
    for (std::size_t i = 0; i < kSignals.size(); ++i)
      sigaction(kSignals[i], &previous_[i], nullptr);
    if (pending_) std::raise(pending_);
  }
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  static inline volatile std::sig_atomic_t pending_ = 0;
  std::array<struct sigaction, 3> previous_{};
};

void sync_directory(const fs::path& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_atomically(const fs::path& path, const std::string& text) {
  const DeferSignals defer;
  fs::path temporary = path;
  temporary += ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(core::system_error_text("cannot create", temporary));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      throw std::runtime_error(core::system_error_text("cannot write", temporary));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw std::runtime_error(core::system_error_text("cannot write", temporary));
  if (::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error(core::system_error_text("cannot rename to", path));
  sync_directory(path.has_parent_path() ? path.parent_path() : fs::path("."));
}

namespace {

// A file derived from the run (generations.csv, transfers.jsonl): regenerated from scratch
// by every session. Lines wait in memory until commit(), then the file is replaced in one
// step and later lines are appended. A resumed run commits once the journal has confirmed
// that it belongs to this run, so a refused directory keeps its files byte for byte.
class DerivedFile {
 public:
  DerivedFile(fs::path path, std::optional<std::string> header) : path_(std::move(path)) {
    if (header) pending_ += *header + '\n';
  }
  void add(const std::string& line) {
    if (appender_)
      appender_->append(line);
    else
      pending_ += line + '\n';
  }
  void commit() {
    if (appender_) return;
    write_atomically(path_, pending_);
    pending_.clear();
    appender_ = std::make_unique<adaptation::LineAppender>(path_, false, false);
  }
  bool committed() const { return appender_ != nullptr; }

 private:
  fs::path path_;
  std::string pending_;
  std::unique_ptr<adaptation::LineAppender> appender_;
};

// The damage as the user wrote it, usable in a file name ("lose:1+lose:5" -> "lose_1+lose_5").
std::string file_name_part(const std::string& damage) {
  std::string text = damage.ends_with(".json") ? fs::path(damage).stem().string() : damage;
  for (char& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '+' &&
        c != '_')
      c = '_';
  if (text.size() > 60) text.resize(60);
  if (text.empty() || text.front() == '.' || text.front() == '-') text = "_" + text;
  return text;
}

fs::path create_run_directory(const AdaptOptions& o, const AdaptConfig& config) {
  if (o.out) {
    const fs::path dir = *o.out;
    if (fs::exists(dir)) {
      if (!empty_directory(dir))
        throw core::InputError(fmt::format(
            "--out '{}' exists and is not an empty directory: choose a new one, or continue "
            "that run with --resume",
            dir.string()));
    } else {
      std::error_code error;
      fs::create_directories(dir, error);
      if (error)
        throw core::InputError(
            fmt::format("--out '{}': cannot create it ({})", dir.string(), error.message()));
    }
    return dir;
  }
  const std::string base = fmt::format("runs/{}-{}-{}", file_name_part(config.damage_given),
                                       config.seed, core::timestamp("%Y%m%d-%H%M%S", false));
  fs::create_directories("runs");
  for (int attempt = 1;; ++attempt) {
    const fs::path dir = attempt == 1 ? base : fmt::format("{}-{}", base, attempt);
    if (fs::create_directory(dir)) return dir;
  }
}

AdaptConfig read_run_directory(const fs::path& dir) {
  if (!fs::is_directory(dir))
    throw core::InputError(fmt::format("--resume '{}': there is no such directory", dir.string()));
  const fs::path config = dir / kConfigFile;
  if (!fs::exists(config))
    throw core::InputError(
        fmt::format("--resume '{}' is not a tres adapt run directory: it has no {}", dir.string(),
                    kConfigFile));
  if (fs::exists(dir / kResultFile))
    throw core::InputError(
        fmt::format("--resume '{}': this run is finished ({} exists); start a new run instead",
                    dir.string(), kResultFile));
  return config_from_json(core::read_json_file(config.string(), "run configuration"),
                          config.string());
}

// ---------------------------------------------------------------------------------------
// The robot as the harness wraps it

// Wall time spent in robot trials, to tell the algorithm's own computing from the robot's.
class TimedRobot final : public adaptation::Robot {
 public:
  explicit TimedRobot(adaptation::Robot& inner) : inner_(&inner) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    const auto start = std::chrono::steady_clock::now();
    adaptation::Measurement m = inner_->trial(parameters, trial_id);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return m;
  }
  double seconds() const { return seconds_; }

 private:
  adaptation::Robot* inner_;
  double seconds_ = 0;
};

// ---------------------------------------------------------------------------------------
// Progress and the derived files

json optional_json(const std::optional<double>& value) {
  return value ? json(*value) : json();
}

// Controller in short form: each parameter as its level (0..levels-1), legs joined by '-'
// ("4242-0202-..."), or the numbers when a value is off the grid.
std::string short_form(const adaptation::Parameters& p, int levels) {
  std::string text;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double level = p[i] * (levels - 1);
    if (std::abs(level - std::round(level)) > 1e-9 || levels > 10)
      return fmt::format("{:.2f}", fmt::join(p, ","));
    if (i > 0 && i % 4 == 0) text += '-';
    text += static_cast<char>('0' + static_cast<int>(std::lround(level)));
  }
  return text;
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

class Harness final : public resilience::Observer {
 public:
  Harness(const AdaptConfig& config, const fs::path& dir, const adaptation::JournaledRobot& journal,
          std::FILE* out)
      : config_(config),
        journal_(journal),
        out_(out),
        tty_(out && ::isatty(::fileno(out))),
        planned_(resilience::planned_trials(config.params)),
        generations_(dir / kGenerationsFile, std::string(kGenerationsHeader)),
        transfers_(dir / kTransfersFile, std::nullopt),
        start_(std::chrono::steady_clock::now()) {
    // Nothing to confirm in an empty journal: regenerate at once.
    if (journal.opened_with() == 0) commit();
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
    line["controller"] = t.parameters;
    line["self_performance"] = t.self_performance;
    line["predicted_discrepancy"] = optional_json(t.predicted_discrepancy);
    line["performance"] = optional_json(t.measurement.performance);
    line["lost_reason"] = t.measurement.lost_reason;
    line["discrepancy"] = optional_json(t.discrepancy);
    line["final_choice"] = t.final_choice;
    transfers_.add(line.dump());
    // The journal has now confirmed every trial it held: this is the run it belongs to.
    if (t.trial_id >= journal_.opened_with()) commit();
    if (!out_) return;
    const bool replayed = t.trial_id <= journal_.opened_with();
    std::string text =
        fmt::format("{} {:>2}/{} gen {:>4}  {}  F_self {:+.3f}", t.final_choice ? "final" : "trial",
                    t.trial_id, planned_, t.generation,
                    short_form(t.parameters, config_.params.levels), t.self_performance);
    text += t.predicted_discrepancy ? fmt::format("  predicted {:.3f}", *t.predicted_discrepancy)
                                    : std::string("  predicted -");
    if (t.measurement.performance)
      text += fmt::format("  estimate {:+.3f}  discrepancy {:.3f}", *t.measurement.performance,
                          *t.discrepancy);
    else
      text += fmt::format("  lost: {}", t.measurement.lost_reason);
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

  // Ends the progress line on a terminal.
  void finish_line() {
    if (out_ && tty_ && drawn_) fmt::print(out_, "\n");
    drawn_ = false;
  }

  void commit() {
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

  const AdaptConfig& config_;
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

// ---------------------------------------------------------------------------------------
// The run

struct GroundTruth {
  std::optional<double> chosen, reference;  // empty when the physics diverged
  std::optional<double> chosen_estimate;    // the re-run's on-board reading
};

std::optional<double> true_distance(const hexapod::GroundTruthLog& log) {
  const auto* rollout = std::get_if<hexapod::Rollout>(&log.last().outcome);
  return rollout ? std::optional(rollout->x_displacement) : std::nullopt;
}

// Only the harness reads ground truth, after the algorithm has finished. The chosen controller
// runs again on a fresh robot with the same damage, sensor seed and trial id: the ODE physics
// is deterministic (dWorldStep, a world per trial), so this is exactly what its trial did, and
// its reading equals the journaled one. The reference gait runs on another fresh robot.
GroundTruth ground_truth(const AdaptConfig& c, const adaptation::Parameters& chosen,
                         std::uint64_t chosen_trial) {
  GroundTruth truth;
  tbb::parallel_invoke(
      [&] {
        hexapod::GroundTruthLog log;
        hexapod::SimulatedRobot robot(hexapod::paper_hexapod(), c.damage, c.sensor_seed, log,
                                      c.sensors, c.physics);
        truth.chosen_estimate = robot.run(to_controller(chosen), chosen_trial).displacement;
        truth.chosen = true_distance(log);
      },
      [&] {
        hexapod::GroundTruthLog log;
        hexapod::SimulatedRobot robot(hexapod::paper_hexapod(), c.damage, c.sensor_seed, log,
                                      c.sensors, c.physics);
        robot.run(hexapod::reference_gait(), 0);
        truth.reference = true_distance(log);
      });
  return truth;
}

std::string metres(const std::optional<double>& value) {
  return value ? fmt::format("{:+.3f} m", *value) : std::string("none");
}

void print_header(std::FILE* out, const AdaptConfig& config, const fs::path& dir, bool resuming,
                  std::size_t journaled) {
  if (!out) return;
  const std::size_t planned = resilience::planned_trials(config.params);
  fmt::print(out, "tres adapt: T-Resilience, damage {} ({}), seed {}, preset {}\n",
             hexapod::to_string(config.damage), config.damage_given, config.seed, config.preset);
  fmt::print(out,
             "  population {}, {} generations, a robot trial every {} generations: {} trials "
             "({} + the final choice)\n",
             config.params.population, config.params.generations, config.params.transfer_every,
             planned, planned - 1);
  fmt::print(out, "  run directory {}\n", dir.string());
  if (resuming)
    fmt::print(out, "  resuming: {} trials of the journal are replayed, the robot runs the rest\n",
               journaled);
  std::fflush(out);
}

ordered_json result_json(const AdaptConfig& config, const resilience::Result& result,
                         const GroundTruth& truth, double compute_seconds, double wall_seconds) {
  const std::size_t planned = resilience::planned_trials(config.params);
  const resilience::Transfer& best = result.transfers.at(result.best_trial - 1);
  const resilience::Transfer& final_transfer = result.transfers.back();
  ordered_json r;
  r["algorithm"] = kAlgorithm;
  r["damage"] = hexapod::to_string(config.damage);
  r["seed"] = config.seed;
  r["preset"] = config.preset;
  r["population"] = config.params.population;
  r["generations"] = config.params.generations;
  r["transfer_every"] = config.params.transfer_every;
  r["trials"] = result.transfers.size();
  r["planned_trials"] = planned;
  r["robot_time_s"] = result.robot_time;
  r["controller"] = result.best;
  r["best_trial"] = result.best_trial;
  r["self_performance"] = best.self_performance;
  r["measured_displacement"] = optional_json(result.best_measured);
  r["true_displacement"] = optional_json(truth.chosen);
  r["reference_true_displacement"] = optional_json(truth.reference);
  r["final_choice"] = {
      {"trial_id", final_transfer.trial_id},
      {"controller", final_transfer.parameters},
      {"self_performance", final_transfer.self_performance},
      {"predicted_discrepancy", optional_json(final_transfer.predicted_discrepancy)},
      {"measured_displacement", optional_json(final_transfer.measurement.performance)}};
  r["pareto_size"] = result.pareto.size();
  r["evaluations"] = result.evaluations;
  r["cache_hits"] = result.cache_hits;
  r["tres_version"] = TRES_VERSION;
  r["compute_time_s"] = compute_seconds;
  r["wall_time_s"] = wall_seconds;
  r["finished"] = core::utc_timestamp();
  return r;
}

void print_summary(std::FILE* out, const AdaptConfig& config, const resilience::Result& result,
                   const GroundTruth& truth, std::size_t replayed, double compute_seconds,
                   const fs::path& dir) {
  if (!out) return;
  fmt::print(out, "\nchosen controller  {}  (trial {} of {}: {})\n",
             hexapod::to_string(to_controller(result.best)), result.best_trial,
             result.transfers.size(), short_form(result.best, config.params.levels));
  fmt::print(out, "  estimate         {}  (on-board)\n", metres(result.best_measured));
  fmt::print(out, "  ground truth     {}\n", metres(truth.chosen));
  fmt::print(out, "reference gait on the damaged robot: {} (ground truth)\n",
             metres(truth.reference));
  fmt::print(out,
             "trials {} ({} from the journal), robot time {:.0f} s ({}), compute time {:.1f} s\n",
             result.transfers.size(), replayed, result.robot_time, clock_text(result.robot_time),
             compute_seconds);
  fmt::print(out, "run directory {}\n", dir.string());
  std::fflush(out);
}

ordered_json pareto_json(const resilience::Result& result) {
  ordered_json pareto = ordered_json::array();
  for (const resilience::ParetoEntry& e : result.pareto)
    pareto.push_back({{"controller", e.parameters},
                      {"self_performance", e.self_performance},
                      {"predicted_discrepancy", optional_json(e.predicted_discrepancy)}});
  return pareto;
}

AdaptOutcome execute(const fs::path& dir, const AdaptConfig& config, bool resuming,
                     const AdaptHooks& hooks) {
  const auto session_start = std::chrono::steady_clock::now();
  std::FILE* out = hooks.progress;
  const std::size_t planned = resilience::planned_trials(config.params);

  const hexapod::MujocoHexapod model(hexapod::paper_hexapod(), {}, config.self_model);
  const HexapodSelfModel self_model(model);
  // The trials' ground truth stays here, unread: the algorithm gets only `hexapod_robot`.
  hexapod::GroundTruthLog unread_truth;
  hexapod::SimulatedRobot simulated(hexapod::paper_hexapod(), config.damage, config.sensor_seed,
                                    unread_truth, config.sensors, config.physics);
  HexapodRobot hexapod_robot(simulated);
  TimedRobot timed(hexapod_robot);
  std::unique_ptr<adaptation::Robot> decorated;
  if (hooks.decorate_robot) decorated = hooks.decorate_robot(timed);
  adaptation::JournaledRobot journal(decorated ? *decorated : timed, dir / kTrialsFile);
  regression::LinearNuSvr regression(config.regression);
  Harness harness(config, dir, journal, out);

  print_header(out, config, dir, resuming, journal.opened_with());

  const auto algorithm_start = std::chrono::steady_clock::now();
  resilience::Result result;
  try {
    result = resilience::run(config.params, self_model, journal, regression, config.seed, &harness);
  } catch (const core::InputError&) {
    harness.finish_line();
    throw;
  } catch (const std::exception& e) {
    harness.finish_line();
    throw std::runtime_error(fmt::format(
        "{}\nthe run stopped after {} of {} trials; they are in {}. Continue it with: tres adapt "
        "--resume {}",
        e.what(), journal.entries().size(), planned, (dir / kTrialsFile).string(), dir.string()));
  }
  harness.finish_line();
  const double algorithm_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - algorithm_start).count();
  if (journal.replayed() < journal.opened_with())
    throw core::InputError(fmt::format(
        "{} holds {} trials but this run made only {}: the journal belongs to another run",
        (dir / kTrialsFile).string(), journal.opened_with(), result.transfers.size()));
  harness.commit();

  const GroundTruth truth = ground_truth(config, result.best, result.best_trial);
  const resilience::Transfer& best = result.transfers.at(result.best_trial - 1);
  if (truth.chosen_estimate != best.measurement.performance)
    fmt::print(stderr,
               "tres: warning: running trial {} again gave the estimate {} instead of the "
               "journaled {}: the robot is not what this run's journal was recorded on\n",
               result.best_trial, metres(truth.chosen_estimate),
               metres(best.measurement.performance));

  write_atomically(dir / kParetoFile, pareto_json(result).dump(2) + "\n");

  const double compute_seconds = algorithm_seconds - timed.seconds();
  const ordered_json r = result_json(
      config, result, truth, compute_seconds,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count());
  write_atomically(dir / kResultFile, r.dump(2) + "\n");

  print_summary(out, config, result, truth, journal.replayed(), compute_seconds, dir);
  return {dir, json::parse(r.dump()), journal.replayed(), journal.recorded()};
}

}  // namespace

AdaptOutcome run_adapt(const AdaptOptions& o, const AdaptHooks& hooks) {
  if (o.threads < 0)
    throw core::InputError(
        fmt::format("--threads must be 0 (all cores) or a positive number (got {})", o.threads));
  AdaptConfig config;
  fs::path dir;
  const bool resuming = o.resume.has_value();
  if (resuming) {
    std::vector<std::string> given;
    if (o.damage) given.push_back("--damage");
    if (o.seed) given.push_back("--seed");
    if (o.preset) given.push_back("--preset");
    if (o.population) given.push_back("--population");
    if (o.generations) given.push_back("--generations");
    if (o.transfer_every) given.push_back("--transfer-every");
    if (o.reset_time) given.push_back("--reset-time");
    if (o.out) given.push_back("--out");
    if (!given.empty())
      throw core::InputError(fmt::format(
          "--resume takes the run's configuration from {}/{}: {} cannot be given with it",
          *o.resume, kConfigFile, fmt::join(given, ", ")));
    dir = *o.resume;
    config = read_run_directory(dir);
    const json written = core::read_json_file((dir / kConfigFile).string(), "run configuration");
    if (written.value("tres_version", std::string()) != TRES_VERSION && hooks.progress)
      fmt::print(stderr, "tres: warning: this run was started by tres {}, this is tres {}\n",
                 written.value("tres_version", std::string("?")), TRES_VERSION);
  } else {
    config = new_run_config(o);
    dir = create_run_directory(o, config);
    write_atomically(dir / kConfigFile, config_text(config));
  }
  std::unique_ptr<tbb::global_control> limit;
  if (o.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(o.threads));
  return execute(dir, config, resuming, hooks);
}

}  // namespace tres::app
