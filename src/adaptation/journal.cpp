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
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/clock.hpp"
#include "core/error.hpp"

namespace tres::adaptation {
namespace {

JournalEntry parse_line(const std::string& line, const std::filesystem::path& path,
                        std::size_t number) {
  auto bad = [&](const std::string& what) {
    return core::InputError(fmt::format("{} line {}: {}", path.string(), number, what));
  };
  if (line.find_first_not_of(" \t\r") == std::string::npos)
    throw bad("empty line (every line must be one trial)");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("not JSON ({})", e.what()));
  }
  if (!json.is_object()) throw bad("not a JSON object");
  auto field = [&](const char* name) -> const nlohmann::json& {
    const auto it = json.find(name);
    if (it == json.end()) throw bad(fmt::format("no '{}' field", name));
    return *it;
  };

  JournalEntry entry;
  const nlohmann::json& id = field("trial_id");
  if (!id.is_number_unsigned()) throw bad("'trial_id' is not a positive integer");
  entry.trial_id = id.get<std::uint64_t>();
  if (entry.trial_id != number)
    throw bad(fmt::format("'trial_id' is {}, expected {} (trials are numbered 1, 2, ... in order)",
                          entry.trial_id, number));

  const nlohmann::json& parameters = field("parameters");
  if (!parameters.is_array()) throw bad("'parameters' is not an array");
  for (const auto& value : parameters) {
    if (!value.is_number()) throw bad("'parameters' holds something that is not a number");
    entry.parameters.push_back(value.get<double>());
  }

  const nlohmann::json& performance = field("performance");
  if (performance.is_number())
    entry.measurement.performance = performance.get<double>();
  else if (!performance.is_null())
    throw bad("'performance' is neither a number nor null");

  const nlohmann::json& lost_reason = field("lost_reason");
  if (!lost_reason.is_string()) throw bad("'lost_reason' is not a string");
  entry.measurement.lost_reason = lost_reason.get<std::string>();

  const nlohmann::json& duration = field("duration");
  if (!duration.is_number() || !(duration.get<double>() >= 0))
    throw bad("'duration' is not a number >= 0");
  entry.measurement.duration = duration.get<double>();
  return entry;
}

}  // namespace

std::vector<JournalEntry> read_journal(const std::filesystem::path& path) {
  std::vector<JournalEntry> entries;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    if (!std::filesystem::exists(path)) return entries;
    throw core::InputError(core::system_error_text("cannot read the journal", path));
  }
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::size_t start = 0, number = 0;
  while (start < text.size()) {
    ++number;
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos)
      throw core::InputError(fmt::format(
          "{} line {} is incomplete (the file does not end with a newline): the run was "
          "probably stopped while writing it. Delete that last line (e.g. sed -i '$d' {}) and "
          "resume; that trial will be run again",
          path.string(), number, path.string()));
    entries.push_back(parse_line(text.substr(start, end - start), path, number));
    start = end + 1;
  }
  return entries;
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
  if (!time.empty()) json["time"] = time;
  return json.dump();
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

JournaledRobot::JournaledRobot(Robot& inner, std::filesystem::path path)
    : inner_(&inner), path_(std::move(path)) {
  // Read first: a journal that cannot be read is refused before anything touches it.
  entries_ = read_journal(path_);
  opened_with_ = entries_.size();
  appender_ = std::make_unique<LineAppender>(path_, /*truncate=*/false, /*sync=*/true);
  if (::flock(appender_->fd(), LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK)
      throw core::InputError(
          fmt::format("the journal '{}' is in use by another process", path_.string()));
    throw std::runtime_error(core::system_error_text("cannot lock", path_));
  }
  // Read again under the lock: another process may have appended in between.
  entries_ = read_journal(path_);
  opened_with_ = entries_.size();
}

JournaledRobot::~JournaledRobot() = default;

Measurement JournaledRobot::trial(std::span<const double> parameters, std::uint64_t trial_id) {
  if (trial_id == 0 || trial_id > entries_.size() + 1)
    throw std::invalid_argument(
        fmt::format("trial {} asked of the journal '{}', which holds trials 1 to {}: trials must "
                    "be asked in order 1, 2, ...",
                    trial_id, path_.string(), entries_.size()));
  if (trial_id <= entries_.size()) {
    const JournalEntry& entry = entries_[trial_id - 1];
    if (!std::equal(parameters.begin(), parameters.end(), entry.parameters.begin(),
                    entry.parameters.end()))
      throw core::InputError(
          fmt::format("trial {} in {} was for another controller: this journal belongs to "
                      "another run",
                      trial_id, path_.string()));
    ++replayed_;
    return entry.measurement;
  }
  Measurement measurement = inner_->trial(parameters, trial_id);
  if ((measurement.performance && !std::isfinite(*measurement.performance)) ||
      !std::isfinite(measurement.duration) || measurement.duration < 0)
    throw std::runtime_error(
        fmt::format("trial {}: the robot reported a non-finite performance or a bad duration; "
                    "nothing was journaled",
                    trial_id));
  JournalEntry entry{trial_id, Parameters(parameters.begin(), parameters.end()), measurement};
  appender_->append(journal_line(entry, core::utc_timestamp()));
  entries_.push_back(std::move(entry));
  ++recorded_;
  return measurement;
}

}  // namespace tres::adaptation
