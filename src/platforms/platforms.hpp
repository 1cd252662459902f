#pragma once
// The platforms the program knows: the built-in ones by name (the one place a new built-in
// platform is added), the robot descriptions shipped under robots/ by name, and any
// description file by its path (src/mjcf_robot).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform/platform.hpp"

namespace tres::platforms {

inline constexpr const char* kDefaultPlatform = "hexapod";

// The description file a platform was read from: config.json records it and a resume checks
// that the file is still what the run used.
struct DescriptionFile {
  std::string path;         // absolute
  std::string fingerprint;  // of the description's and its model's bytes
  bool operator==(const DescriptionFile&) const = default;
};

// A platform as a run holds it.
struct Choice {
  std::shared_ptr<const platform::Platform> platform;
  std::optional<DescriptionFile> file;  // set for a platform read from a description
  const platform::Platform& operator*() const { return *platform; }
  const platform::Platform* operator->() const { return platform.get(); }
};

// --platform: a built-in platform's name, the name of a description shipped under robots/
// (robots/NAME/NAME.json), or the path of a description file (it contains '/' or ends in
// .json). core::InputError listing the names when it is none of them, or naming what is
// wrong with the description.
Choice choose(const std::string& name_or_path);
// A run's platform again, from config.json's fields: by its name, or from its description
// file, refused with a message when that file changed since the run began.
Choice reopen(const std::string& name, const std::optional<DescriptionFile>& file);

// The built-in platform `name`; core::InputError listing the known names when there is none.
const platform::Platform& find(const std::string& name);
std::string names();                                  // "hexapod | quadruped | ... | FILE.json"
const std::vector<const platform::Platform*>& all();  // the built-in ones
// The named case `name` of any built-in platform, for readers of results; nullptr when none
// has it.
const platform::NamedCase* find_case(const std::string& name);

}  // namespace tres::platforms
