#include "render/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace flurry::render {

namespace shaders {
extern const char* const points_vert;
extern const char* const points_frag;
extern const char* const sprites_frag;
extern const char* const tent_frag;
extern const char* const lines_vert;
extern const char* const lines_frag;
extern const char* const background_vert;
extern const char* const background_frag;
extern const char* const layer_frag;
}  // namespace shaders

namespace {

GlShader compile(const GlFunctions& gl, GLenum type, const char* source, std::string& error) {
  GlShader shader(gl, gl.CreateShader(type));
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
    error = std::string("shader compilation failed: ") + log;
    return {};
  }
  return shader;
}

GlProgram link(const GlFunctions& gl, const char* vert, const char* frag, std::string& error) {
  GlProgram program(gl, gl.CreateProgram());
  const GlShader stages[2] = {compile(gl, GL_VERTEX_SHADER, vert, error),
                              compile(gl, GL_FRAGMENT_SHADER, frag, error)};
  if (!stages[0] || !stages[1]) return {};
  for (const GlShader& s : stages) gl.AttachShader(program, s);
  gl.LinkProgram(program);  // the shaders are deleted with `stages`, once linked
  GLint ok = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
    error = std::string("shader link failed: ") + log;
    return {};
  }
  return program;
}

// A w x h RGBA8 renderbuffer (multisampled for samples > 1) as the colour attachment of a new
// framebuffer `fbo`, which stays bound.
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

// An RGBA8 texture of w x h (nearest filtering) as the colour attachment of a new framebuffer,
// which stays bound.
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

}  // namespace

void setLineAttributes(const GlFunctions& gl) {
  // One instance per segment: attributes 0-1 read its first vertex, 2-3 its second.
  const GLsizei stride = 2 * sizeof(sim::LineVertex);
  const std::size_t b = sizeof(sim::LineVertex);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  gl.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<void*>(12));
  gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(b));
  gl.VertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<void*>(b + 12));
  for (GLuint a = 0; a < 4; ++a) {
    gl.EnableVertexAttribArray(a);
    gl.VertexAttribDivisor(a, 1);
  }
}

Limits queryLimits(const GlFunctions& gl) {
  Limits l;
  GLint renderbuffer = 0, viewport[2] = {0, 0};
  gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
  gl.GetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  l.maxImageSize = std::min({renderbuffer, viewport[0], viewport[1]});
  // Points are drawn plain (the aliased range) or as sprites (GL_POINT_SIZE_RANGE): the
  // smaller of the two limits holds for both.
  constexpr GLenum kAliasedPointSizeRange = 0x846D;  // compatibility profile, not glcorearb.h
  GLfloat range[2] = {1, 1}, aliased[2] = {1, 1};
  gl.GetFloatv(GL_POINT_SIZE_RANGE, range);
  gl.GetFloatv(kAliasedPointSizeRange, aliased);
  l.maxPointSize = std::min(range[1], aliased[1]);
  return l;
}

Result<std::unique_ptr<Renderer>> Renderer::create(GlContext& context, int width, int height,
                                                   bool msaa) {
  std::unique_ptr<Renderer> r(new Renderer(context));
  if (Status made = r->init(width, height, msaa); !made) return made.error();
  return r;
}

