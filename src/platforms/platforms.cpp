#include "platforms/platforms.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "mjcf_robot/file_platform.hpp"
#include "platforms/shared_files.hpp"

namespace tres::platforms {
namespace {

namespace fs = std::filesystem;

bool is_path(const std::string& text) {
  return text.find('/') != std::string::npos || text.ends_with(".json");
}

fs::path shipped(const std::string& name) {
  return robots_directory() / name / (name + ".json");
}

// The names of the shipped descriptions; none when the shipped files are not found (choosing
// one by name then says where they were looked for).
std::vector<std::string> shipped_names() {
  std::vector<std::string> names;
  fs::path robots;
  try {
    robots = robots_directory();
  } catch (const core::InputError&) {
    return names;
  }
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(robots, error))
    if (fs::is_regular_file(shipped(entry.path().filename().string())))
      names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

Choice from_file(const fs::path& path) {
  std::shared_ptr<const mjcf_robot::FilePlatform> p = mjcf_robot::load_platform(path);
  const std::string name = p->name();
  for (const platform::Platform* built_in : all())
    if (built_in->name() == name)
      throw core::InputError(fmt::format(
          "robot description '{}': field 'name' is '{}', the name of a built-in platform; give "
          "it another",
          p->robot().file.string(), name));
  DescriptionFile file{p->robot().file.string(), p->robot().fingerprint};
  return {std::move(p), std::move(file)};
}

// A built-in platform, owned by the program.
std::shared_ptr<const platform::Platform> unowned(const platform::Platform& p) {
  return {std::shared_ptr<const platform::Platform>{}, &p};
}

}  // namespace

const std::vector<const platform::Platform*>& all() {
  static const std::vector<const platform::Platform*> list = {&hexapod::hexapod_platform()};
  return list;
}

const platform::NamedCase* find_case(const std::string& name) {
  static const std::vector<platform::NamedCase> cases = [] {
    std::vector<platform::NamedCase> list;
    for (const platform::Platform* p : all())
      for (platform::NamedCase& c : p->named_cases()) list.push_back(std::move(c));
    return list;
  }();
  for (const platform::NamedCase& c : cases)
    if (c.name == name) return &c;
  return nullptr;
}

const platform::Platform& find(const std::string& name) {
  for (const platform::Platform* p : all())
    if (p->name() == name) return *p;
  throw core::InputError(
      fmt::format("--platform '{}' is not a platform: use one of {}", name, names()));
}

Choice choose(const std::string& name_or_path) {
  if (is_path(name_or_path)) return from_file(name_or_path);
  for (const platform::Platform* p : all())
    if (p->name() == name_or_path) return {unowned(*p), std::nullopt};
  if (fs::is_regular_file(shipped(name_or_path))) return from_file(shipped(name_or_path));
  return {unowned(find(name_or_path)), std::nullopt};  // refused, with the names
}

Choice reopen(const std::string& name, const std::optional<DescriptionFile>& file) {
  if (!file) return {unowned(find(name)), std::nullopt};
  if (!core::path_exists(file->path))
    throw core::InputError(fmt::format(
        "the run's robot description '{}' is gone; put it back to resume the run", file->path));
  Choice choice = from_file(file->path);
  if (choice->name() != name || choice.file->fingerprint != file->fingerprint)
    throw core::InputError(fmt::format(
        "the run's robot description '{}' (or its model) changed since the run began "
        "(fingerprint {} then, {} now): a resumed run must see the same robot; put the files "
        "back as they were, or start a new run",
        file->path, file->fingerprint, choice.file->fingerprint));
  return choice;
}

std::string names() {
  std::string text;
  for (const platform::Platform* p : all()) text += (text.empty() ? "" : " | ") + p->name();
  for (const std::string& name : shipped_names()) text += " | " + name;
  return text + " | FILE.json (a robot description)";
}

}  // namespace tres::platforms
