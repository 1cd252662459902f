#pragma once
#include <string>

#include "hexapod/controller.hpp"

namespace tres::hexapod {

// --controller: "reference", "random:SEED", a JSON file ({"controller": [24 numbers]} or a
// bare array), or "c0,...,c23". Throws core::InputError saying which forms are allowed.
hexapod::Controller load_controller(const std::string& source);

inline constexpr const char* kControllerHelp =
    "reference | random:SEED | FILE.json | \"c0,...,c23\" (24 numbers in [0, 1])";

}  // namespace tres::hexapod
