#pragma once
// What the harness prints and writes about trials, shared by every algorithm's adapter:
// numbers as JSON (null when absent), controllers in short form, clock times, and the robot
// wrapper that measures the wall time spent in robot trials.
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "platform/platform.hpp"
#include "self_modeling/self_modeling.hpp"

namespace tres::harness {

nlohmann::json optional_json(const std::optional<double>& value);

// Controller in short form: each parameter as its level (0..levels-1), legs joined by '-'
// ("4242-0202-..."), or the numbers when a value is off the grid.
std::string short_form(const adaptation::Parameters& p, int levels);

std::string clock_text(double seconds);                  // "m:ss" or "h:mm:ss"
std::string metres(const std::optional<double>& value);  // "+0.123 m" or "none"

// Wall time spent in robot trials, to tell the algorithm's own computing from the robot's.
// `actions` are the same robot's one-leg actions (nullptr when it has none), timed too.
class TimedRobot final : public adaptation::Robot, public adaptation::ActionRobot {
 public:
  TimedRobot(adaptation::Robot& inner, adaptation::ActionRobot* actions)
      : inner_(&inner), actions_(actions) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override;
  std::size_t action_count() const override { return actions_ ? actions_->action_count() : 0; }
  // Throws std::logic_error when the robot has no actions (see timed_actions).
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override;
  // This robot as an ActionRobot; nullptr when it has no actions.
  adaptation::ActionRobot* timed_actions() { return actions_ ? this : nullptr; }
  double seconds() const { return seconds_; }

 private:
  template <class Call>
  auto timed(Call call) {
    const auto start = std::chrono::steady_clock::now();
    auto answer = call();
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return answer;
  }
  adaptation::Robot* inner_;
  adaptation::ActionRobot* actions_;
  double seconds_ = 0;
};

// Progress of a run as lines on `out`: every action, the model search once per action
// period, the controller search every 100 generations, with the time since construction.
class SelfModelingPrinter final : public self_modeling::Observer {
 public:
  // Actions 1..journaled_actions were replayed from actions.jsonl: marked "(from journal)".
  SelfModelingPrinter(const platform::OneLegActions& actions, std::FILE* out = stdout,
                      std::size_t journaled_actions = 0);
  void on_action(const self_modeling::ActionRecord& a) override;
  void on_model_generation(const self_modeling::ModelGenerationReport& r) override;
  void on_controller_generation(const self_modeling::ControllerGenerationReport& r) override;

 private:
  double elapsed() const;
  const platform::OneLegActions* actions_;
  std::FILE* out_;
  std::size_t journaled_actions_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace tres::harness
