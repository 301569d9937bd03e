#include "render/context.h"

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
