#include "adaptation/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"

namespace tres::adaptation {
namespace {

using Json = nlohmann::json;

core::InputError line_error(const std::filesystem::path& path, std::size_t number,
                            const std::string& what) {
  return core::InputError(fmt::format("{} line {}: {}", path.string(), number, what));
}

// What one entry of each journal is, for messages.
constexpr const char* noun(const JournalEntry*) {
  return "trial";
}
constexpr const char* noun(const ActionJournalEntry*) {
  return "action";
}

// One line as a JSON object whose "trial_id" is its line number.
Json parse_object(const std::string& line, const std::filesystem::path& path, std::size_t number,
                  const char* noun) {
  if (line.find_first_not_of(" \t\r") == std::string::npos)
    throw line_error(path, number, fmt::format("empty line (every line must be one {})", noun));
  Json json;
  try {
    // A journal line nests 2 deep; the limit keeps a hostile one from overflowing the stack.
    json = core::parse_json(line, "the line", {.max_depth = 16, .max_bytes = 16u << 20});
  } catch (const core::JsonError& e) {
    const std::string syntax = "is not valid JSON: ";
    const std::string& problem = e.problem();
    throw line_error(path, number,
                     problem.starts_with(syntax)
                         ? fmt::format("not JSON ({})", problem.substr(syntax.size()))
                         : fmt::format("not JSON (it {})", problem));
  }
  if (!json.is_object()) throw line_error(path, number, "not a JSON object");
  const auto id = json.find("trial_id");
  if (id == json.end()) throw line_error(path, number, "no 'trial_id' field");
  if (!id->is_number_unsigned())
    throw line_error(path, number, "'trial_id' is not a positive integer");
  if (id->get<std::uint64_t>() != number)
    throw line_error(path, number,
                     fmt::format("'trial_id' is {}, expected {} ({}s are numbered 1, 2, ... "
                                 "in order)",
                                 id->get<std::uint64_t>(), number, noun));
  return json;
}

// The fields of one parsed line, each checked for its type.
class LineFields {
 public:
  LineFields(const Json& json, const std::filesystem::path& path, std::size_t number)
      : json_(json), path_(path), number_(number) {}
  const Json& operator[](const char* name) const {
    const auto it = json_.find(name);
    if (it == json_.end()) throw bad(fmt::format("no '{}' field", name));
    return *it;
  }
  core::InputError bad(const std::string& what) const { return line_error(path_, number_, what); }
  std::string text(const char* name) const {
    const Json& value = (*this)[name];
    if (!value.is_string()) throw bad(fmt::format("'{}' is not a string", name));
    return value.get<std::string>();
  }
  // Optional: a journal written before robots reported attitude has none.
  std::optional<Attitude> attitude() const {
    const auto it = json_.find("attitude");
    if (it == json_.end() || it->is_null()) return std::nullopt;
    Attitude a;
    for (auto [name, value] :
         {std::pair{"forward", &a.forward}, std::pair{"left", &a.left}, std::pair{"up", &a.up}}) {
      if (!it->is_object() || !it->contains(name) || !(*it)[name].is_number())
        throw bad(fmt::format("'attitude' has no number '{}'", name));
      *value = (*it)[name].get<double>();
    }
    return a;
  }
  double duration() const {
    const Json& value = (*this)["duration"];
    if (!value.is_number() || !(value.get<double>() >= 0))
      throw bad("'duration' is not a number >= 0");
    return value.get<double>();
  }

