#pragma once
// The run directory's files: written whole or not at all (write_atomically), regenerated files
// committed once a resumed run is confirmed (DerivedFile), a new directory named after the
// run, and a reader of config.json's dotted fields that names the file and the bad field.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/error.hpp"

namespace tres::app {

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

// Reads dotted fields ("params.population") of a JSON object, naming the file and the field
// when one is missing or of the wrong type.
class ConfigReader {
 public:
  ConfigReader(const nlohmann::json& root, std::string what)
      : root_(root), what_(std::move(what)) {}

  template <class T>
  T get(const std::string& dotted) const {
    const nlohmann::json* node = &root_;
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
      if constexpr (std::is_same_v<T, nlohmann::json>) {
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
    } catch (const nlohmann::json::exception& e) {
      throw bad(dotted, e.what());
    }
  }

 private:
  core::InputError bad(const std::string& field, const std::string& why) const {
    return core::InputError(fmt::format("{}: field '{}' is {}", what_, field, why));
  }
  const nlohmann::json& root_;
  std::string what_;
};

}  // namespace tres::app
