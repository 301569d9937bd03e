#include "render/context.h"

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace flurry::render {
namespace {

const NativeContext* gCurrent = nullptr;  // GetProcAddress needs a plain function pointer

std::unique_ptr<GlContext> wrap(std::unique_ptr<NativeContext> native, std::string& error) {
  if (!native) return nullptr;
  gCurrent = native.get();
  auto context = std::make_unique<GlContext>(std::move(native));
  if (const char* missing = context->functions().load(
          [](const char* name) { return gCurrent->getProcAddress(name); })) {
    error = std::string("missing GL entry point ") + missing;
    return nullptr;
  }
  return context;
}

// Some Mesa drivers crash inside OSMesaCreateContext instead of failing (GALLIUM_DRIVER=zink
// or a name Mesa does not know: a segfault in libOSMesa). When the user chose a driver, a child
// process tries first; only when it lives does this process make its own. The child costs one
// more Mesa start-up (~60 ms here, from strace's fork and exit times), so Mesa's own choice,
// which works, is not probed. False with why, when the child was killed.
bool osmesaSurvivesAChild(std::string& error) {
  if (!std::getenv("GALLIUM_DRIVER") && !std::getenv("MESA_LOADER_DRIVER_OVERRIDE")) return true;
  std::fflush(nullptr);  // the child must not write the parent's buffered output again
  const pid_t child = fork();
  if (child < 0) return true;  // cannot ask: try in-process as before
  if (child == 0) {
    // A crash must kill the child by its signal, not go to a handler that exits with a code
    // (AddressSanitizer's reports and exits 1, which reads as "no context").
    for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) std::signal(sig, SIG_DFL);
    std::string ignored;
    _exit(createOSMesaNative(ignored) ? 0 : 1);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFSIGNALED(status)) return true;
  const char* driver = std::getenv("GALLIUM_DRIVER");
  error =
      "libOSMesa crashed (signal " + std::to_string(WTERMSIG(status)) + ") creating a context" +
      (driver ? std::string(" with GALLIUM_DRIVER=") + driver + "; unset it or set it to llvmpipe"
              : std::string("; check the Mesa installation"));
  return false;
}

}  // namespace

ContextResult createContext(Backend backend, Raster raster) {
  // llvmpipe allocates and frees tens of MB of binned commands every frame; with glibc's
  // defaults each big block is a fresh mmap whose pages fault in again (measured: 1e5 points
  // without MSAA spent 1.9 s of 5.7 s CPU in the kernel over 60 frames, twice the wall time).
  // Keeping freed memory in the process makes the next frame reuse it.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Raster::Caller, measured: bench/render_frame SnowFrame (1e5 small sprites, no MSAA) took
  // 20 ms of CPU and 20 ms wall a frame on the calling thread, 41 ms of CPU and 27 ms wall with
  // llvmpipe's 2 threads; scenes/cloth_drape.toml (4x MSAA) renders in 14.0 s on the calling
  // thread and 11.0 s with the threads.
  if (raster == Raster::Caller) setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  std::string osmesaError, eglError;
  if (backend == Backend::OSMesa || backend == Backend::Auto)
    if (osmesaSurvivesAChild(osmesaError))
      if (auto context = wrap(createOSMesaNative(osmesaError), osmesaError)) return context;
  if (backend == Backend::Egl || backend == Backend::Auto)
    if (auto context = wrap(createEglNative(eglError), eglError)) return context;
  std::string why;
  if (!osmesaError.empty()) why += "OSMesa backend: " + osmesaError;
  if (!eglError.empty()) why += (why.empty() ? "" : "; ") + std::string("EGL backend: ") + eglError;
  return Error{ErrorKind::NoGl, why, {}};
}

}  // namespace flurry::render
