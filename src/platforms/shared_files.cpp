#include "platforms/shared_files.hpp"

#include <dlfcn.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::platforms {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSharedFolder = "share/tres";

// The process's executable. Linux names it "PATH (deleted)" once the file was replaced while
// the process runs (a rebuild during a long campaign); PATH's folder is still the one to search.
std::optional<fs::path> executable() {
  std::error_code error;
  std::string link = fs::read_symlink("/proc/self/exe", error).string();
  if (error || link.empty()) return std::nullopt;
  constexpr std::string_view kReplaced = " (deleted)";
  if (link.ends_with(kReplaced)) link.resize(link.size() - kReplaced.size());
  return fs::path(link);
}

// The binaries to search from: the one holding this code (the Python module is not the
// process's executable), then the executable.
std::vector<fs::path> binaries() {
  std::vector<fs::path> list;
  std::error_code error;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&shared_directory), &info) != 0 && info.dli_fname &&
      fs::path(info.dli_fname).is_absolute())
    list.push_back(fs::canonical(info.dli_fname, error));
  if (const std::optional<fs::path> program = executable()) list.push_back(*program);
  return list;
}

fs::path resolved(const fs::path& path) {
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(path, error);
  return error ? path : canonical;
}

}  // namespace

fs::path shared_directory() {
  const std::vector<fs::path> starts = binaries();
  for (const fs::path& binary : starts)
    for (fs::path folder = binary.parent_path(); !folder.empty(); folder = folder.parent_path()) {
      if (fs::is_directory(folder / kSharedFolder)) return folder / kSharedFolder;
      if (folder == folder.root_path()) break;
    }
  std::vector<std::string> names;
  for (const fs::path& binary : starts) names.push_back(binary.string());
  throw core::InputError(fmt::format(
      "tres's shipped files ({}: robots/ and data/) are not beside {} nor in a folder above it: "
      "install tres (cmake --install BUILD --prefix P puts them in P/{}) or run it from its "
      "build tree",
      kSharedFolder, names.empty() ? "the program" : fmt::format("{}", fmt::join(names, " or ")),
      kSharedFolder));
}

fs::path data_file(const std::string& name) {
  return resolved(shared_directory() / "data" / name);
}

fs::path robots_directory() {
  return resolved(shared_directory() / "robots");
}

}  // namespace tres::platforms
