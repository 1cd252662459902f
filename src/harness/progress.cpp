#include "harness/progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace tres::harness {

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

SelfModelingPrinter::SelfModelingPrinter(const platform::OneLegActions& actions, std::FILE* out,
                                         std::size_t journaled_actions)
    : actions_(&actions), out_(out), journaled_actions_(journaled_actions) {}

double SelfModelingPrinter::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void SelfModelingPrinter::on_action(const self_modeling::ActionRecord& a) {
  const auto& o = a.measurement.orientation;
  fmt::print(
      out_, "action {:2} after generation {:4}: {:<14} disagreement {:.2e} rad^2 -> {}{}\n",
      a.trial_id, a.generation, actions_->name(a.action), a.disagreement,
      o ? fmt::format("roll {:+.4f} pitch {:+.4f} rad", o->roll, o->pitch) : a.measurement.failure,
      a.trial_id <= journaled_actions_ ? "  (from journal)" : "");
  std::fflush(out_);
}

void SelfModelingPrinter::on_model_generation(const self_modeling::ModelGenerationReport& r) {
  if (r.generation % 80 != 0 && r.generation != r.generations) return;
  fmt::print(out_,
             "  model generation {}/{}: best error {:.3e} rad^2, {} predictions ({} simulated), "
             "{:.0f} s\n",
             r.generation, r.generations, r.best_error, r.predictions, r.simulated, elapsed());
  std::fflush(out_);
}

void SelfModelingPrinter::on_controller_generation(
    const self_modeling::ControllerGenerationReport& r) {
  if (r.generation % 100 != 0 && r.generation != r.generations) return;
  fmt::print(out_, "  controller generation {}/{}: best in model {:.3f} m, {:.0f} s\n",
             r.generation, r.generations, r.best_self_performance, elapsed());
  std::fflush(out_);
}

}  // namespace tres::harness
