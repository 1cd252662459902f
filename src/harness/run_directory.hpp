#pragma once
// The run directory's files: written whole or not at all (write_atomically), regenerated files
// committed once a resumed run is confirmed (DerivedFile), a new directory named after the
// run.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/error.hpp"

namespace tres::harness {

// Writes `path` whole or not at all: a temporary file, synced, renamed over it; Ctrl-C waits
// until it is done.
void write_atomically(const std::filesystem::path& path, const std::string& text);

bool empty_directory(const std::filesystem::path& path);

// The damage (or any text) as the user wrote it, usable in a file name
// ("lose:1+lose:5" -> "lose_1+lose_5").
std::string file_name_part(const std::string& text);

// `out` when given (new, or an empty directory: core::InputError otherwise, naming --out);
// else a new directory runs/BASE, runs/BASE-2, ...
std::filesystem::path create_run_directory(const std::optional<std::string>& out,
                                           const std::string& base);

// A file derived from the run (generations.csv, transfers.jsonl): regenerated from scratch
// by every session. Lines wait in memory until commit(), then the file is replaced in one
// step and later lines are appended. A resumed run commits once the journal has confirmed
// that it belongs to this run, so a refused directory keeps its files byte for byte.
class DerivedFile {
 public:
  DerivedFile(std::filesystem::path path, std::optional<std::string> header)
      : path_(std::move(path)) {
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
  std::filesystem::path path_;
  std::string pending_;
  std::unique_ptr<adaptation::LineAppender> appender_;
};

}  // namespace tres::harness