 private:
  const Json& json_;
  const std::filesystem::path& path_;
  std::size_t number_;
};

void parse_entry(const LineFields& fields, JournalEntry& entry) {
  const Json& parameters = fields["parameters"];
  if (!parameters.is_array()) throw fields.bad("'parameters' is not an array");
  for (const auto& value : parameters) {
    if (!value.is_number()) throw fields.bad("'parameters' holds something that is not a number");
    entry.parameters.push_back(value.get<double>());
  }
  const Json& performance = fields["performance"];
  if (performance.is_number())
    entry.measurement.performance = performance.get<double>();
  else if (!performance.is_null())
    throw fields.bad("'performance' is neither a number nor null");
  entry.measurement.lost_reason = fields.text("lost_reason");
  entry.measurement.duration = fields.duration();
  entry.measurement.attitude = fields.attitude();
}

void parse_entry(const LineFields& fields, ActionJournalEntry& entry) {
  const Json& action = fields["action"];
  if (!action.is_number_unsigned()) throw fields.bad("'action' is not an integer >= 0");
  entry.action = action.get<std::size_t>();
  const Json& orientation = fields["orientation"];
  if (orientation.is_object()) {
    for (const char* name : {"roll", "pitch"})
      if (!orientation.contains(name) || !orientation[name].is_number())
        throw fields.bad(fmt::format("'orientation' has no number '{}'", name));
    entry.measurement.orientation =
        Orientation{orientation["roll"].get<double>(), orientation["pitch"].get<double>()};
  } else if (!orientation.is_null()) {
    throw fields.bad("'orientation' is neither an object nor null");
  }
  entry.measurement.failure = fields.text("failure");
  entry.measurement.duration = fields.duration();
}

// A journal's lines checked against its chain (JournalChain). A line's own fields are checked
// first, so a broken line is reported as such rather than as a checksum that does not match.
class ChainCheck {
 public:
  ChainCheck(JournalChain& chain, const std::filesystem::path& path) : chain_(chain), path_(path) {}
  void follow(const Json& line, std::size_t number) {
    if (problem_) return;
    if (number == 1 && !line.contains("config") && !line.contains("chain")) {
      problem_ = core::InputError(fmt::format(
          "{} was written by a release of tres whose journal lines carried no checksums, so this "
          "one cannot tell whether it was edited: finish the run with the release that started "
          "it, or start it again",
          path_.string()));
      return;
    }
    if (const auto why = chain_.follow(line)) problem_ = line_error(path_, number, *why);
  }
  // Throws the first line that did not match, if any.
  void finish() const {
    if (problem_) throw *problem_;
  }

