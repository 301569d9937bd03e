#include "render/gl_functions.h"

namespace flurry::render {

const char* GlFunctions::load(GetProc getProc) {
#define FLURRY_GL_LOAD(type, name)                    \
  name = reinterpret_cast<type>(getProc("gl" #name)); \
  if (!name) return "gl" #name;
  FLURRY_GL_FUNCTIONS(FLURRY_GL_LOAD)
#undef FLURRY_GL_LOAD
  return nullptr;
}

}  // namespace flurry::render
