#pragma once
// The one reader of JSON that comes from outside (files, the network, journals): it limits
// size and nesting depth, refuses invalid UTF-8 and a key given twice in one object, and throws
// core::InputError naming what was being read, with the problem in words rather than the JSON
// library's exception text.
//
// Why a reader of our own: nlohmann's parser accepts any depth, and deeply nested input
// (a 200 KB line of '[') overflows the stack of the code that walks the result; and its
// error messages quote the offending bytes raw, so an error reply that echoes them is
// itself invalid UTF-8 and cannot be encoded; and it keeps the last of a key given twice
// without a word, so a field written twice in a hand-edited file would silently lose one.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace tres::core {

// What parse_json throws: the whole message, and the problem alone (without `what`) for
// callers that put it in a message of their own.
class JsonError : public InputError {
 public:
  JsonError(const std::string& what, const std::string& problem)
      : InputError(what + " " + problem), problem_(problem) {}
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

struct JsonLimits {
  std::size_t max_depth = 64;  // arrays and objects inside one another
  std::size_t max_bytes = kMaxInputFileBytes;
};

namespace json_detail {

// Length of the UTF-8 sequence starting at text[i] (RFC 3629: no overlongs, no surrogates,
// nothing above U+10FFFF), or 0 when it is not a valid one.
inline std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return length;
}

// "line L, column C" of byte `offset`, for messages.
inline std::string position(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return fmt::format("line {}, column {}", line, column);
}

// Why `text` is not valid UTF-8, or nothing.
inline std::optional<std::string> utf8_problem(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence(text, i);
    if (length == 0)
      return fmt::format("is not valid UTF-8 (byte 0x{:02x} at {})",
                         static_cast<unsigned char>(text[i]), position(text, i));
    i += length;
  }
  return std::nullopt;
}

// Whether arrays and objects nest deeper than `max_depth`. A scan of the text (brackets
// outside strings), not a walk of a parsed tree, so it cannot overflow the stack itself.
inline std::optional<std::string> depth_problem(std::string_view text, std::size_t max_depth) {
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        return fmt::format("nests arrays and objects more than {} deep (at {})", max_depth,
                           position(text, i));
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

// nlohmann's parse error without its "[json.exception.parse_error.101] " prefix, and
// without the "last read: '...'" part, which quotes the input raw.
inline std::string describe(const nlohmann::json::exception& e) {
  std::string text = e.what();
  if (text.starts_with("[json.exception.")) {
    const std::size_t end = text.find("] ");
    if (end != std::string::npos) text.erase(0, end + 2);
  }
  const std::size_t quote = text.find("; last read: ");
  if (quote != std::string::npos) text.erase(quote);
  return text;
}

// The keys of each object being parsed, innermost last: a key met twice in one is refused.
// Keys are plain text once parsed, so the message may name one (UTF-8 was checked first).
template <class Json>
class DuplicateKeys {
 public:
  explicit DuplicateKeys(const std::string& what) : what_(&what) {}
  bool operator()(int, typename Json::parse_event_t event, Json& parsed) {
    using Event = typename Json::parse_event_t;
    if (event == Event::object_start) {
      open_.emplace_back();
    } else if (event == Event::object_end) {
      open_.pop_back();
    } else if (event == Event::key) {
      const auto& key = parsed.template get_ref<const std::string&>();
      if (!open_.back().insert(key).second)
        throw JsonError(*what_,
                        fmt::format("gives the key '{}' twice in one object", key.substr(0, 80)));
    }
    return true;
  }

 private:
  const std::string* what_;
  std::vector<std::set<std::string>> open_;
};

}  // namespace json_detail

// Parses `text` as one JSON document. `what` names it for the user, e.g. "damage file
// 'd.json'" or "line 3 of trials.jsonl"; it starts every message. Json = ordered_json keeps the
// order of the fields, for a reader to which it matters.
template <class Json = nlohmann::json>
Json parse_json(std::string_view text, const std::string& what, const JsonLimits& limits = {}) {
  if (text.size() > limits.max_bytes)
    throw JsonError(what,
                    fmt::format("is {} bytes; at most {} are read", text.size(), limits.max_bytes));
  if (auto problem = json_detail::utf8_problem(text)) throw JsonError(what, *problem);
  if (auto problem = json_detail::depth_problem(text, limits.max_depth))
    throw JsonError(what, *problem);
  try {
    return Json::parse(text.begin(), text.end(), json_detail::DuplicateKeys<Json>(what));
  } catch (const nlohmann::json::exception& e) {
    throw JsonError(what, "is not valid JSON: " + json_detail::describe(e));
  }
}

// Reads (core::read_input_file: a regular file within the size limit) and parses a whole
// file; `what` names the file for the user, e.g. "damage file".
template <class Json = nlohmann::json>
Json read_json_file(const std::string& path, const std::string& what,
                    const JsonLimits& limits = {}) {
  const std::string text = read_input_file(path, what, limits.max_bytes);
  return parse_json<Json>(text, fmt::format("{} '{}'", what, path), limits);
}

// The value of `value` as an integer of type T when it is a JSON integer within T's range;
// nothing otherwise (a float, a string, or a number that would wrap when cast).
template <class T>
std::optional<T> json_integer(const nlohmann::json& value) {
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return std::nullopt;
    return static_cast<T>(v);
  }
  if (value.is_number_integer()) {
    const auto v = value.get<std::int64_t>();
    if constexpr (std::numeric_limits<T>::is_signed) {
      if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
          v > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
        return std::nullopt;
    } else if (v < 0) {
      return std::nullopt;
    }
    return static_cast<T>(v);
  }
  return std::nullopt;
}

}  // namespace tres::core
