#pragma once
// A struct of settings written to and read from JSON through one table of its fields, so that
// each field's name is declared once: {"timestep", &Settings::timestep}, ... A field is a
// number (double, a whole number, an int), true or false, a number or null (std::optional), or
// a list of numbers; every number read must be finite and within the field's range.
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/field_reader.hpp"

namespace tres::core {

template <class Spec>
struct NumberField {
  using Member = std::variant<double Spec::*, std::size_t Spec::*, int Spec::*, bool Spec::*,
                              std::optional<double> Spec::*, std::vector<double> Spec::*>;
  const char* name;
  Member field;
  // The value of files made before the field was recorded, converted to the field's type
  // (a number or true/false); none: the field must be there.
  std::optional<double> before_recorded = std::nullopt;
  // The values allowed besides being finite (a file's value outside is refused, naming them).
  double minimum = -std::numeric_limits<double>::max();
  double maximum = std::numeric_limits<double>::max();
  // Written only when it differs from before_recorded, so that files made before the field
  // existed read back as written.
  bool written_only_when_changed = false;
};

template <class Spec, std::size_t N>
nlohmann::ordered_json numbers_json(const Spec& spec, const NumberField<Spec> (&fields)[N]) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& f : fields)
    std::visit(
        [&](auto member) {
          const auto& value = spec.*member;
          if constexpr (std::is_arithmetic_v<std::decay_t<decltype(value)>>)
            if (f.written_only_when_changed && f.before_recorded &&
                static_cast<double>(value) == *f.before_recorded)
              return;
          if constexpr (std::is_same_v<std::decay_t<decltype(value)>, std::optional<double>>)
            j[f.name] = value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
          else
            j[f.name] = value;
        },
        f.field);
  return j;
}

// core::InputError naming the field unless `value` is finite and in the field's range.
template <class Spec>
void check_range(const FieldReader& r, const std::string& name, const NumberField<Spec>& f,
                 double value) {
  if (std::isfinite(value) && value >= f.minimum && value <= f.maximum) return;
  throw r.bad(
      name, f.minimum == -std::numeric_limits<double>::max() &&
                    f.maximum == std::numeric_limits<double>::max()
                ? fmt::format("{}; it must be a finite number", value)
                : fmt::format("{}; it must be a number in [{}, {}]", value, f.minimum, f.maximum));
}

// `object` is the fields' dotted prefix ("physics."), or empty. Fields not in the table keep
// their values in `base`. A std::optional field is empty when missing or null.
template <class Spec, std::size_t N>
Spec read_numbers(const FieldReader& r, const std::string& object,
                  const NumberField<Spec> (&fields)[N], Spec base) {
  for (const auto& f : fields)
    std::visit(
        [&](auto member) {
          auto& value = base.*member;
          using T = std::decay_t<decltype(value)>;
          const std::string name = object + f.name;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            value = r.find<double>(name);
            if (value) check_range(r, name, f, *value);
          } else if constexpr (std::is_same_v<T, bool>) {
            value = f.before_recorded ? r.find<T>(name).value_or(*f.before_recorded != 0)
                                      : r.get<T>(name);
          } else if constexpr (std::is_arithmetic_v<T>) {
            value = f.before_recorded ? r.find<T>(name).value_or(static_cast<T>(*f.before_recorded))
                                      : r.get<T>(name);
            check_range(r, name, f, static_cast<double>(value));
          } else {
            value = r.get<T>(name);
            for (double v : value) check_range(r, name, f, v);
          }
        },
        f.field);
  return base;
}

// The same from Spec's defaults.
template <class Spec, std::size_t N>
Spec read_numbers(const FieldReader& r, const std::string& object,
                  const NumberField<Spec> (&fields)[N]) {
  return read_numbers(r, object, fields, Spec{});
}

}  // namespace tres::core