Status Renderer::init(int width, int height, bool msaa) {
  limits_ = queryLimits(gl_);
  if (width < 1 || height < 1 || width > limits_.maxImageSize || height > limits_.maxImageSize)
    return badInput("image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is outside what this GL can render (1 to " +
                    std::to_string(limits_.maxImageSize) + " per side)");
  auto noGl = [](std::string message) { return Error{ErrorKind::NoGl, std::move(message), {}}; };
  std::string error;
  width_ = width;
  height_ = height;
  msaa_ = msaa;
  color_ = colorTarget(gl_, fbo_, width, height, 1);
  if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return noGl("framebuffer incomplete");
  if (msaa) {
    msColor_ = colorTarget(gl_, msFbo_, width, height, 4);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return noGl("4x multisampled framebuffer incomplete (try --no-msaa)");
  }
  pointProgram_ = link(gl_, shaders::points_vert, shaders::points_frag, error);
  tentProgram_ = link(gl_, shaders::points_vert, shaders::tent_frag, error);
  spriteProgram_ = link(gl_, shaders::points_vert, shaders::sprites_frag, error);
  lineProgram_ = link(gl_, shaders::lines_vert, shaders::lines_frag, error);
  backgroundProgram_ = link(gl_, shaders::background_vert, shaders::background_frag, error);
  layerProgram_ = link(gl_, shaders::background_vert, shaders::layer_frag, error);
  if (!pointProgram_ || !tentProgram_ || !spriteProgram_ || !lineProgram_ || !backgroundProgram_ ||
      !layerProgram_)
    return noGl(error);

  gl_.GenVertexArrays(1, pointVao_.fresh(gl_));
  gl_.GenBuffers(1, pointVbo_.fresh(gl_));
  gl_.BindVertexArray(pointVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, pointVbo_);
  const GLsizei ps = sizeof(sim::PointVertex);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, ps, reinterpret_cast<void*>(0));
  gl_.VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, ps, reinterpret_cast<void*>(12));
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, ps, reinterpret_cast<void*>(16));
  for (GLuint a = 0; a < 3; ++a) gl_.EnableVertexAttribArray(a);

  gl_.GenVertexArrays(1, lineVao_.fresh(gl_));
  gl_.GenBuffers(1, lineVbo_.fresh(gl_));
  gl_.BindVertexArray(lineVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
  setLineAttributes(gl_);

  gl_.GenVertexArrays(1, emptyVao_.fresh(gl_));
  gl_.BindVertexArray(0);
  if (msaa) spriteShift_ = measureSpriteShift();
  if (GLenum e = gl_.GetError(); e != GL_NO_ERROR)
    return noGl("GL error " + std::to_string(e) + " while setting up the renderer");
  return {};
}

// llvmpipe draws multisampled point sprites about half a pixel up and left of their centres
// (lp_setup_point offsets the square by half a pixel although its samples are already placed
// from the pixel corner); another driver need not. So the offset is measured once, here: five
// white 6 px sprites on black at known sub-pixel centres, the mean of their centroids' offsets
// rounded to 1/8 px, undone in points.vert (uSpriteShift) from then on. Deterministic: the same
// GL gives the same shift.
Eigen::Vector2f Renderer::measureSpriteShift() {
  if (width_ < 64 || height_ < 16) return {0, 0};
  View v;
  v.msaa = true;
  v.camera.kind = Camera::Kind::Orthographic;
  v.camera.position = {0, 0, 5};
  v.camera.lookAt = {0, 0, 0};
  v.camera.rect = {0, float(width_), 0, float(height_)};  // 1 px a unit
  const Eigen::Matrix4f m = cameraMatrices(v.camera, width_, height_, 0).viewProjection;
  sim::DrawList list;
  std::vector<Eigen::Vector2d> centres;  // in image pixels, rows down
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector4f world(float(width_) * (k + 1) / 6.0f + 0.3f + 0.1f * float(k),
                                float(height_) / 2 + 0.2f + 0.13f * float(k), 0, 1);
    const Eigen::Vector4f c = m * world;
    centres.push_back({(c.x() / c.w() + 1) * 0.5 * width_, (1 - c.y() / c.w()) * 0.5 * height_});
    list.points.push_back({world.x(), world.y(), 0, 6, 255, 255, 255, 255});
  }
  Image image;
  render(list, v, 0, image);
  Eigen::Vector2d offset(0, 0);
  for (const Eigen::Vector2d& c : centres) {
    double sx = 0, sy = 0, sum = 0;
    for (int y = int(c.y()) - 6; y <= int(c.y()) + 6; ++y)
      for (int x = int(c.x()) - 6; x <= int(c.x()) + 6; ++x) {
        if (x < 0 || y < 0 || x >= width_ || y >= height_) continue;
        const double w = image.pixel(x, y)[0];
        sx += w * (x + 0.5);
        sy += w * (y + 0.5);
        sum += w;
      }
    if (sum <= 0) return {0, 0};  // nothing drawn: leave the sprites as GL puts them
    offset += Eigen::Vector2d(c.x() - sx / sum, c.y() - sy / sum) / double(centres.size());
  }
  return {float(std::round(offset.x() * 8) / 8), float(std::round(offset.y() * 8) / 8)};
}

