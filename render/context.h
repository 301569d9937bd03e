// A headless GL 3.3+ compatibility-profile context (the core API flurry uses, plus the plain
// non-sprite points that llvmpipe rasterises as cheap rectangles: see shaders/points.vert),
// from one of two backends behind one interface:
//  - OSMesa (Mesa's off-screen library; llvmpipe on the CPU). Removed in Mesa 25.1.
//  - EGL surfaceless (EGL_PLATFORM_SURFACELESS_MESA): works where OSMesa is gone and on
//    machines with a GPU driver.
// Either way flurry draws into its own framebuffer objects, never a window.
#pragma once

#include <memory>
#include <string>

#include "base/error.h"
#include "render/gl_functions.h"
#include "render/native_context.h"

namespace flurry::render {

enum class Backend { Auto, OSMesa, Egl };

// --gl's value as a Backend: "osmesa", "egl", and "auto" (the only other value the options allow).
inline Backend backendNamed(const std::string& gl) {
  return gl == "osmesa" ? Backend::OSMesa : gl == "egl" ? Backend::Egl : Backend::Auto;
}

class GlContext {
 public:
  explicit GlContext(std::unique_ptr<NativeContext> native) : native_(std::move(native)) {}
  std::string backendName() const { return native_->name(); }
  const GlFunctions& gl() const { return gl_; }
  GlFunctions& functions() { return gl_; }
  const NativeContext& native() const { return *native_; }

 private:
  std::unique_ptr<NativeContext> native_;
  GlFunctions gl_;
};

// A context, or NoGl saying which backend failed, why, and what to install.
using ContextResult = Result<std::unique_ptr<GlContext>>;

// Where llvmpipe rasterises. Caller: on the thread that draws, which is cheapest in CPU when a
// frame is many small primitives (setup-bound): llvmpipe's own threads would read each binned
// primitive from another core's cache. Threads: llvmpipe's rasteriser threads (one per core),
// faster when a frame is fill-bound, as with 4x MSAA. Decided by the first context of a process
// (LP_NUM_THREADS, which a user's own setting overrides); drivers other than llvmpipe ignore it.
enum class Raster { Caller, Threads };
// Threads for multisampled frames (fill-bound), Caller otherwise: measured in context.cpp.
inline Raster rasterFor(bool msaa) {
  return msaa ? Raster::Threads : Raster::Caller;
}

// Auto tries OSMesa, then EGL. One context per process at a time.
ContextResult createContext(Backend backend, Raster raster = Raster::Caller);

}  // namespace flurry::render
