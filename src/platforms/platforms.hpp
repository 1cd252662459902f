#pragma once
// The platforms the program knows, by name: the one place a new platform is added.
#include <string>
#include <vector>

#include "platform/platform.hpp"

namespace tres::platforms {

inline constexpr const char* kDefaultPlatform = "hexapod";

// core::InputError listing the known names when there is no such platform.
const platform::Platform& find(const std::string& name);
std::string names();  // "hexapod | ..."
const std::vector<const platform::Platform*>& all();
// The named case `name` of any platform, for readers of results; nullptr when none has it.
const platform::NamedCase* find_case(const std::string& name);

}  // namespace tres::platforms
