#pragma once
// `tres adapt --algorithm reference` and `--algorithm predefined`: controllers tried once
// each, no adaptation; the predefined ones come from a file made by `tres predefined learn`.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "platform/platform.hpp"

namespace tres::harness {

// The default controllers of --algorithm predefined: this file, built into the program.
inline constexpr const char* kDefaultPredefinedFile = "data/predefined-G.json";

// Reads a predefined-controllers file (`tres predefined learn`) of the platform's
// controllers, core::InputError naming it.
std::vector<adaptation::Parameters> read_controllers_file(const platform::Platform& platform,
                                                          const std::string& path);
// The JSON of a predefined-controllers file; InputError when there is no such file.
nlohmann::json read_predefined_file(const std::string& path);
// The same from a file already read; `path` names it in messages.
std::vector<adaptation::Parameters> controllers_of(const platform::Platform& platform,
                                                   const nlohmann::json& file,
                                                   const std::string& path);

}  // namespace tres::harness
