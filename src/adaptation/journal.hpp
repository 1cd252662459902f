#pragma once
// A robot whose trials are journaled: every trial run on the real robot is appended to a
// `trials.jsonl` file (one JSON object per line) and forced to disk before the algorithm sees
// its result, so a run stopped at any point (Ctrl-C, power cut) can be resumed. A deterministic
// algorithm restarted with the same seed asks for the same trials in the same order; those
// already in the journal are answered from it without touching the robot.
//
// Line format (other fields, e.g. added by a harness, are ignored when reading):
//   {"trial_id": 1, "parameters": [0.25, ...], "performance": 0.31 | null,
//    "lost_reason": "", "duration": 13.0, "time": "2025-01-31T12:00:00Z"}
// trial_id runs 1, 2, ... n from the first line. Generic: nothing here knows what a
// parameter or a performance means.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "adaptation/robot.hpp"

namespace tres::adaptation {

struct JournalEntry {
  std::uint64_t trial_id = 0;
  Parameters parameters;
  Measurement measurement;
};

// Reads a whole journal (a missing file is an empty journal). Throws core::InputError naming
// the file, the line and what is wrong: not JSON, a missing or mistyped field, ids not
// 1..n in order, or a last line cut short (no newline at its end: written when the run was
// stopped; the message says to delete it). Never modifies the file.
std::vector<JournalEntry> read_journal(const std::filesystem::path& path);

// The journal line of one entry, without the newline; `time` is written when not empty.
std::string journal_line(const JournalEntry& entry, const std::string& time = {});

// Appends whole lines to a file with one write() each, so a process killed between two
// appends leaves only whole lines; optionally fsyncs after each line.
class LineAppender {
 public:
  // Creates the file when missing (and fsyncs its folder so the new name survives a crash);
  // `truncate` empties it first.
  LineAppender(const std::filesystem::path& path, bool truncate, bool sync);
  ~LineAppender();
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;

  // Writes `line` and a newline; throws std::runtime_error on failure.
  void append(const std::string& line);
  const std::filesystem::path& path() const { return path_; }
  int fd() const { return fd_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool sync_ = false;
};

class JournaledRobot : public Robot {
 public:
  // Reads the journal at `path` (see read_journal) and takes an exclusive lock on it, so two
  // processes never append to one journal; throws core::InputError when another holds it.
  JournaledRobot(Robot& inner, std::filesystem::path path);
  ~JournaledRobot() override;

  // A trial the journal holds is answered from it, after checking it was for exactly these
  // parameters (core::InputError otherwise: the journal belongs to another run); the next new
  // id (journal size + 1) runs on the inner robot and is on disk before this returns. Any
  // other id is a std::invalid_argument: trials are journaled in order, without gaps.
  Measurement trial(std::span<const double> parameters, std::uint64_t trial_id) override;

  std::size_t replayed() const { return replayed_; }        // trials answered from the journal
  std::size_t recorded() const { return recorded_; }        // trials run on the robot and appended
  std::size_t opened_with() const { return opened_with_; }  // journal size when opened
  const std::vector<JournalEntry>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  Robot* inner_;
  std::filesystem::path path_;
  std::vector<JournalEntry> entries_;
  std::size_t opened_with_ = 0, replayed_ = 0, recorded_ = 0;
  std::unique_ptr<LineAppender> appender_;  // holds the lock
};

}  // namespace tres::adaptation
