#pragma once
// What the harness prints and writes about trials, shared by every algorithm's adapter:
// numbers as JSON (null when absent), controllers in short form, clock times, and the robot
// wrapper that measures the wall time spent in robot trials.
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"

namespace tres::app {

nlohmann::json optional_json(const std::optional<double>& value);

// Controller in short form: each parameter as its level (0..levels-1), legs joined by '-'
// ("4242-0202-..."), or the numbers when a value is off the grid.
std::string short_form(const adaptation::Parameters& p, int levels);

std::string clock_text(double seconds);                  // "m:ss" or "h:mm:ss"
std::string metres(const std::optional<double>& value);  // "+0.123 m" or "none"

// Wall time spent in robot trials, to tell the algorithm's own computing from the robot's.
class TimedRobot final : public adaptation::Robot {
 public:
  explicit TimedRobot(adaptation::Robot& inner) : inner_(&inner) {}
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override;
  double seconds() const { return seconds_; }

 private:
  adaptation::Robot* inner_;
  double seconds_ = 0;
};

}  // namespace tres::app
