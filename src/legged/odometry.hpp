#pragma once
// The on-board odometry of a legged robot as every platform simulates it: after a trial, a
// noisy estimate of the forward displacement, or the reason there is none. Each platform says
// when its odometry loses track; the estimate, its noise and the wording are the same.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/field_reader.hpp"

namespace tres::legged {

// The estimate is displacement * (1 + relative) + absolute, both drawn normal per trial.
struct OdometryNoise {
  double noise_sd = 0.02;           // sd of the absolute noise [m]
  double relative_noise_sd = 0.05;  // sd of the noise proportional to the displacement
};

// The noise's fields as config.json and the simulated server's hello give them, under
// `object` ("sensors.").
nlohmann::ordered_json odometry_noise_json(const OdometryNoise& noise);
OdometryNoise read_odometry_noise(const core::FieldReader& r, const std::string& object);

// The estimate of a trial's true `displacement`, its noise drawn from `noise_seed`. Pure: the
// same arguments give the same estimate.
double odometry_estimate(double displacement, const OdometryNoise& noise, std::uint64_t noise_seed);

// Why a diverged simulation has no reading: "simulation diverged at t = 1.23 s: <reason>".
std::string divergence_text(double time, const std::string& reason);
// "tracking lost: the body tilted 35 degrees", for a tilt in radians.
std::string tilt_text(double tilt);

double degrees(double radians);

}  // namespace tres::legged
