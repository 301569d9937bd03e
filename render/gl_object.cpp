#include "render/gl_object.h"

namespace flurry::render {

GlRenderbuffer colorTarget(const GlFunctions& gl, GlFramebuffer& fbo, int w, int h, int samples) {
  GlRenderbuffer rb;
  gl.GenFramebuffers(1, fbo.fresh(gl));
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.GenRenderbuffers(1, rb.fresh(gl));
  gl.BindRenderbuffer(GL_RENDERBUFFER, rb);
  if (samples > 1)
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
  else
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  return rb;
}

GlTexture colorTexture(const GlFunctions& gl, GlFramebuffer& fbo, int w, int h) {
  GlTexture texture;
  gl.GenTextures(1, texture.fresh(gl));
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.BindTexture(GL_TEXTURE_2D, 0);
  gl.GenFramebuffers(1, fbo.fresh(gl));
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  return texture;
}

}  // namespace flurry::render
