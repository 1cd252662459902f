#include "hexapod/rollout.hpp"

namespace tres::hexapod {

std::array<double, kLegs> duty_factors(const ContactMatrix& contacts) {
  std::array<double, kLegs> duty{};
  for (int leg = 0; leg < kLegs; ++leg) {
    int touching = 0;
    for (std::uint8_t c : contacts[leg]) touching += c;
    duty[leg] = static_cast<double>(touching) / kControlSteps;
  }
  return duty;
}

}  // namespace tres::hexapod
