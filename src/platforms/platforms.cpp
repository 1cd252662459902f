#include "platforms/platforms.hpp"

#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "hexapod/platform/hexapod_platform.hpp"

namespace tres::platforms {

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

std::string names() {
  std::string text;
  for (const platform::Platform* p : all()) text += (text.empty() ? "" : " | ") + p->name();
  return text;
}

}  // namespace tres::platforms
