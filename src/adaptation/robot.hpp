#pragma once
// What every adaptation algorithm talks to: a robot it can try controllers on, and (for
// those that use one) a self-model. Both see a controller as a vector of numbers in [0, 1];
// neither says anything about legs. A robot reports only what its own sensors measure:
// there is no ground truth here, by construction.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tres::adaptation {

using Parameters = std::vector<double>;

// The body's mean attitude over a trial, as an inertial sensor gives it whether or not the
// odometry kept track: the direction of "up" in the body's own axes (x forward, y left, z up),
// averaged over the trial's control steps. (0, 0, 1) for a body that stayed level; y > 0 when
// it leaned to its right (its left side up); z < 0 when it turned over.
struct Attitude {
  double forward = 0, left = 0, up = 1;
};

// One trial on the robot, as its on-board sensors report it.
// (Every member has an initializer, so that an initializer may name only some.)
struct Measurement {
  std::optional<double> performance{};  // e.g. forward displacement estimate; empty when lost
  std::string lost_reason{};            // why there is no performance, when there is none
  double duration = 0;                  // robot time the trial took, reset included [s]
  // Empty when the robot reports none (no inertial sensor) or its simulation diverged.
  std::optional<Attitude> attitude{};
};

class Robot {
 public:
  virtual ~Robot() = default;
  // Runs one trial. `trial_id` (1, 2, ... in the order of an algorithm's trials) names the
  // trial for journals and replays; the same id always means the same trial of a run.
  virtual Measurement trial(std::span<const double> parameters, std::uint64_t trial_id) = 0;
};

// What the self-model predicts of a controller.
struct Prediction {
  double performance = 0;            // e.g. forward displacement in simulation (F_self)
  std::vector<double> descriptor{};  // behaviour descriptor (e.g. the foot-contact matrix)
  // Whether the robot's own sensors would keep track of this behaviour, as far as the model can
  // tell (its robot's tracking conditions applied to the simulation); true when it cannot.
  bool tracked = true;
  std::optional<Attitude> attitude{};  // empty when the model cannot tell
};

class SelfModel {
 public:
  virtual ~SelfModel() = default;
  virtual std::size_t parameter_count() const = 0;
  // Deterministic and thread-safe. Empty when the simulation failed (diverged): a failed
  // simulation has no performance, not a performance of zero.
  virtual std::optional<Prediction> predict(std::span<const double> parameters) const = 0;
};

// Body orientation as an on-board accelerometer gives it.
struct Orientation {
  double roll = 0, pitch = 0;  // [rad]
};

// One action on the robot (e.g. a one-leg movement), as its on-board sensors report it.
struct ActionMeasurement {
  std::optional<Orientation> orientation;  // empty when the reading failed
  std::string failure;                     // why, when empty
  double duration = 0;                     // robot time the action took [s]
};

// A robot that can perform numbered actions and read its orientation afterwards (for
// self-modeling). Separate from Robot so that one robot can offer both.
class ActionRobot {
 public:
  virtual ~ActionRobot() = default;
  virtual std::size_t action_count() const = 0;
  // `trial_id` names the trial as for Robot::trial.
  virtual ActionMeasurement act(std::size_t action, std::uint64_t trial_id) = 0;
};

}  // namespace tres::adaptation