void Renderer::drawBackground(const View& view) {
  // A flat clear, or a vertical gradient drawn as one screen-covering triangle.
  gl_.Disable(GL_BLEND);
  if (view.backgroundTop == view.backgroundBottom) {
    gl_.ClearColor(view.backgroundTop.x(), view.backgroundTop.y(), view.backgroundTop.z(), 1);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
  } else {
    gl_.UseProgram(backgroundProgram_);
    const auto& t = view.backgroundBottom;  // swapped: clip-space y is flipped (see render)
    const auto& b = view.backgroundTop;
    gl_.Uniform3f(gl_.GetUniformLocation(backgroundProgram_, "uTop"), t.x(), t.y(), t.z());
    gl_.Uniform3f(gl_.GetUniformLocation(backgroundProgram_, "uBottom"), b.x(), b.y(), b.z());
    gl_.BindVertexArray(emptyVao_);
    gl_.DrawArrays(GL_TRIANGLES, 0, 3);
  }
}

void Renderer::setBlend(const View& view) {
  // Alpha: c = a src + (1 - a) dst. Additive (sparks): c = a src + dst. Alpha stays opaque.
  gl_.Enable(GL_BLEND);
  if (view.blend == Blend::Additive)
    gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE, GL_ZERO, GL_ONE);
  else
    gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
}

// GL_POINT_SPRITE: a compatibility context's switch (glext.h), absent from glcorearb.h.
constexpr GLenum kPointSprite = 0x8861;

void Renderer::drawPoints(const std::vector<sim::PointVertex>& points, const CameraMatrices& cam,
                          const std::vector<std::uint8_t>* exclude) {
  if (points.empty()) return;
  // Plain points (whole-pixel squares, llvmpipe's cheap rectangles) with the tent or the disc
  // cut from gl_FragCoord; into a multisampled target, point sprites with the disc from
  // gl_PointCoord.
  GLint samples = 0;  // of the framebuffer drawn to
  gl_.GetIntegerv(GL_SAMPLES, &samples);
  const bool sprites = samples > 1;
  if (sprites)
    gl_.Enable(kPointSprite);
  else
    gl_.Disable(kPointSprite);
  gl_.Enable(GL_PROGRAM_POINT_SIZE);
  gl_.BindVertexArray(pointVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, pointVbo_);
  const std::size_t small = visibleInTileOrder(
      points, cam.viewProjection, cam.pixelsPerUnit, width_, height_, orderPoints_, tileOrder_,
      visible_, exclude && !exclude->empty() ? exclude->data() : nullptr);
  const std::vector<sim::PointVertex>& drawn = visible_;
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(drawn.size() * sizeof(sim::PointVertex)), drawn.data(),
                 GL_STREAM_DRAW);
  // The small points first, as tents (with multisampling: 2 px sprites whose sample coverage
  // makes the tent), then the others as discs (sprites).
  const auto drawRange = [&](GLuint program, int kind, std::size_t first, std::size_t last) {
    if (first == last) return;
    gl_.UseProgram(program);
    gl_.UniformMatrix4fv(gl_.GetUniformLocation(program, "uViewProjection"), 1, GL_FALSE,
                         cam.viewProjection.data());
    gl_.Uniform1f(gl_.GetUniformLocation(program, "uPixelsPerUnit"), cam.pixelsPerUnit);
    gl_.Uniform1f(gl_.GetUniformLocation(program, "uMaxPointSize"), limits_.maxPointSize);
    gl_.Uniform2f(gl_.GetUniformLocation(program, "uViewportSize"), float(width_), float(height_));
    gl_.Uniform1i(gl_.GetUniformLocation(program, "uKind"), kind);
    gl_.Uniform2f(gl_.GetUniformLocation(program, "uSpriteShift"), spriteShift_.x(),
                  spriteShift_.y());
    // Batches with a flush after each: llvmpipe rasterises a batch while its binned primitives
    // are still in cache (bench/render_frame SnowFrame: 20 ms a frame in batches of 5,000, 35-39
    // ms in one draw).
    constexpr std::size_t kBatch = 5000;
    for (std::size_t begin = first; begin < last; begin += kBatch) {
      gl_.DrawArrays(GL_POINTS, GLint(begin), GLsizei(std::min(kBatch, last - begin)));
      gl_.Flush();
    }
  };
  if (sprites) {
    drawRange(spriteProgram_, 3, 0, small);
    drawRange(spriteProgram_, 2, small, drawn.size());
  } else {
    drawRange(tentProgram_, 1, 0, small);
    drawRange(pointProgram_, 0, small, drawn.size());
  }
}

