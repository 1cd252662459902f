#pragma once
// A robot described by a file as a platform (src/platform): the MuJoCo self-model of the MJCF,
// a simulated robot that is the damaged model in MuJoCo with the description's reality gap,
// the oscillator controller, damage by name, rendering. No one-leg actions (self-modeling
// refuses it).
#include <filesystem>
#include <memory>

#include "mjcf_robot/description.hpp"
#include "platform/platform.hpp"

namespace tres::mjcf_robot {

class FilePlatform : public platform::Platform {
 public:
  virtual const Description& robot() const = 0;
};

// Reads the description at `path` and its model; core::InputError naming what is wrong.
std::shared_ptr<const FilePlatform> load_platform(const std::filesystem::path& path);

}  // namespace tres::mjcf_robot