 private:
  JournalChain& chain_;
  const std::filesystem::path& path_;
  std::optional<core::InputError> problem_;
};

// The entries of the journal at `path`; `chain` is moved past its last line.
template <class Entry>
std::vector<Entry> read_entries(const std::filesystem::path& path, JournalChain* chain) {
  const char* what = noun(static_cast<const Entry*>(nullptr));
  std::vector<Entry> entries;
  std::optional<ChainCheck> check;
  if (chain) check.emplace(*chain, path);
  if (!core::path_exists(path)) return entries;
  const std::string text = core::read_input_file(path, "the journal", core::kMaxJournalBytes);
  std::size_t start = 0, number = 0;
  while (start < text.size()) {
    ++number;
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos)
      throw core::InputError(fmt::format(
          "{} line {} is incomplete (the file does not end with a newline): the run was "
          "probably stopped while writing it. Delete that last line (e.g. sed -i '$d' {}) and "
          "resume; that {} will be run again",
          path.string(), number, path.string(), what));
    const Json json = parse_object(text.substr(start, end - start), path, number, what);
    Entry entry;
    entry.trial_id = number;
    parse_entry(LineFields(json, path, number), entry);
    if (check) check->follow(json, number);
    entries.push_back(std::move(entry));
    start = end + 1;
  }
  if (check) check->finish();
  return entries;
}

// 64-bit FNV-1a of `text`, in hex.
std::string checksum(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

// The chain after a line whose content (without "chain") is `line`.
std::string link(const std::string& previous, Json line) {
  line.erase("chain");
  return checksum(previous + '\n' + line.dump());
}

std::string finish_line(nlohmann::ordered_json json, const std::string& time) {
  if (!time.empty()) json["time"] = time;
  return json.dump();
}

// Measurements a robot must not be allowed to journal: they would not read back.
bool unwritable(const Measurement& m) {
  return (m.performance && !std::isfinite(*m.performance)) || !std::isfinite(m.duration) ||
         m.duration < 0;
}
bool unwritable(const ActionMeasurement& m) {
  return (m.orientation &&
          !(std::isfinite(m.orientation->roll) && std::isfinite(m.orientation->pitch))) ||
         !std::isfinite(m.duration) || m.duration < 0;
}

}  // namespace

JournalChain::JournalChain(std::string_view tie) : config_(checksum(tie)), previous_(config_) {}

std::string JournalChain::seal(const std::string& line) {
  nlohmann::ordered_json sealed = nlohmann::ordered_json::parse(line);
  sealed["config"] = config_;
  previous_ = link(previous_, Json::parse(sealed.dump()));  // Json: keys in one order
  sealed["chain"] = previous_;
  return sealed.dump();
}

std::optional<std::string> JournalChain::follow(const Json& line) {
  const auto config = line.find("config");
  const auto chain = line.find("chain");
  if (config == line.end() || chain == line.end() || !config->is_string() || !chain->is_string())
    return "it has no checksums ('config' and 'chain' strings): it was not written by this "
           "journal, or it was edited";
  if (*config != config_)
    return fmt::format(
        "it was recorded for another configuration (checksum {}; this run's is {}): the "
        "journal belongs to another run, or the run's configuration changed since its trials "
        "were recorded. Restore it, or start a new run",
        config->get<std::string>(), config_);
  std::string expected = link(previous_, line);
  if (*chain != expected)
    return "its checksum does not match its content: this line was edited, or lines were "
           "moved. Restore the file, or start a new run";
  previous_ = std::move(expected);
  return std::nullopt;
}

std::vector<JournalEntry> read_journal(const std::filesystem::path& path, std::string_view tie) {
  JournalChain chain(tie);
  return read_entries<JournalEntry>(path, &chain);
}
std::vector<JournalEntry> read_finished_journal(const std::filesystem::path& path) {
  return read_entries<JournalEntry>(path, nullptr);
}
std::vector<ActionJournalEntry> read_action_journal(const std::filesystem::path& path,
                                                    std::string_view tie) {
  JournalChain chain(tie);
  return read_entries<ActionJournalEntry>(path, &chain);
}

std::string journal_line(const JournalEntry& entry, const std::string& time) {
  nlohmann::ordered_json json;
  json["trial_id"] = entry.trial_id;
  json["parameters"] = entry.parameters;
  json["performance"] = entry.measurement.performance
                            ? nlohmann::ordered_json(*entry.measurement.performance)
                            : nlohmann::ordered_json();
  json["lost_reason"] = entry.measurement.lost_reason;
  json["duration"] = entry.measurement.duration;
  if (const std::optional<Attitude>& a = entry.measurement.attitude)
    json["attitude"] = attitude_json(*a);
  return finish_line(std::move(json), time);
}

nlohmann::ordered_json attitude_json(const Attitude& a) {
  return {{"forward", a.forward}, {"left", a.left}, {"up", a.up}};
}

std::string journal_line(const ActionJournalEntry& entry, const std::string& time) {
  nlohmann::ordered_json json;
  json["trial_id"] = entry.trial_id;
  json["action"] = entry.action;
  const std::optional<Orientation>& o = entry.measurement.orientation;
  json["orientation"] =
      o ? nlohmann::ordered_json{{"roll", o->roll}, {"pitch", o->pitch}} : nlohmann::ordered_json();
  json["failure"] = entry.measurement.failure;
  json["duration"] = entry.measurement.duration;
  return finish_line(std::move(json), time);
}

LineAppender::LineAppender(const std::filesystem::path& path, bool truncate, bool sync)
    : path_(path), sync_(sync) {
  const bool existed = std::filesystem::exists(path);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (truncate ? O_TRUNC : 0),
               0644);
  if (fd_ < 0) throw std::runtime_error(core::system_error_text("cannot open", path));
  if (!existed && sync) {
    // The new name is in the folder's data: sync it too, or a crash could lose the file.
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
    const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }
}