// The background with the settled particles on it, kept in its own framebuffer while those
// points (compared byte for byte: ~2 MB for snow, a fraction of a millisecond), the camera and
// the background stay the same, copied under each frame. Comparing the content rather than
// trusting the key keeps the layer right for any caller, e.g. two simulations drawn in turn.
void Renderer::drawSettledLayer(const SettledLayer& layer, const View& view,
                                const CameraMatrices& cam, GLuint target) {
  if (!cacheFbo_) cacheColor_ = colorTarget(gl_, cacheFbo_, width_, height_, msaa_ ? 4 : 1);
  const auto& points = layer.points;
  const bool samePoints =  // memcmp wants non-null pointers, which empty vectors need not have
      cachePoints_.size() == points.size() &&
      (points.empty() || std::memcmp(cachePoints_.data(), points.data(),
                                     points.size() * sizeof(sim::PointVertex)) == 0);
  const bool fades = !layer.endAlpha.empty();
  const bool valid = cacheDrawn_ && !cacheAtTime_ && samePoints &&
                     cacheEndAlpha_ == layer.endAlpha && cacheCamera_ == cam.viewProjection &&
                     cacheTop_ == view.backgroundTop && cacheBottom_ == view.backgroundBottom;
  if (!valid) {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, cacheFbo_);
    drawBackground(view);
    setBlend(view);
    // An orbiting camera moves every frame, so the layer is never reused: it is drawn once with
    // each fading point at this frame's alpha instead of at both ends. Decided by the view, not
    // by what was drawn before, so that a --frame-range draws what the whole clip draws.
    cacheAtTime_ = fades && view.camera.orbitDegreesPerSecond != 0;
    if (cacheAtTime_) {
      endPoints_ = layer.points;
      for (std::size_t k = 0; k < endPoints_.size(); ++k) {
        const float a0 = endPoints_[k].a, a1 = layer.endAlpha[k];
        endPoints_[k].a = std::uint8_t(int(a0 + layer.mix * (a1 - a0) + 0.5f));
      }
      drawPoints(endPoints_, cam);
    } else {
      drawPoints(layer.points, cam);
      if (fades) drawEndLayer(layer, view, cam);
    }
    cachePoints_ = points;
    cacheEndAlpha_ = layer.endAlpha;
    cacheDrawn_ = true;
    cacheCamera_ = cam.viewProjection;
    cacheTop_ = view.backgroundTop;
    cacheBottom_ = view.backgroundBottom;
  }
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, cacheFbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
  gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, target);
  if (!fades || cacheAtTime_ || layer.mix <= 0 || mixBox_[2] <= 0 || mixBox_[3] <= 0) return;
  if (!msaa_) {
    mixOnCpu(target, layer.mix);
    return;
  }
  // With MSAA the layers are multisampled: the mix is a GL pass over the box (each sample of the
  // start layer blended with the resolved end layer; resolving then gives the mix of the two).
  // start (1 - mix) + end mix, where the fading points reach: the layer at the frame's time for
  // each lone fading point (its colour is linear in its alpha). RGB only; alpha stays opaque.
  gl_.UseProgram(layerProgram_);
  gl_.BindTexture(GL_TEXTURE_2D, endTexture_);
  gl_.Enable(GL_BLEND);
  gl_.Uniform1f(gl_.GetUniformLocation(layerProgram_, "uMix"), layer.mix);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  gl_.Enable(GL_SCISSOR_TEST);
  gl_.Scissor(mixBox_[0], mixBox_[1], mixBox_[2], mixBox_[3]);
  gl_.BindVertexArray(emptyVao_);
  gl_.DrawArrays(GL_TRIANGLES, 0, 3);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.BindTexture(GL_TEXTURE_2D, 0);
}

