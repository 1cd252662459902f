#pragma once
// The body's mean attitude over a trial, as every platform measures it (what a robot reports as
// adaptation::Attitude): world "up" seen in the body's axes (forward, left, up) at the end of
// each control step, averaged. An inertial
// sensor's gravity reading averaged over 3 s gives it: the body's accelerations average out,
// its noise too (about 100 readings), and its bias is left out of the simulated sensor.
#include <array>

namespace tres::legged {

// World up (0, 0, 1) in the axes of a body whose orientation is the unit quaternion
// (w, x, y, z): the third row of its rotation matrix.
inline std::array<double, 3> up_in_body(const std::array<double, 4>& q) {
  const auto [w, x, y, z] = q;
  return {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
}

class MeanAttitude {
 public:
  // One reading: up along the body's forward, left and up axes.
  void add(double forward, double left, double up) {
    sum_ = {sum_[0] + forward, sum_[1] + left, sum_[2] + up};
    ++count_;
  }
  // Level before any reading.
  std::array<double, 3> mean() const {
    if (count_ == 0) return {0, 0, 1};
    return {sum_[0] / count_, sum_[1] / count_, sum_[2] / count_};
  }

 private:
  std::array<double, 3> sum_{};
  int count_ = 0;
};

}  // namespace tres::legged
