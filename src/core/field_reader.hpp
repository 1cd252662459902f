#pragma once
// A reader of a JSON file's fields by dotted name, whose errors name the file and the field.
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/json_input.hpp"

namespace tres::core {

// Reads dotted fields ("params.population") of a JSON object, naming the file and the field
// when one is missing or of the wrong type. `prefix` names where the object sits in its file,
// for a reader of one part of it.
class FieldReader {
 public:
  FieldReader(const nlohmann::json& root, std::string what, std::string prefix = "")
      : root_(root), what_(std::move(what)), prefix_(std::move(prefix)) {}
  // It keeps a reference: a temporary (an ordered_json converted on the way) would dangle.
  FieldReader(nlohmann::json&&, std::string, std::string = "") = delete;

  const std::string& what() const { return what_; }

  template <class T>
  T get(const std::string& dotted) const {
    const nlohmann::json* node = locate(dotted);
    if (!node) throw bad(dotted, "missing");
    return convert<T>(*node, dotted);
  }

  // The field, or nothing when it is missing or null (files of earlier versions lack some).
  template <class T>
  std::optional<T> find(const std::string& dotted) const {
    const nlohmann::json* node = locate(dotted);
    if (!node || node->is_null()) return std::nullopt;
    return convert<T>(*node, dotted);
  }

  // "WHAT: field 'PREFIX.FIELD' is WHY", for a value the caller refuses.
  InputError bad(const std::string& field, const std::string& why) const {
    return InputError(fmt::format("{}: field '{}{}' is {}", what_, prefix_, field, why));
  }

 private:
  const nlohmann::json* locate(const std::string& dotted) const {
    const nlohmann::json* node = &root_;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = dotted.find('.', start);
      const std::string key = dotted.substr(start, dot - start);
      if (!node->is_object() || !node->contains(key)) return nullptr;
      node = &(*node)[key];
      if (dot == std::string::npos) return node;
      start = dot + 1;
    }
  }

  template <class T>
  T convert(const nlohmann::json& node, const std::string& dotted) const {
    try {
      if constexpr (std::is_same_v<T, nlohmann::json>) {
        return node;
      } else if constexpr (std::is_same_v<T, std::vector<double>>) {
        if (!node.is_array()) throw bad(dotted, "not a list of numbers");
        std::vector<double> values;
        for (const nlohmann::json& value : node) {
          if (!value.is_number()) throw bad(dotted, "not a list of numbers");
          values.push_back(value.get<double>());
        }
        return values;
      } else if constexpr (std::is_same_v<T, std::string>) {
        if (!node.is_string()) throw bad(dotted, "not a string");
        return node.get<std::string>();
      } else if constexpr (std::is_same_v<T, bool>) {
        if (!node.is_boolean()) throw bad(dotted, "not true or false");
        return node.get<bool>();
      } else if constexpr (std::is_integral_v<T>) {
        if (std::is_unsigned_v<T> ? !node.is_number_unsigned() : !node.is_number_integer())
          throw bad(dotted,
                    std::is_unsigned_v<T> ? "not a whole number >= 0" : "not a whole number");
        const std::optional<T> value = json_integer<T>(node);  // checked before any cast
        if (!value) throw bad(dotted, "out of range");
        return *value;
      } else {
        if (!node.is_number()) throw bad(dotted, "not a number");
        return node.get<T>();
      }
    } catch (const nlohmann::json::exception& e) {
      throw bad(dotted, "unreadable: " + json_detail::describe(e));
    }
  }

  const nlohmann::json& root_;
  std::string what_;
  std::string prefix_;  // where root_ sits in the file, e.g. "robot."
};

}  // namespace tres::core