// start + (end - start) mix inside the box, per byte on the CPU from the two layers read back
// once an epoch (drawEndLayer), uploaded and copied over the start layer just blitted to the
// target: bench/render_frame SnowFadingFrame/1 0.8-3 ms a frame less than the same mix as a GL
// pass (llvmpipe spends ~5 ns a pixel on it; this loop vectorises), and within one 8-bit step
// of it. The weight is mix in 1/256ths; the rounding is the same on every machine.
void Renderer::mixOnCpu(GLuint target, float mix) {
  const int x0 = mixBox_[0], y0 = mixBox_[1], bw = mixBox_[2], bh = mixBox_[3];
  const std::size_t bytes = std::size_t(bw) * std::size_t(bh) * 4;
  mixed_.resize(bytes);
  const int m = int(mix * 256 + 0.5f);
  const std::uint8_t* a = layerA_.data();
  const std::uint8_t* b = layerB_.data();
  std::uint8_t* o = mixed_.data();
  for (std::size_t i = 0; i < bytes; ++i)  // m = 0: a; m = 256: b (the shift floors)
    o[i] = std::uint8_t(a[i] + (((int(b[i]) - int(a[i])) * m + 128) >> 8));
  if (!mixTexture_) mixTexture_ = colorTexture(gl_, mixFbo_, width_, height_);
  gl_.BindTexture(GL_TEXTURE_2D, mixTexture_);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexSubImage2D(GL_TEXTURE_2D, 0, x0, y0, bw, bh, GL_RGBA, GL_UNSIGNED_BYTE, mixed_.data());
  gl_.BindTexture(GL_TEXTURE_2D, 0);
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, mixFbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
  gl_.BlitFramebuffer(x0, y0, x0 + bw, y0 + bh, x0, y0, x0 + bw, y0 + bh, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, target);
}

