#include "harness/run_directory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <mutex>
#include <stdexcept>

#include "core/clock.hpp"
#include "core/input_file.hpp"

namespace tres::harness {
namespace fs = std::filesystem;

namespace {

// While any guard is alive, SIGINT, SIGTERM and SIGHUP wait: a file being replaced is never
// left half done by Ctrl-C. The signal is delivered (default action) when the last guard ends.
// One count for the process: threads writing at once (a campaign) must not save each other's
// deferring handler as "previous" and leave it installed, which swallowed SIGTERM for good.
class DeferSignals {
 public:
  DeferSignals() {
    const std::lock_guard lock(mutex_);
    if (guards_++ > 0) return;
    pending_ = 0;
    struct sigaction deferring {};
    deferring.sa_handler = [](int signal) { pending_ = signal; };
    sigemptyset(&deferring.sa_mask);
    for (std::size_t i = 0; i < kSignals.size(); ++i)
      sigaction(kSignals[i], &deferring, &previous_[i]);
  }
  ~DeferSignals() {
    int signal = 0;
    {
      const std::lock_guard lock(mutex_);
      if (--guards_ > 0) return;
      for (std::size_t i = 0; i < kSignals.size(); ++i)
        sigaction(kSignals[i], &previous_[i], nullptr);
      signal = pending_;
    }
    if (signal) std::raise(signal);
  }
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  static inline std::mutex mutex_;
  static inline int guards_ = 0;
  static inline volatile std::sig_atomic_t pending_ = 0;
  static inline std::array<struct sigaction, 3> previous_{};
};

void sync_directory(const fs::path& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_atomically(const fs::path& path, const std::string& text) {
  const DeferSignals defer;
  fs::path temporary = path;
  temporary += ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(core::system_error_text("cannot create", temporary));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      throw std::runtime_error(core::system_error_text("cannot write", temporary));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw std::runtime_error(core::system_error_text("cannot write", temporary));
  if (::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error(core::system_error_text("cannot rename to", path));
  sync_directory(path.has_parent_path() ? path.parent_path() : fs::path("."));
}

bool empty_directory(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error) &&
         fs::directory_iterator(path, error) == fs::directory_iterator() && !error;
}

std::string file_name_part(const std::string& damage) {
  std::string text = damage.ends_with(".json") ? fs::path(damage).stem().string() : damage;
  for (char& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '+' &&
        c != '_')
      c = '_';
  if (text.size() > 60) text.resize(60);
  if (text.empty() || text.front() == '.' || text.front() == '-') text = "_" + text;
  return text;
}

fs::path create_run_directory(const std::optional<std::string>& out, const std::string& base_name) {
  if (out) {
    const fs::path dir = *out;
    if (core::path_kind(dir, "--out") != core::PathKind::missing) {
      if (!empty_directory(dir))
        throw core::InputError(fmt::format(
            "--out '{}' exists and is not an empty directory: choose a new one, or continue "
            "that run with --resume",
            dir.string()));
    } else {
      std::error_code error;
      fs::create_directories(dir, error);
      if (error)
        throw core::InputError(
            fmt::format("--out '{}': cannot create it ({})", dir.string(), error.message()));
    }
    return dir;
  }
  const std::string base = "runs/" + base_name;
  std::error_code error;
  fs::create_directories("runs", error);
  if (error)
    throw core::InputError(fmt::format(
        "cannot create the folder 'runs' for the run ({}): give a run directory with --out",
        error.message()));
  for (int attempt = 1;; ++attempt) {
    const fs::path dir = attempt == 1 ? base : fmt::format("{}-{}", base, attempt);
    if (fs::create_directory(dir, error)) return dir;
    if (error)
      throw core::InputError(
          fmt::format("cannot create the run directory '{}' ({}): give one "
                      "with --out",
                      dir.string(), error.message()));
  }
}

}  // namespace tres::harness
