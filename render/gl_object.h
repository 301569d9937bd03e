// GL object names owned by RAII wrappers: each is deleted once, when its owner goes, and never
// leaks on an early return (a shader that fails to link, a framebuffer that is incomplete).
// The context must outlive them; the Renderer's owner guarantees it.
#pragma once

#include <utility>

#include "render/gl_functions.h"

namespace flurry::render {

enum class GlKind { Buffer, VertexArray, Framebuffer, Renderbuffer, Texture, Program, Shader };

template <GlKind Kind>
class GlObject {
 public:
  GlObject() = default;
  GlObject(const GlFunctions& gl, GLuint id) : gl_(&gl), id_(id) {}
  ~GlObject() { reset(); }
  GlObject(GlObject&& other) noexcept : gl_(other.gl_), id_(std::exchange(other.id_, 0)) {}
  GlObject& operator=(GlObject&& other) noexcept {
    if (this != &other) {
      reset();
      gl_ = other.gl_;
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;

  GLuint id() const { return id_; }
  operator GLuint() const { return id_; }  // for the GL calls that take the name
  // Where a Gen* call writes a new name, this one's previous name deleted first.
  GLuint* fresh(const GlFunctions& gl) {
    reset();
    gl_ = &gl;
    return &id_;
  }
  void reset() {
    if (!id_) return;
    switch (Kind) {  // no default: a new kind without its delete does not compile
      case GlKind::Buffer:
        gl_->DeleteBuffers(1, &id_);
        break;
      case GlKind::VertexArray:
        gl_->DeleteVertexArrays(1, &id_);
        break;
      case GlKind::Framebuffer:
        gl_->DeleteFramebuffers(1, &id_);
        break;
      case GlKind::Renderbuffer:
        gl_->DeleteRenderbuffers(1, &id_);
        break;
      case GlKind::Texture:
        gl_->DeleteTextures(1, &id_);
        break;
      case GlKind::Program:
        gl_->DeleteProgram(id_);
        break;
      case GlKind::Shader:
        gl_->DeleteShader(id_);
        break;
    }
    id_ = 0;
  }

 private:
  const GlFunctions* gl_ = nullptr;
  GLuint id_ = 0;
};

using GlBuffer = GlObject<GlKind::Buffer>;
using GlVertexArray = GlObject<GlKind::VertexArray>;
using GlFramebuffer = GlObject<GlKind::Framebuffer>;
using GlRenderbuffer = GlObject<GlKind::Renderbuffer>;
using GlTexture = GlObject<GlKind::Texture>;
using GlProgram = GlObject<GlKind::Program>;
using GlShader = GlObject<GlKind::Shader>;

// A w x h RGBA8 renderbuffer (multisampled for samples > 1) as the colour attachment of a new
// framebuffer `fbo`, which stays bound.
GlRenderbuffer colorTarget(const GlFunctions& gl, GlFramebuffer& fbo, int w, int h, int samples);
// An RGBA8 texture of w x h (nearest filtering) as the colour attachment of a new framebuffer
// `fbo`, which stays bound.
GlTexture colorTexture(const GlFunctions& gl, GlFramebuffer& fbo, int w, int h);

}  // namespace flurry::render
