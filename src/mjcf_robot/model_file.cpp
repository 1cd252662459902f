// Reading the MJCF model: its files checked, compiled by MuJoCo, saved, and its time step.
#include "mjcf_robot/physics.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace tres::mjcf_robot {
namespace {

using core::InputError;

// MuJoCo prints its warnings on stdout, where they would spoil JSON output; the ones that
// matter are read back from mjData::warning (Simulation::failure() in physics.cpp).
void silence_mujoco_warnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = [](const char*) {}; });
}

// The values of attribute `attribute` in the tags of `xml`, in order; with `element`, only in
// that element's. One pass over the text rather than std::regex, whose recursion overflows
// the stack on a long file.
std::vector<std::string> attribute_values(const std::string& xml, const std::string& attribute,
                                          const std::string& element = "") {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  std::vector<std::string> values;
  std::string tag;  // the element whose tag the scan is in; empty outside tags
  for (std::size_t i = 0; i < xml.size(); ++i) {
    const char c = xml[i];
    if (c == '<') {
      std::size_t end = i + 1;
      while (end < xml.size() && !space(xml[end]) && xml[end] != '>' && xml[end] != '/') ++end;
      tag = xml.substr(i + 1, end - i - 1);
      i = end - 1;
    } else if (c == '>') {
      tag.clear();
    } else if (tag.empty()) {
      continue;
    } else if (c == '"' || c == '\'') {
      const std::size_t close = xml.find(c, i + 1);
      if (close == std::string::npos) break;
      i = close;
    } else if (space(c) && xml.compare(i + 1, attribute.size(), attribute) == 0 &&
               (element.empty() || tag == element)) {
      std::size_t k = i + 1 + attribute.size();
      while (k < xml.size() && space(xml[k])) ++k;
      if (k >= xml.size() || xml[k] != '=') continue;
      ++k;
      while (k < xml.size() && space(xml[k])) ++k;
      if (k >= xml.size() || (xml[k] != '"' && xml[k] != '\'')) continue;
      const std::size_t close = xml.find(xml[k], k + 1);
      if (close == std::string::npos) break;
      values.push_back(xml.substr(k + 1, close - k - 1));
      i = close;
    }
  }
  return values;
}

constexpr int kMaxIncludeDepth = 16;

// Checks, before MuJoCo reads them, the MJCF file `file` and every file it names (includes,
// meshes, textures, height fields, skins): each that exists must be a regular file within the
// size limit (core::check_input_file), an include must not include itself. MuJoCo would read
// a FIFO or /dev/zero forever, and recurse on an include loop until the stack overflows.
// Resolved as MuJoCo does, against the main model's folder and its compiler's meshdir,
// texturedir and assetdir; a path that does not exist is left to MuJoCo's own message.
void check_model_files(const std::filesystem::path& file, const std::filesystem::path& root,
                       std::vector<std::filesystem::path>& including) {
  namespace fs = std::filesystem;
  if (std::find(including.begin(), including.end(), file) != including.end())
    throw InputError(fmt::format(
        "the MJCF model '{}' includes '{}', which includes itself (through {} files): remove "
        "the loop of <include> elements",
        root.string(), file.string(), including.size()));
  if (including.size() >= kMaxIncludeDepth)
    throw InputError(fmt::format("the MJCF model '{}' nests <include> more than {} deep",
                                 root.string(), kMaxIncludeDepth));
  const std::string xml = core::read_input_file(
      file, including.empty() ? "MJCF model" : "MJCF file included by '" + root.string() + "',");
  including.push_back(file);
  std::vector<fs::path> folders = {root.parent_path(), file.parent_path()};
  for (const char* dir : {"meshdir", "texturedir", "assetdir"})
    for (const std::string& value : attribute_values(xml, dir, "compiler"))
      folders.push_back(root.parent_path() / value);
  const std::vector<std::string> includes = attribute_values(xml, "file", "include");
  for (const std::string& named : attribute_values(xml, "file")) {
    const bool include = std::find(includes.begin(), includes.end(), named) != includes.end();
    for (const fs::path& folder : folders) {
      const fs::path path = (folder / named).lexically_normal();
      if (!core::path_exists(path)) continue;
      if (include)
        check_model_files(path, root, including);
      else
        core::check_input_file(path, "file named by the MJCF model '" + root.string() + "',");
    }
  }
  including.pop_back();
}

}  // namespace

void ModelDeleter::operator()(mjModel_* model) const {
  mj_deleteModel(model);
}

ModelPtr load_model(const std::filesystem::path& mjcf) {
  std::vector<std::filesystem::path> including;
  check_model_files(mjcf, mjcf, including);
  silence_mujoco_warnings();
  char error[1000] = "";
  ModelPtr model(mj_loadXML(mjcf.string().c_str(), nullptr, error, sizeof error));
  if (!model)
    throw InputError(fmt::format("MuJoCo refused the model '{}': {}", mjcf.string(), error));
  return model;
}

double model_timestep(const mjModel_& model) {
  return model.opt.timestep;
}

std::string saved_model(const mjModel_& model) {
  // MuJoCo 2.2 writes the file format only to a file (into a buffer it pads the arrays, which
  // mj_loadModel refuses), so through a temporary file.
  std::string path = (std::filesystem::temp_directory_path() / "tres-model-XXXXXX").string();
  const int fd = ::mkstemp(path.data());
  if (fd < 0) throw std::runtime_error(fmt::format("cannot create a temporary file '{}'", path));
  ::close(fd);
  mj_saveModel(&model, path.c_str(), nullptr, 0);
  std::ifstream file(path, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  std::filesystem::remove(path);
  if (bytes.empty()) throw std::runtime_error("MuJoCo wrote no model file");
  return bytes;
}

int physics_steps_per_control_step(double timestep, double control_step, const std::string& what) {
  const double steps = control_step / timestep;
  // At most a million physics steps per control step: beyond, a timestep is a typo.
  if (!(timestep > 0) || !(steps >= 1 && steps <= 1e6) ||
      std::abs(steps - std::round(steps)) > 1e-9)
    throw InputError(fmt::format(
        "{}: time step {} s is not allowed: it must divide the {} s control step into a whole "
        "number of steps, 1 to 1000000",
        what, timestep, control_step));
  return static_cast<int>(std::lround(steps));
}

}  // namespace tres::mjcf_robot
