#include "render/ffmpeg.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.hpp"

extern char** environ;

namespace tres::render {
namespace fs = std::filesystem;
namespace {

constexpr const char* kInstallHint =
    "install Debian's ffmpeg (apt-get install ffmpeg, or run scripts/setup.sh as root)";

// ffmpeg reads "file:NAME" as a file whatever NAME looks like (a leading '-', a colon).
std::string ffmpeg_file(const fs::path& path) {
  return fmt::format("file:{}", path.string());
}

enum class PipeEnd { child_stdin, child_stdout };

struct Child {
  pid_t pid = -1;
  int fd = -1;  // our end of the pipe
};

// Starts `args` (args[0] is looked up on PATH) with one of its standard streams on a pipe.
Child spawn(const std::vector<std::string>& args, PipeEnd end) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe");
  const int child_fd = end == PipeEnd::child_stdin ? fds[0] : fds[1];
  const int our_fd = end == PipeEnd::child_stdin ? fds[1] : fds[0];
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, child_fd, end == PipeEnd::child_stdin ? 0 : 1);
  if (end == PipeEnd::child_stdout)
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int status = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(child_fd);
  if (status != 0) {
    close(our_fd);
    if (status == ENOENT)
      throw std::runtime_error(
          fmt::format("'{}' was not found on PATH: {}", args[0], kInstallHint));
    throw std::system_error(status, std::generic_category(), "starting " + args[0]);
  }
  return {pid, our_fd};
}

// Waits for the child; an empty text when it exited with status 0, else what happened.
std::string wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return fmt::format("waitpid failed: {}", std::strerror(errno));
  if (WIFEXITED(status))
    return WEXITSTATUS(status) == 0 ? "" : fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {}", WTERMSIG(status));
  return "stopped";
}

std::string read_all(int fd) {
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n > 0) text.append(buffer, static_cast<std::size_t>(n));
    if (n == 0) break;
    if (n < 0 && errno != EINTR) break;
  }
  return text;
}

// Output of a command that writes to its standard output; throws when it fails.
std::string run_for_output(const std::vector<std::string>& args, const fs::path& file) {
  const Child child = spawn(args, PipeEnd::child_stdout);
  std::string out = read_all(child.fd);
  close(child.fd);
  if (const std::string failure = wait_for(child.pid); !failure.empty())
    throw std::runtime_error(fmt::format("{} could not read '{}' ({}; its messages are above)",
                                         args[0], file.string(), failure));
  return out;
}

// While alive, SIGPIPE is blocked in this thread: a write to a pipe whose reader died
// fails with EPIPE instead of killing the program. A SIGPIPE raised meanwhile is discarded.
class SigpipeBlocked {
 public:
  SigpipeBlocked() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &previous_);
  }
  ~SigpipeBlocked() {
    if (sigismember(&previous_, SIGPIPE)) return;  // was blocked already: not ours to discard
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE)) {
      const timespec now{0, 0};
      sigtimedwait(&pipe_, nullptr, &now);
    }
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  SigpipeBlocked(const SigpipeBlocked&) = delete;
  SigpipeBlocked& operator=(const SigpipeBlocked&) = delete;

 private:
  sigset_t pipe_, previous_;
};

std::vector<std::string> encoder_arguments(OutputFormat format, int width, int height, double fps,
                                           const fs::path& partial) {
  std::vector<std::string> args = {"ffmpeg",      "-hide_banner",
                                   "-loglevel",   "error",
                                   "-nostdin",    "-y",
                                   "-f",          "rawvideo",
                                   "-pix_fmt",    "rgb24",
                                   "-video_size", fmt::format("{}x{}", width, height),
                                   "-framerate",  fmt::format("{}", fps),
                                   "-i",          "pipe:0"};
  std::vector<std::string> output;
  switch (format) {
    case OutputFormat::mp4:
      output = {"-c:v", "libx264",   "-pix_fmt",   "yuv420p", "-crf",
                "20",   "-movflags", "+faststart", "-f",      "mp4"};
      break;
    case OutputFormat::gif:
      output = {"-filter_complex",
                "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse",
                "-loop",
                "0",
                "-f",
                "gif"};
      break;
    case OutputFormat::png:
      output = {"-frames:v", "1", "-c:v", "png", "-update", "1", "-f", "image2"};
      break;
  }
  args.insert(args.end(), output.begin(), output.end());
  args.push_back(ffmpeg_file(partial));
  return args;
}

}  // namespace

