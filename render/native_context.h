// What a backend provides: a current context and its GetProcAddress. No GL headers here, so the
// OSMesa backend (which must include GL/gl.h) never meets glcorearb.h.
#pragma once

#include <memory>
#include <string>

namespace flurry::render {

class NativeContext {
 public:
  virtual ~NativeContext() = default;
  virtual const char* name() const = 0;
  virtual void* getProcAddress(const char* function) const = 0;
};

std::unique_ptr<NativeContext> createOSMesaNative(std::string& error);
std::unique_ptr<NativeContext> createEglNative(std::string& error);

}  // namespace flurry::render
