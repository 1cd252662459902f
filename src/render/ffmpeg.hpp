#pragma once
// Video and picture files through Debian's `ffmpeg` program: raw RGB frames go down a pipe,
// ffmpeg encodes them (MP4 with H.264, GIF with a palette of its own, PNG). One encoder for
// every format. ffmpeg is started with posix_spawnp and an argument list, never a shell, so
// no file name can inject a command.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace tres::render {

// An RGB picture, 3 bytes per pixel, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* row(int y) { return rgb.data() + static_cast<std::size_t>(y) * width * 3; }
  const std::uint8_t* row(int y) const {
    return rgb.data() + static_cast<std::size_t>(y) * width * 3;
  }
};

enum class OutputFormat { mp4, gif, png };

// By the file's extension (.mp4, .gif, .png, any case); throws core::InputError otherwise.
OutputFormat output_format(const std::filesystem::path& file);

// Writes one file: frames are piped to ffmpeg as they come, into a temporary file next to the
// target that is renamed to it only once ffmpeg has succeeded, so a failure leaves nothing
// half-written. A PNG holds exactly one frame. Throws std::runtime_error naming the cause
// (ffmpeg missing, ffmpeg failing: its own messages are on standard error).
class FfmpegWriter {
 public:
  FfmpegWriter(const std::filesystem::path& file, int width, int height, double fps);
  ~FfmpegWriter();  // without finish(): stops ffmpeg and removes the temporary file
  FfmpegWriter(const FfmpegWriter&) = delete;
  FfmpegWriter& operator=(const FfmpegWriter&) = delete;

  void write(const Image& frame);
  void finish();

 private:
  void abandon() noexcept;

  std::filesystem::path file_, partial_;
  OutputFormat format_;
  int width_, height_;
  int frames_ = 0;
  pid_t pid_ = -1;
  int pipe_ = -1;
};

struct VideoInfo {
  int width = 0, height = 0;
};

// Size of the first video stream, by ffprobe.
VideoInfo probe_video(const std::filesystem::path& file);

// Every frame of the file decoded back to RGB, by ffmpeg (for checks and tests).
std::vector<Image> decode_frames(const std::filesystem::path& file);

}  // namespace tres::render