OutputFormat output_format(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".mp4") return OutputFormat::mp4;
  if (ext == ".gif") return OutputFormat::gif;
  if (ext == ".png") return OutputFormat::png;
  throw core::InputError(
      fmt::format("cannot tell what to write to '{}': the file name must end in .mp4 (video), .gif "
                  "(animation) or .png (a strip of frames)",
                  file.string()));
}

FfmpegWriter::FfmpegWriter(const fs::path& file, int width, int height, double fps)
    : file_(file), format_(output_format(file)), width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw core::InputError(fmt::format("picture size {}x{} is not allowed", width, height));
  if (format_ == OutputFormat::mp4 && (width % 2 || height % 2))
    throw core::InputError(
        fmt::format("an MP4 needs an even width and height (got {}x{})", width, height));
  partial_ = file.parent_path() / fmt::format(".{}.partial", file.filename().string());
  const Child child =
      spawn(encoder_arguments(format_, width, height, fps, partial_), PipeEnd::child_stdin);
  pid_ = child.pid;
  pipe_ = child.fd;
}

FfmpegWriter::~FfmpegWriter() {
  abandon();
}

void FfmpegWriter::abandon() noexcept {
  if (pipe_ >= 0) close(pipe_);
  pipe_ = -1;
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    wait_for(pid_);
  }
  pid_ = -1;
  std::error_code ignored;
  if (!partial_.empty()) fs::remove(partial_, ignored);
}

void FfmpegWriter::write(const Image& frame) {
  if (pipe_ < 0) throw std::logic_error("FfmpegWriter::write after finish");
  if (frame.width != width_ || frame.height != height_)
    throw std::logic_error(fmt::format("frame of {}x{} given to a {}x{} file", frame.width,
                                       frame.height, width_, height_));
  if (format_ == OutputFormat::png && frames_ == 1)
    throw std::logic_error("a PNG file holds one picture");
  const SigpipeBlocked blocked;
  const std::uint8_t* data = frame.rgb.data();
  std::size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      close(pipe_);
      pipe_ = -1;
      const std::string failure = wait_for(pid_);
      pid_ = -1;
      abandon();
      throw std::runtime_error(fmt::format(
          "ffmpeg stopped taking frames for '{}' ({}; {}; its messages are above)", file_.string(),
          std::strerror(error), failure.empty() ? "it exited" : failure));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void FfmpegWriter::finish() {
  if (pipe_ < 0) throw std::logic_error("FfmpegWriter::finish called twice");
  close(pipe_);
  pipe_ = -1;
  const std::string failure = wait_for(pid_);
  pid_ = -1;
  if (!failure.empty()) {
    abandon();
    throw std::runtime_error(fmt::format("ffmpeg could not write '{}' ({}; its messages are above)",
                                         file_.string(), failure));
  }
  std::error_code error;
  fs::rename(partial_, file_, error);
  if (error) {
    abandon();
    throw std::runtime_error(fmt::format("cannot write '{}': {}", file_.string(), error.message()));
  }
  partial_.clear();
}

VideoInfo probe_video(const fs::path& file) {
  const std::string out =
      run_for_output({"ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                      "stream=width,height", "-of", "csv=p=0", ffmpeg_file(file)},
                     file);
  VideoInfo info;
  if (std::sscanf(out.c_str(), "%d,%d", &info.width, &info.height) != 2)
    throw std::runtime_error(
        fmt::format("ffprobe found no picture in '{}' (it said: {})", file.string(), out));
  return info;
}

std::vector<Image> decode_frames(const fs::path& file) {
  const VideoInfo info = probe_video(file);
  const std::string raw =
      run_for_output({"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-i",
                      ffmpeg_file(file), "-f", "rawvideo", "-pix_fmt", "rgb24", "pipe:1"},
                     file);
  const std::size_t frame_bytes = static_cast<std::size_t>(info.width) * info.height * 3;
  if (frame_bytes == 0 || raw.size() % frame_bytes != 0)
    throw std::runtime_error(fmt::format("'{}' decoded to {} bytes, not whole {}x{} frames",
                                         file.string(), raw.size(), info.width, info.height));
  std::vector<Image> frames;
  for (std::size_t at = 0; at < raw.size(); at += frame_bytes) {
    Image image(info.width, info.height);
    std::memcpy(image.rgb.data(), raw.data() + at, frame_bytes);
    frames.push_back(std::move(image));
  }
  return frames;
}

}  // namespace tres::render
