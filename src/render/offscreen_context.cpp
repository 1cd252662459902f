#include "render/offscreen_context.hpp"

#include <array>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <fmt/format.h>

namespace tres::render {
namespace {

struct Candidate {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string name;
};

// Displays worth trying, best first: none of them needs a window system.
std::vector<Candidate> candidate_displays() {
  std::vector<Candidate> candidates;
  const auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platform_display) {
    candidates.push_back(
        {platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
         "EGL surfaceless"});
    const auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    std::array<EGLDeviceEXT, 8> devices{};
    EGLint count = 0;
    if (query_devices && query_devices(devices.size(), devices.data(), &count))
      for (EGLint i = 0; i < count; ++i)
        candidates.push_back({platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                              fmt::format("EGL device {}", i)});
  }
  candidates.push_back({eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display"});
  return candidates;
}

// A desktop OpenGL context current on `display` with no surface, or the reason why not.
std::string try_display(EGLDisplay display, EGLContext& context) {
  if (display == EGL_NO_DISPLAY) return "no display";
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor))
    return fmt::format("eglInitialize failed (0x{:x})", eglGetError());
  const EGLint attributes[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE,
                               24, EGL_STENCIL_SIZE, 8, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                               // Surfaceless platforms offer no window configurations.
                               EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &configs) || configs < 1)
    return "no configuration with desktop OpenGL and a depth buffer";
  if (!eglBindAPI(EGL_OPENGL_API)) return "desktop OpenGL is not offered";
  context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT)
    return fmt::format("eglCreateContext failed (0x{:x})", eglGetError());
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const EGLint error = eglGetError();
    eglDestroyContext(display, context);
    context = EGL_NO_CONTEXT;
    return fmt::format("eglMakeCurrent without a surface failed (0x{:x})", error);
  }
  return "";
}

}  // namespace

OffscreenContext::OffscreenContext() {
  std::vector<std::string> failures;
  for (const Candidate& candidate : candidate_displays()) {
    EGLContext context = EGL_NO_CONTEXT;
    const std::string failure = try_display(candidate.display, context);
    if (failure.empty()) {
      display_ = candidate.display;
      context_ = context;
      description_ = candidate.name;
      return;
    }
    failures.push_back(fmt::format("{}: {}", candidate.name, failure));
  }
  throw OffscreenUnavailable(fmt::format(
      "no offscreen OpenGL context could be made ({}); rendering needs Mesa's EGL (Debian "
      "packages libegl1, libegl-mesa0 and libgl1-mesa-dri: run scripts/setup.sh as root)",
      fmt::join(failures, "; ")));
}

OffscreenContext::~OffscreenContext() {
  // The display stays initialised: EGL displays are shared by the process.
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglReleaseThread();
}

}  // namespace tres::render