// The layer with every settled point at its alpha at the epoch's end, into endTexture_, and the
// box of pixels that the points whose alpha changes can reach (centre +- half the point's size,
// at least 1 px, + 2 px: enough for tents, which reach 1 px, and for discs under 3 px, drawn
// 3 px across).
void Renderer::drawEndLayer(const SettledLayer& layer, const View& view,
                            const CameraMatrices& cam) {
  if (!endTexFbo_) {
    endTexture_ = colorTexture(gl_, endTexFbo_, width_, height_);
    if (msaa_) endColor_ = colorTarget(gl_, endFbo_, width_, height_, 4);
  }
  const std::size_t n = layer.points.size();
  endPoints_ = layer.points;
  float x0 = float(width_), y0 = float(height_), x1 = 0, y1 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    endPoints_[k].a = layer.endAlpha[k];
    if (layer.endAlpha[k] == layer.points[k].a) continue;
    const sim::PointVertex& p = layer.points[k];
    const Eigen::Vector4f c = cam.viewProjection * Eigen::Vector4f(p.x, p.y, p.z, 1);
    if (!(c.w() > 0)) continue;  // behind the eye: GL draws nothing of it
    const float px = std::clamp(p.size * cam.pixelsPerUnit / c.w(), 1.0f, limits_.maxPointSize);
    const float r = 0.5f * px + 2, sx = (c.x() / c.w() + 1) * 0.5f * float(width_),
                sy = (c.y() / c.w() + 1) * 0.5f * float(height_);
    x0 = std::min(x0, sx - r), x1 = std::max(x1, sx + r);
    y0 = std::min(y0, sy - r), y1 = std::max(y1, sy + r);
  }
  // Clamped to the image in float first: a point near the eye's plane projects far outside it,
  // beyond what an int holds.
  const float w = float(width_), h = float(height_);
  const int bx0 = int(std::floor(std::clamp(x0, 0.0f, w)));
  const int by0 = int(std::floor(std::clamp(y0, 0.0f, h)));
  const int bx1 = int(std::ceil(std::clamp(x1, 0.0f, w)));
  const int by1 = int(std::ceil(std::clamp(y1, 0.0f, h)));
  mixBox_[0] = bx0, mixBox_[1] = by0, mixBox_[2] = std::max(0, bx1 - bx0);
  mixBox_[3] = std::max(0, by1 - by0);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_ ? endFbo_ : endTexFbo_);
  drawBackground(view);
  setBlend(view);
  drawPoints(endPoints_, cam);
  if (msaa_) {
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, endFbo_);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, endTexFbo_);
    gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
  } else if (mixBox_[2] > 0 && mixBox_[3] > 0) {  // both layers' box, for mixOnCpu
    const std::size_t bytes = std::size_t(mixBox_[2]) * std::size_t(mixBox_[3]) * 4;
    layerA_.resize(bytes);
    layerB_.resize(bytes);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, endTexFbo_);
    gl_.ReadPixels(mixBox_[0], mixBox_[1], mixBox_[2], mixBox_[3], GL_RGBA, GL_UNSIGNED_BYTE,
                   layerB_.data());
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, cacheFbo_);
    gl_.ReadPixels(mixBox_[0], mixBox_[1], mixBox_[2], mixBox_[3], GL_RGBA, GL_UNSIGNED_BYTE,
                   layerA_.data());
  }
}

void Renderer::render(const sim::DrawList& list, const View& view, double time, Image& out) {
  if (view.settledLayer > 0)
    splitSettled(list, view.settledLayer, layer_);
  else
    layer_.clear();
  render(list, layer_, view, time, out);
}

void Renderer::render(const sim::DrawList& list, const SettledLayer& layer, const View& view,
                      double time, Image& out) {
  CameraMatrices cam = cameraMatrices(view.camera, width_, height_, time);
  // GL's framebuffer rows run bottom-up and images top-down: flipping clip-space y makes
  // glReadPixels deliver the image in its final order, with no copy to flip it afterwards.
  cam.viewProjection.row(1) *= -1;
  const GLuint target = msaa_ ? msFbo_ : fbo_;
  gl_.BindFramebuffer(GL_FRAMEBUFFER, target);
  gl_.Viewport(0, 0, width_, height_);
  gl_.Disable(GL_DEPTH_TEST);
  if (layer.key >= 0)
    drawSettledLayer(layer, view, cam, target);
  else
    drawBackground(view);
  setBlend(view);

  if (!list.lines.empty()) {
    gl_.UseProgram(lineProgram_);
    gl_.UniformMatrix4fv(gl_.GetUniformLocation(lineProgram_, "uViewProjection"), 1, GL_FALSE,
                         cam.viewProjection.data());
    gl_.Uniform2f(gl_.GetUniformLocation(lineProgram_, "uViewport"), float(width_), float(height_));
    gl_.Uniform1f(gl_.GetUniformLocation(lineProgram_, "uLineWidth"), view.lineWidth);
    gl_.BindVertexArray(lineVao_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(list.lines.size() * sizeof(sim::LineVertex)),
                   list.lines.data(), GL_STREAM_DRAW);
    gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(list.lines.size() / 2));
  }
  drawPoints(list.points, cam, layer.key >= 0 ? &layer.inLayer : nullptr);
  gl_.BindVertexArray(0);

  if (msaa_) {
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, msFbo_);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
    gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
  }
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  if (out.width != width_ || out.height != height_) out = Image(width_, height_);
  gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
}

}  // namespace flurry::render
