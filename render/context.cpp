#include "render/context.h"

#include <malloc.h>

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

}  // namespace

ContextResult createContext(Backend backend) {
  // llvmpipe allocates and frees tens of MB of binned commands every frame; with glibc's
  // defaults each big block is a fresh mmap whose pages fault in again (measured: 1e5 points
  // without MSAA spent 1.9 s of 5.7 s CPU in the kernel over 60 frames, twice the wall time).
  // Keeping freed memory in the process makes the next frame reuse it.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // llvmpipe rasterises on the calling thread when LP_NUM_THREADS is 0. Its own threads read
  // every binned primitive from another core's cache: bench/render_frame SnowFrame took 41 ms of
  // CPU (27 ms wall) a frame with 2 rasteriser threads, 20 ms (20 ms wall) on the calling
  // thread. flurry keeps the other core busy simulating and encoding, so CPU is what counts. A
  // user's LP_NUM_THREADS wins; drivers other than llvmpipe ignore it.
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  ContextResult r;
  std::string osmesaError, eglError;
  if (backend == Backend::OSMesa || backend == Backend::Auto) {
    r.context = wrap(createOSMesaNative(osmesaError), osmesaError);
    if (r.context) return r;
  }
  if (backend == Backend::Egl || backend == Backend::Auto) {
    r.context = wrap(createEglNative(eglError), eglError);
    if (r.context) return r;
  }
  if (!osmesaError.empty()) r.error += "OSMesa backend: " + osmesaError;
  if (!eglError.empty())
    r.error += (r.error.empty() ? "" : "; ") + std::string("EGL backend: ") + eglError;
  return r;
}

}  // namespace flurry::render
