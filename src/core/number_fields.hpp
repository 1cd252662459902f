#pragma once
// A struct of settings written to and read from JSON through one table of its number fields,
// so that each field's name is declared once: {"timestep", &Settings::timestep}, ...
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/field_reader.hpp"

namespace tres::core {

template <class Spec>
struct NumberField {
  const char* name;
  double Spec::*field;
  // The value of files made before the field was recorded; none: the field must be there.
  std::optional<double> before_recorded = std::nullopt;
  // The values allowed besides being finite (a file's value outside is refused, naming them).
  double minimum = -std::numeric_limits<double>::max();
  double maximum = std::numeric_limits<double>::max();
};

template <class Spec, std::size_t N>
nlohmann::ordered_json numbers_json(const Spec& spec, const NumberField<Spec> (&fields)[N]) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& f : fields) j[f.name] = spec.*f.field;
  return j;
}

// `object` is the fields' dotted prefix ("physics."), or empty. Fields not in the table keep
// Spec's defaults.
template <class Spec, std::size_t N>
Spec read_numbers(const FieldReader& r, const std::string& object,
                  const NumberField<Spec> (&fields)[N]) {
  Spec spec;
  for (const auto& f : fields) {
    const double value = f.before_recorded
                             ? r.find<double>(object + f.name).value_or(*f.before_recorded)
                             : r.get<double>(object + f.name);
    if (!std::isfinite(value) || value < f.minimum || value > f.maximum)
      throw r.bad(object + f.name, f.minimum == -std::numeric_limits<double>::max()
                                       ? fmt::format("{}; it must be a finite number", value)
                                       : fmt::format("{}; it must be a number in [{}, {}]", value,
                                                     f.minimum, f.maximum));
    spec.*f.field = value;
  }
  return spec;
}

}  // namespace tres::core
