#pragma once
// An algorithm's own settings in a run's configuration, of a type only its adapter knows
// (harness/algorithms/): a value, copied with the configuration. The adapter makes them,
// validated, from the options or from config.json, and is the only one to read them.
#include <any>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>

namespace tres::harness {

class AlgorithmSettings {
 public:
  AlgorithmSettings() = default;  // before the algorithm has configured the run
  template <class Settings>
  requires(!std::is_same_v<Settings, AlgorithmSettings>) explicit AlgorithmSettings(
      Settings settings)
      : value_(std::move(settings)) {}

  // std::logic_error when they are not of this type (a programming error: another algorithm's
  // settings, or none yet).
  template <class Settings>
  const Settings& as() const {
    if (const Settings* settings = std::any_cast<Settings>(&value_)) return *settings;
    throw std::logic_error(std::string("the run's algorithm settings are not of type ") +
                           typeid(Settings).name());
  }

 private:
  std::any value_;
};

}  // namespace tres::harness
