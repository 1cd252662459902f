#include "legged/odometry.hpp"

#include <numbers>

#include <fmt/format.h>

#include "core/number_fields.hpp"
#include "core/rng.hpp"

namespace tres::legged {
namespace {

constexpr core::NumberField<OdometryNoise> kNoiseFields[] = {
    {"noise_sd", &OdometryNoise::noise_sd},
    {"relative_noise_sd", &OdometryNoise::relative_noise_sd}};

}  // namespace

nlohmann::ordered_json odometry_noise_json(const OdometryNoise& noise) {
  return core::numbers_json(noise, kNoiseFields);
}

// Field by field rather than core::read_numbers, whose other member kinds GCC 12 takes for
// reads past a struct this small (-Warray-bounds).
OdometryNoise read_odometry_noise(const core::FieldReader& r, const std::string& object) {
  OdometryNoise noise;
  for (const auto& f : kNoiseFields) {
    double& value = noise.*std::get<double OdometryNoise::*>(f.field);
    value = r.get<double>(object + f.name);
    core::check_range(r, object + f.name, f, value);
  }
  return noise;
}

double odometry_estimate(double displacement, const OdometryNoise& noise,
                         std::uint64_t noise_seed) {
  core::Rng rng(noise_seed);
  const double relative = rng.normal(0.0, noise.relative_noise_sd);
  const double absolute = rng.normal(0.0, noise.noise_sd);
  return displacement * (1.0 + relative) + absolute;
}

std::string divergence_text(double time, const std::string& reason) {
  return fmt::format("simulation diverged at t = {:.2f} s: {}", time, reason);
}

std::string tilt_text(double tilt) {
  return fmt::format("tracking lost: the body tilted {:.0f} degrees", degrees(tilt));
}

double degrees(double radians) {
  return radians * 180 / std::numbers::pi;
}

}  // namespace tres::legged
