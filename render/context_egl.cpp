// EGL surfaceless backend: a context with no surface at all, drawing into FBOs.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>

#include "render/native_context.h"

namespace flurry::render {
namespace {

class EglContextImpl final : public NativeContext {
 public:
  ~EglContextImpl() override {
    if (display_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(display_, ctx_);
      // No eglTerminate: the surfaceless display is one per process (eglGetPlatformDisplay
      // returns it again, eglInitialize on it is a no-op), and terminating dlclose()s the driver,
      // after which LeakSanitizer can no longer attribute Mesa's own process-lifetime allocations.
    }
  }
  const char* name() const override { return "egl"; }
  void* getProcAddress(const char* f) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(f));
  }

  bool init(std::string& error) {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!clientExtensions || !std::strstr(clientExtensions, "EGL_MESA_platform_surfaceless")) {
      error = "EGL_MESA_platform_surfaceless is not available (install libegl-mesa0)";
      return false;
    }
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!getPlatformDisplay) {
      error = "eglGetPlatformDisplayEXT is missing";
      return false;
    }
    display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
      error = "eglInitialize failed on the surfaceless platform (install libegl-mesa0)";
      display_ = EGL_NO_DISPLAY;
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      error = "eglBindAPI(EGL_OPENGL_API) failed: this EGL has no desktop GL";
      return false;
    }
    // The default EGL_SURFACE_TYPE is EGL_WINDOW_BIT, which a surfaceless display never has;
    // ask for pbuffer configs, or take none at all where EGL_KHR_no_config_context allows it.
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, configAttribs, &config, 1, &count) || count < 1) {
      const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
      if (!extensions || !std::strstr(extensions, "EGL_KHR_no_config_context")) {
        error = "no EGL config with desktop OpenGL on the surfaceless platform";
        return false;
      }
      config = EGL_NO_CONFIG_KHR;
    }
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     3,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     3,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                     EGL_NONE};
    ctx_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttribs);
    if (ctx_ == EGL_NO_CONTEXT) {
      error = "eglCreateContext could not make a 3.3 compatibility context";
      return false;
    }
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) {
      error = "eglMakeCurrent without a surface failed (EGL_KHR_surfaceless_context missing?)";
      return false;
    }
    return true;
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<NativeContext> createEglNative(std::string& error) {
  auto c = std::make_unique<EglContextImpl>();
  if (!c->init(error)) return nullptr;
  return c;
}

}  // namespace flurry::render
