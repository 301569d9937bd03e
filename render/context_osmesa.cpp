// OSMesa backend. This file includes GL/gl.h (through osmesa.h) and so must not include
// glcorearb.h-based headers beyond the context interface's function table.
#define GL_GLEXT_PROTOTYPES 0
#include <GL/osmesa.h>

#include <vector>

#include "render/native_context.h"

namespace flurry::render {
namespace {

class OSMesaContextImpl final : public NativeContext {
 public:
  ~OSMesaContextImpl() override {
    if (ctx_) OSMesaDestroyContext(ctx_);
  }
  const char* name() const override { return "osmesa"; }
  void* getProcAddress(const char* f) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(f));
  }

  bool init(std::string& error) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) {
      error =
          "OSMesaCreateContextAttribs could not make a 3.3 compatibility context (Mesa with "
          "llvmpipe needed: apt-get install libosmesa6)";
      return false;
    }
    // The default framebuffer is never drawn to (flurry uses its own FBOs); it only has to exist.
    buffer_.assign(16 * 16, 0);
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16)) {
      error = "OSMesaMakeCurrent failed";
      return false;
    }
    return true;
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned int> buffer_;
};

}  // namespace

std::unique_ptr<NativeContext> createOSMesaNative(std::string& error) {
  auto c = std::make_unique<OSMesaContextImpl>();
  if (!c->init(error)) return nullptr;
  return c;
}

}  // namespace flurry::render