LineAppender::~LineAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void LineAppender::append(const std::string& line) {
  const std::string text = line + '\n';
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(core::system_error_text("cannot write to", path_));
    }
    written += static_cast<std::size_t>(n);
  }
  if (sync_ && ::fsync(fd_) != 0)
    throw std::runtime_error(core::system_error_text("cannot sync", path_));
}

template <class Entry>
JournalFile<Entry>::JournalFile(std::filesystem::path path, std::string_view tie)
    : path_(std::move(path)), chain_(tie) {
  // Read first: a journal that cannot be read is refused before anything touches it.
  {
    JournalChain check(tie);
    read_entries<Entry>(path_, &check);
  }
  appender_ = std::make_unique<LineAppender>(path_, /*truncate=*/false, /*sync=*/true);
  if (::flock(appender_->fd(), LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK)
      throw core::InputError(
          fmt::format("the journal '{}' is in use by another process", path_.string()));
    throw std::runtime_error(core::system_error_text("cannot lock", path_));
  }
  // Read again under the lock: another process may have appended in between.
  entries_ = read_entries<Entry>(path_, &chain_);
  opened_with_ = entries_.size();
}

template <class Entry>
JournalFile<Entry>::~JournalFile() = default;

template <class Entry>
const Entry* JournalFile<Entry>::replay(std::uint64_t trial_id) {
  if (trial_id == 0 || trial_id > entries_.size() + 1)
    throw std::invalid_argument(fmt::format(
        "{0} {1} asked of the journal '{2}', which holds {0}s 1 to {3}: {0}s must "
        "be asked in order 1, 2, ...",
        noun(static_cast<const Entry*>(nullptr)), trial_id, path_.string(), entries_.size()));
  if (trial_id > entries_.size()) return nullptr;
  ++replayed_;
  return &entries_[trial_id - 1];
}

template <class Entry>
void JournalFile<Entry>::record(Entry entry) {
  if (unwritable(entry.measurement))
    throw std::runtime_error(
        fmt::format("{} {}: the robot reported a non-finite measurement or a bad duration; "
                    "nothing was journaled",
                    noun(&entry), entry.trial_id));
  appender_->append(chain_.seal(journal_line(entry, core::utc_timestamp())));
  entries_.push_back(std::move(entry));
  ++recorded_;
}

template class JournalFile<JournalEntry>;
template class JournalFile<ActionJournalEntry>;

JournaledRobot::JournaledRobot(Robot& inner, std::filesystem::path path, std::string_view tie)
    : inner_(&inner), file_(std::move(path), tie) {}

Measurement JournaledRobot::trial(std::span<const double> parameters, std::uint64_t trial_id) {
  if (const JournalEntry* entry = file_.replay(trial_id)) {
    if (!std::equal(parameters.begin(), parameters.end(), entry->parameters.begin(),
                    entry->parameters.end()))
      throw core::InputError(
          fmt::format("trial {} in {} was for another controller: this journal belongs to "
                      "another run",
                      trial_id, file_.path().string()));
    return entry->measurement;
  }
  const Measurement measurement = inner_->trial(parameters, trial_id);
  file_.record({trial_id, Parameters(parameters.begin(), parameters.end()), measurement});
  return measurement;
}

JournaledActionRobot::JournaledActionRobot(ActionRobot& inner, std::filesystem::path path,
                                           std::string_view tie)
    : inner_(&inner), file_(std::move(path), tie) {}

ActionMeasurement JournaledActionRobot::act(std::size_t action, std::uint64_t trial_id) {
  if (const ActionJournalEntry* entry = file_.replay(trial_id)) {
    if (entry->action != action)
      throw core::InputError(
          fmt::format("line {} of {} is action {}, but this run asks for action {} there: this "
                      "journal belongs to another run",
                      trial_id, file_.path().string(), entry->action, action));
    return entry->measurement;
  }
  const ActionMeasurement measurement = inner_->act(action, trial_id);
  file_.record({trial_id, action, measurement});
  return measurement;
}

}  // namespace tres::adaptation
