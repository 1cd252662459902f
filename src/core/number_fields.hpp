#pragma once
// A struct of settings written to and read from JSON through one table of its number fields,
// so that each field's name is declared once: {"timestep", &Settings::timestep}, ...
#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/field_reader.hpp"

namespace tres::core {

template <class Spec>
struct NumberField {
  const char* name;
  double Spec::*field;
  // The value of files made before the field was recorded; none: the field must be there.
  std::optional<double> before_recorded = std::nullopt;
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
  for (const auto& f : fields)
    spec.*f.field = f.before_recorded ? r.find<double>(object + f.name).value_or(*f.before_recorded)
                                      : r.get<double>(object + f.name);
  return spec;
}

}  // namespace tres::core
