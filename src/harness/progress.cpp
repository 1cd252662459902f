#include "app/progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace tres::app {

nlohmann::json optional_json(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json();
}

std::string short_form(const adaptation::Parameters& p, int levels) {
  std::string text;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double level = p[i] * (levels - 1);
    if (std::abs(level - std::round(level)) > 1e-9 || levels > 10)
      return fmt::format("{:.2f}", fmt::join(p, ","));
    if (i > 0 && i % 4 == 0) text += '-';
    text += static_cast<char>('0' + static_cast<int>(std::lround(level)));
  }
  return text;
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

std::string metres(const std::optional<double>& value) {
  return value ? fmt::format("{:+.3f} m", *value) : std::string("none");
}

adaptation::Measurement TimedRobot::trial(std::span<const double> parameters,
                                          std::uint64_t trial_id) {
  return timed([&] { return inner_->trial(parameters, trial_id); });
}

adaptation::ActionMeasurement TimedRobot::act(std::size_t action, std::uint64_t trial_id) {
  if (!actions_) throw std::logic_error("TimedRobot::act: this robot has no one-leg actions");
  return timed([&] { return actions_->act(action, trial_id); });
}

}  // namespace tres::app
