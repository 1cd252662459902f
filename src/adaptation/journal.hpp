#pragma once
// A robot whose trials are journaled: every trial run on the real robot is appended to a
// `trials.jsonl` file (one JSON object per line) and forced to disk before the algorithm sees
// its result (and every action of an ActionRobot to its own file, `actions.jsonl`), so a run
// stopped at any point (Ctrl-C, power cut) can be resumed. A deterministic algorithm restarted with
// the same seed asks for the same trials in the same order; those already in the journal are
// answered from it without touching the robot.
//
// Line format (other fields, e.g. added by a harness, are ignored when reading):
//   {"trial_id": 1, "parameters": [0.25, ...], "performance": 0.31 | null,
//    "lost_reason": "", "duration": 13.0,
//    "attitude": {"forward": 0.01, "left": -0.02, "up": 0.99}   (when the robot reported one),
//    "time": "2025-01-31T12:00:00Z"}
// trial_id runs 1, 2, ... n from the first line. Generic: nothing here knows what a
// parameter or a performance means.
//
// Every line also carries "config" and "chain" (JournalChain below), so that an edited,
// reordered or removed line, or a journal continued under another configuration, is refused
// when the journal is opened.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"

namespace tres::adaptation {

struct JournalEntry {
  std::uint64_t trial_id = 0;
  Parameters parameters;
  Measurement measurement;
};

// One action of an ActionRobot, as `actions.jsonl` holds it:
//   {"trial_id": 1, "action": 17, "orientation": {"roll": 0.01, "pitch": -0.2} | null,
//    "failure": "", "duration": 2.5, "time": "2025-01-31T12:00:00Z"}
struct ActionJournalEntry {
  std::uint64_t trial_id = 0;
  std::size_t action = 0;
  ActionMeasurement measurement;
};

// The checksums that let a journal detect edits, as a database's log does. Each line carries
// "config", a hash of the text the journal is tied to (the harness ties it to the run's
// configuration, canonicalized: config.json reindented or with CRLF ends is the same), and
// "chain", a hash of the previous line's chain and of this line's content (its JSON without
// "chain", canonicalized). A line edited, reordered or removed from the middle, or a journal
// continued under another configuration, then no longer matches. This protects against
// accidents and edits, not against an adversary who recomputes the chain: the hash (FNV-1a,
// 64 bits) has no secret.
class JournalChain {
 public:
  explicit JournalChain(std::string_view tie);
  // The next line: `line`, a JSON object's text without "config" and "chain", with both.
  std::string seal(const std::string& line);
  // Why `line` (the next line, parsed) does not continue the chain, or nothing; when it does,
  // the chain moves past it.
  std::optional<std::string> follow(const nlohmann::json& line);

 private:
  std::string config_, previous_;
};

// Read a whole journal (a missing file is an empty journal) tied to `tie` (JournalChain).
// Throw core::InputError naming the file, the line and what is wrong: not JSON, a missing or
// mistyped field, ids not 1..n in order, a checksum that does not match (the line, a line
// before it or the configuration changed; a journal written before lines carried checksums),
// or a last line cut short (no newline at its end: written when the run was stopped; the
// message says to delete it). Never modify the file.
std::vector<JournalEntry> read_journal(const std::filesystem::path& path, std::string_view tie);
std::vector<ActionJournalEntry> read_action_journal(const std::filesystem::path& path,
                                                    std::string_view tie);
// A finished run's journal, for readers that never append to it (a report): each line's fields
// checked as above, its checksums not, so runs written before lines carried them are read too.
std::vector<JournalEntry> read_finished_journal(const std::filesystem::path& path);

// The journal line of one entry, without the newline and without checksums (JournalChain::seal
// adds them); `time` is written when not empty.
std::string journal_line(const JournalEntry& entry, const std::string& time = {});
// An attitude as journals, the robot protocol and `tres eval --json` write it:
// {"forward": 0.01, "left": -0.02, "up": 0.99}.
nlohmann::ordered_json attitude_json(const Attitude& attitude);
std::string journal_line(const ActionJournalEntry& entry, const std::string& time = {});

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

// The journal file of one run, entries 1..n in order: what both journaled robots below keep.
// Opening reads it (see read_journal) and takes an exclusive lock, so two processes never
// append to one journal; core::InputError when another holds it.
template <class Entry>
class JournalFile {
 public:
  JournalFile(std::filesystem::path path, std::string_view tie);
  ~JournalFile();
  // The journaled entry of `trial_id`, counted as replayed; nullptr when `trial_id` is the
  // next new one. Any other id is a std::invalid_argument: entries come in order, no gaps.
  const Entry* replay(std::uint64_t trial_id);
  // Appends the next new entry and forces it to disk.
  void record(Entry entry);

  std::size_t replayed() const { return replayed_; }        // answered from the journal
  std::size_t recorded() const { return recorded_; }        // run on the robot and appended
  std::size_t opened_with() const { return opened_with_; }  // journal size when opened
  const std::vector<Entry>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<Entry> entries_;
  std::size_t opened_with_ = 0, replayed_ = 0, recorded_ = 0;
  JournalChain chain_;                      // past the last line
  std::unique_ptr<LineAppender> appender_;  // holds the lock
};
extern template class JournalFile<JournalEntry>;
extern template class JournalFile<ActionJournalEntry>;

class JournaledRobot : public Robot {
 public:
  // Opens the journal at `path`, tied to `tie` (see JournalFile, JournalChain).
  JournaledRobot(Robot& inner, std::filesystem::path path, std::string_view tie);

  // A trial the journal holds is answered from it, after checking it was for exactly these
  // parameters (core::InputError otherwise: the journal belongs to another run); the next new
  // id (journal size + 1) runs on the inner robot and is on disk before this returns.
  Measurement trial(std::span<const double> parameters, std::uint64_t trial_id) override;

  std::size_t replayed() const { return file_.replayed(); }
  std::size_t recorded() const { return file_.recorded(); }
  std::size_t opened_with() const { return file_.opened_with(); }
  const std::vector<JournalEntry>& entries() const { return file_.entries(); }
  const std::filesystem::path& path() const { return file_.path(); }

 private:
  Robot* inner_;
  JournalFile<JournalEntry> file_;
};

// The same for the actions of an ActionRobot: an action the journal holds is answered from
// it (after checking it is the same action), the next one runs and is on disk first.
class JournaledActionRobot : public ActionRobot {
 public:
  JournaledActionRobot(ActionRobot& inner, std::filesystem::path path, std::string_view tie);
  std::size_t action_count() const override { return inner_->action_count(); }
  ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override;

  std::size_t replayed() const { return file_.replayed(); }
  std::size_t recorded() const { return file_.recorded(); }
  std::size_t opened_with() const { return file_.opened_with(); }
  const std::vector<ActionJournalEntry>& entries() const { return file_.entries(); }
  const std::filesystem::path& path() const { return file_.path(); }

 private:
  ActionRobot* inner_;
  JournalFile<ActionJournalEntry> file_;
};

}  // namespace tres::adaptation
