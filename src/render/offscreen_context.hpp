#pragma once
// An OpenGL context without a display, for MuJoCo's renderer: Mesa's EGL (surfaceless
// platform first, then EGL devices, then the default display). The context is current in
// the thread that made it, and only there may it be used.
#include <stdexcept>
#include <string>

namespace tres::render {

// No offscreen OpenGL context could be had; the message says what was tried and why.
class OffscreenUnavailable : public std::runtime_error {
 public:
  explicit OffscreenUnavailable(const std::string& message) : std::runtime_error(message) {}
};

class OffscreenContext {
 public:
  OffscreenContext();  // makes it current in this thread; throws OffscreenUnavailable
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  const std::string& description() const { return description_; }  // e.g. "EGL surfaceless"

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

}  // namespace tres::render
