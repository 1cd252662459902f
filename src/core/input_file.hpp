#pragma once
// The one way tres reads a file it is given (a damage file, a controller file, a robot
// description and the files its model includes, a map, a run's config.json, result.json or
// journal): opened once, checked to be a regular file within a size limit before a byte is
// read. A path to /dev/zero, a FIFO, a directory or a loop of symbolic links is refused with
// the file's name and what to give instead, rather than read forever or reported in the
// standard library's words.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::core {

// The limit of a file nothing else bounds: far above any file tres reads or writes.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;  // 64 MiB
// A journal or record file: one line per robot trial, at most about a million trials of
// about 1 KB each (harness::kMaxTrials bounds a run's trials).
inline constexpr std::size_t kMaxJournalBytes = std::size_t{1} << 30;  // 1 GiB

namespace input_file_detail {

// Why open(2) failed, in words, and what to do.
inline std::string open_problem(int error) {
  switch (error) {
    case ENOENT:
      return "no such file: give the path of an existing file";
    case ELOOP:
      return "a loop of symbolic links: point the path at a regular file";
    case EACCES:
      return "permission denied: give a file you may read";
    case ENOTDIR:
      return "a part of the path is not a directory: give the path of an existing file";
    case ENAMETOOLONG:
      return "the path is too long";
    default:
      return std::strerror(error);
  }
}

// What a file that is not a regular file is, for the message.
inline const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device (such as /dev/zero)";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (a named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor however the read ends.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd(fd) {}
  Descriptor(Descriptor&& other) noexcept : fd(other.fd) { other.fd = -1; }
  Descriptor& operator=(Descriptor&&) = delete;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  int fd;
};

}  // namespace input_file_detail

// The file at `path` opened for reading, after checking it is a regular file of at most
// `max_bytes` bytes; throws InputError naming `what` and `path` otherwise.
struct OpenedInput {
  input_file_detail::Descriptor descriptor;
  std::size_t size;
};
inline OpenedInput open_input_file(const std::filesystem::path& path, const std::string& what,
                                   std::size_t max_bytes) {
  namespace detail = input_file_detail;
  const std::string name = fmt::format("{} '{}'", what, path.string());
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused just below).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0)
    throw InputError(fmt::format("cannot open {}: {}", name, detail::open_problem(errno)));
  OpenedInput opened{input_file_detail::Descriptor(fd), 0};
  struct stat status {};
  if (::fstat(fd, &status) != 0)
    throw InputError(fmt::format("cannot read {}: {}", name, std::strerror(errno)));
  if (S_ISDIR(status.st_mode))
    throw InputError(fmt::format("{} is a directory, not a file: give the path of a file", name));
  if (!S_ISREG(status.st_mode))
    throw InputError(fmt::format("{} is {}, not a regular file: give the path of a regular file",
                                 name, detail::kind_of(status.st_mode)));
  opened.size = static_cast<std::size_t>(status.st_size);
  if (opened.size > max_bytes)
    throw InputError(fmt::format("{} is {} bytes; at most {} are read: give a smaller file", name,
                                 opened.size, max_bytes));
  return opened;
}

// Refuses, as read_input_file does, a path that is not a regular file within `max_bytes`,
// without reading it: for a file another library reads (a model's meshes).
inline void check_input_file(const std::filesystem::path& path, const std::string& what,
                             std::size_t max_bytes = kMaxInputFileBytes) {
  open_input_file(path, what, max_bytes);
}

// The whole content of the file at `path`; `what` names it for the user ("damage file").
// Throws InputError, naming `what` and `path`, when the path does not open, is not a regular
// file (a directory, a device, a FIFO, a socket), or holds more than `max_bytes` bytes.
inline std::string read_input_file(const std::filesystem::path& path, const std::string& what,
                                   std::size_t max_bytes = kMaxInputFileBytes) {
  const OpenedInput opened = open_input_file(path, what, max_bytes);
  std::string text(opened.size, '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(opened.descriptor.fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InputError(
          fmt::format("cannot read {} '{}': {}", what, path.string(), std::strerror(errno)));
    if (n == 0) break;  // shrunk while being read: what is there
    done += static_cast<std::size_t>(n);
  }
  text.resize(done);
  return text;
}

// What a path given by the user is, following symbolic links.
enum class PathKind { missing, directory, regular_file, other };

// The kind of `path`; InputError naming `what` ("--out") and the path when it cannot be told:
// a loop of symbolic links, a folder on the way that cannot be searched.
inline PathKind path_kind(const std::filesystem::path& path, const std::string& what) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) {
    if (errno == ENOENT) return PathKind::missing;
    throw InputError(
        fmt::format("{} '{}': {}", what, path.string(), input_file_detail::open_problem(errno)));
  }
  if (S_ISDIR(status.st_mode)) return PathKind::directory;
  if (S_ISREG(status.st_mode)) return PathKind::regular_file;
  return PathKind::other;
}

// Whether `path` names something (following symbolic links), without throwing: a loop of
// links or an unreadable folder is "something", which read_input_file then refuses in words.
inline bool path_exists(const std::filesystem::path& path) {
  struct stat status {};
  return ::stat(path.c_str(), &status) == 0 || errno != ENOENT;
}

}  // namespace tres::core
