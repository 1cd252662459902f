#pragma once
// The paper's hexapod as a platform (src/platform): the MuJoCo self-model, the ODE robot that
// stands in for hardware, the 24-parameter controller, damage cases A-G, one-leg actions and
// candidate models for self-modeling, rendering.
#include "platform/platform.hpp"

namespace tres::hexapod {

inline constexpr const char* kPlatformName = "hexapod";

const platform::Platform& hexapod_platform();

}  // namespace tres::hexapod
