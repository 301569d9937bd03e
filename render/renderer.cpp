#include "render/renderer.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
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
extern const char* const triangles_vert;
extern const char* const triangles_frag;
extern const char* const background_vert;
extern const char* const background_frag;
extern const char* const layer_frag;
extern const char* const scenery_frag;
}  // namespace shaders

namespace {

// The scenery's light: above the camera and to its left, so the side of a ball that faces the
// viewer is lit and its shadow falls behind it, away to the right.
Eigen::Vector3f sceneryLight(const Camera& camera) {
  const Eigen::Vector3f back = (camera.position - camera.lookAt).normalized();
  const Eigen::Vector3f up = camera.up.normalized();
  const Eigen::Vector3f right = up.cross(back).normalized();
  return (back + 1.5f * up - 0.6f * right).normalized();
}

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
  sceneryProgram_ = link(gl_, shaders::background_vert, shaders::scenery_frag, error);
  triangleProgram_ = link(gl_, shaders::triangles_vert, shaders::triangles_frag, error);
  if (!pointProgram_ || !tentProgram_ || !spriteProgram_ || !lineProgram_ || !backgroundProgram_ ||
      !layerProgram_ || !sceneryProgram_ || !triangleProgram_)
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

  gl_.GenVertexArrays(1, triangleVao_.fresh(gl_));
  gl_.GenBuffers(1, triangleVbo_.fresh(gl_));
  gl_.BindVertexArray(triangleVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, triangleVbo_);
  const GLsizei ts = sizeof(sim::TriangleVertex);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, ts, reinterpret_cast<void*>(0));
  gl_.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, ts, reinterpret_cast<void*>(12));
  for (GLuint a = 0; a < 2; ++a) gl_.EnableVertexAttribArray(a);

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
  media::Image image;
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

void Renderer::drawBackground(const View& view, const CameraMatrices& cam) {
  // A flat clear, or a vertical gradient drawn as one screen-covering triangle.
  gl_.Disable(GL_BLEND);
  if (view.transparent) {
    gl_.ClearColor(0, 0, 0, 0);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
  } else if (!view.scenery.empty()) {
    GLint target = 0;
    gl_.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
    const bool valid = sceneryTexture_ && sceneryDrawn_ == view.scenery &&
                       sceneryCamera_ == cam.viewProjection && sceneryTop_ == view.backgroundTop &&
                       sceneryBottom_ == view.backgroundBottom;
    if (!valid) {
      if (!sceneryTexture_) sceneryTexture_ = colorTexture(gl_, sceneryFbo_, width_, height_);
      gl_.BindFramebuffer(GL_FRAMEBUFFER, sceneryFbo_);
      drawScenery(view, cam);
      sceneryDrawn_ = view.scenery;
      sceneryCamera_ = cam.viewProjection;
      sceneryTop_ = view.backgroundTop;
      sceneryBottom_ = view.backgroundBottom;
      gl_.BindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
    }
    gl_.UseProgram(layerProgram_);  // texel for texel, opaque (uMix = 1, no blending)
    gl_.BindTexture(GL_TEXTURE_2D, sceneryTexture_);
    gl_.Uniform1f(gl_.GetUniformLocation(layerProgram_, "uMix"), 1.0f);
    gl_.BindVertexArray(emptyVao_);
    gl_.DrawArrays(GL_TRIANGLES, 0, 3);
    gl_.BindTexture(GL_TEXTURE_2D, 0);
  } else if (view.backgroundTop == view.backgroundBottom) {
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

void Renderer::drawScenery(const View& view, const CameraMatrices& cam) {
  const Scenery& s = view.scenery;
  const GLuint p = sceneryProgram_;
  gl_.UseProgram(p);
  auto at = [&](const char* name) { return gl_.GetUniformLocation(p, name); };
  const auto& t = view.backgroundBottom;  // swapped: clip-space y is flipped (see render)
  const auto& b = view.backgroundTop;
  gl_.Uniform3f(at("uTop"), t.x(), t.y(), t.z());
  gl_.Uniform3f(at("uBottom"), b.x(), b.y(), b.z());
  const Eigen::Matrix4f inverse = cam.viewProjection.inverse();
  gl_.UniformMatrix4fv(at("uInverseViewProjection"), 1, GL_FALSE, inverse.data());
  gl_.Uniform2f(at("uViewport"), float(width_), float(height_));
  const std::size_t planes = std::min(s.planes.size(), Scenery::kMaxPlanes);
  std::vector<float> point, normal, ball;
  for (std::size_t i = 0; i < planes; ++i) {
    point.insert(point.end(), s.planes[i].point.data(), s.planes[i].point.data() + 3);
    normal.insert(normal.end(), s.planes[i].normal.data(), s.planes[i].normal.data() + 3);
  }
  const std::size_t balls = std::min(s.balls.size(), Scenery::kMaxBalls);
  for (std::size_t i = 0; i < balls; ++i) {
    ball.insert(ball.end(), s.balls[i].center.data(), s.balls[i].center.data() + 3);
    ball.push_back(s.balls[i].radius);
  }
  gl_.Uniform1i(at("uPlaneCount"), GLint(planes));
  if (planes) gl_.Uniform3fv(at("uPlanePoint"), GLsizei(planes), point.data());
  if (planes) gl_.Uniform3fv(at("uPlaneNormal"), GLsizei(planes), normal.data());
  gl_.Uniform1i(at("uBallCount"), GLint(balls));
  if (balls) gl_.Uniform4fv(at("uBall"), GLsizei(balls), ball.data());
  gl_.Uniform3f(at("uPlaneColor"), s.planeColor.x(), s.planeColor.y(), s.planeColor.z());
  gl_.Uniform3f(at("uGridColor"), s.gridColor.x(), s.gridColor.y(), s.gridColor.z());
  gl_.Uniform1f(at("uGridSpacing"), s.gridSpacing);
  gl_.Uniform1f(at("uFade"), s.fade);
  gl_.Uniform1f(at("uFog"), s.fog);
  gl_.Uniform3f(at("uBallColor"), s.ballColor.x(), s.ballColor.y(), s.ballColor.z());
  const Eigen::Vector3f light = sceneryLight(view.camera);
  gl_.Uniform3f(at("uLight"), light.x(), light.y(), light.z());
  gl_.BindVertexArray(emptyVao_);
  gl_.DrawArrays(GL_TRIANGLES, 0, 3);
}

void Renderer::setBlend(const View& view) {
  // Alpha: c = a src + (1 - a) dst. Additive (sparks): c = a src + dst. Alpha stays opaque.
  // Transparent: the same colour equations from a target cleared to (0, 0, 0, 0) leave the
  // colour premultiplied (c = sum of a src over the layers, exactly what the frame over black
  // is), and the alpha accumulates as coverage, A = a + (1 - a) A_dst, in both modes.
  // (Straight-alpha blending in GL would need the destination's alpha in the colour factor,
  // which no blend function gives.)
  gl_.Enable(GL_BLEND);
  const GLenum srcA = view.transparent ? GL_ONE : GL_ZERO;
  const GLenum dstA = view.transparent ? GL_ONE_MINUS_SRC_ALPHA : GL_ONE;
  if (view.blend == Blend::Additive)
    gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE, srcA, dstA);
  else
    gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, srcA, dstA);
}

namespace {

// Premultiplied to straight alpha, as PNG and the video encoders take it. Where additive light
// or bloom put more colour than coverage (c > A, not a premultiplied colour), the alpha is
// raised to the brightest channel: the light is emissive, and the straight pixel shown over
// black gives back the premultiplied one, so the frame over black is the opaque render over a
// black background (within the rounding of the division).
void unpremultiply(media::Image& image) {
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    std::uint8_t* p = &image.rgba[i];
    const int a = std::max({int(p[3]), int(p[0]), int(p[1]), int(p[2])});
    p[3] = std::uint8_t(a);
    if (a == 0 || a == 255) continue;
    for (int c = 0; c < 3; ++c) p[c] = std::uint8_t((p[c] * 255 + a / 2) / a);
  }
}

}  // namespace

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
    gl_.Uniform3f(gl_.GetUniformLocation(program, "uEye"), cam.eye.x(), cam.eye.y(), cam.eye.z());
    gl_.Uniform1f(gl_.GetUniformLocation(program, "uFog"), fog_);
    gl_.Uniform1i(gl_.GetUniformLocation(program, "uFogPlaneCount"), GLint(fogPlanes_.size() / 4));
    if (!fogPlanes_.empty())
      gl_.Uniform4fv(gl_.GetUniformLocation(program, "uFogPlane"), GLsizei(fogPlanes_.size() / 4),
                     fogPlanes_.data());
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

// No depth buffer: the triangles are drawn far to near (painter's order by the clip-space w of
// each centroid, ties by index, so the order is deterministic), which is right for a sheet that
// folds over itself and wrong only where two triangles cross, which cloth does not. Sorting the
// demo cloth's 7938 triangles is a small share of its frame (docs/performance.md).
void Renderer::drawTriangles(const std::vector<sim::TriangleVertex>& triangles,
                             const CameraMatrices& cam) {
  const std::size_t count = triangles.size() / 3;
  if (count == 0) return;
  const Eigen::RowVector4f depthRow = cam.viewProjection.row(3);
  triangleDepth_.resize(count);
  for (std::size_t t = 0; t < count; ++t) {
    float w = 0;
    for (int k = 0; k < 3; ++k) {
      const sim::TriangleVertex& v = triangles[3 * t + std::size_t(k)];
      w += depthRow.dot(Eigen::Vector4f(v.x, v.y, v.z, 1));
    }
    triangleDepth_[t] = {-w, std::uint32_t(t)};  // the farthest (largest w) first
  }
  std::sort(triangleDepth_.begin(), triangleDepth_.end());
  sortedTriangles_.resize(triangles.size());
  for (std::size_t t = 0; t < count; ++t)
    std::copy_n(&triangles[3 * std::size_t(triangleDepth_[t].second)], 3, &sortedTriangles_[3 * t]);
  gl_.UseProgram(triangleProgram_);
  gl_.UniformMatrix4fv(gl_.GetUniformLocation(triangleProgram_, "uViewProjection"), 1, GL_FALSE,
                       cam.viewProjection.data());
  gl_.BindVertexArray(triangleVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, triangleVbo_);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(sortedTriangles_.size() * sizeof(sim::TriangleVertex)),
                 sortedTriangles_.data(), GL_STREAM_DRAW);
  gl_.DrawArrays(GL_TRIANGLES, 0, GLsizei(sortedTriangles_.size()));
}

void Renderer::drawLines(const std::vector<sim::LineVertex>& lines, const View& view,
                         const CameraMatrices& cam) {
  if (lines.empty()) return;
  gl_.UseProgram(lineProgram_);
  gl_.UniformMatrix4fv(gl_.GetUniformLocation(lineProgram_, "uViewProjection"), 1, GL_FALSE,
                       cam.viewProjection.data());
  gl_.Uniform2f(gl_.GetUniformLocation(lineProgram_, "uViewport"), float(width_), float(height_));
  gl_.Uniform1f(gl_.GetUniformLocation(lineProgram_, "uLineWidth"), view.lineWidth);
  gl_.BindVertexArray(lineVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(lines.size() * sizeof(sim::LineVertex)), lines.data(),
                 GL_STREAM_DRAW);
  gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(lines.size() / 2));
}

void Renderer::render(const sim::DrawList& list, const View& view, double time, media::Image& out) {
  if (view.settledLayer > 0 && !view.transparent)  // the layer's copy is opaque (layer.frag)
    splitSettled(list, view.settledLayer, layer_);
  else
    layer_.clear();
  render(list, layer_, view, time, out);
}

void Renderer::render(const sim::DrawList& list, const SettledLayer& layer, const View& view,
                      double time, media::Image& out) {
  CameraMatrices cam = cameraMatrices(view.camera, width_, height_, time);
  fog_ = view.scenery.fog;
  fogPlanes_.clear();
  for (std::size_t i = 0; fog_ > 0 && i < std::min(view.scenery.planes.size(), Scenery::kMaxPlanes);
       ++i) {
    const Scenery::Plane& plane = view.scenery.planes[i];
    fogPlanes_.insert(fogPlanes_.end(), plane.normal.data(), plane.normal.data() + 3);
    fogPlanes_.push_back(-plane.normal.dot(plane.point));
  }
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
    drawBackground(view, cam);
  setBlend(view);

  drawTriangles(list.triangles, cam);
  drawLines(list.lines, view, cam);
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
  if (out.width != width_ || out.height != height_) out = media::Image(width_, height_);
  gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
  // On the CPU, not as GL passes: llvmpipe took 44 ms a fireworks frame for a quarter-size
  // blur in four full-screen passes (126% of the frame), this 2.7 ms (render/bloom.cpp).
  if (view.bloom.on()) applyBloom(view.bloom, out.rgba.data(), width_, height_, bloom_);
  if (view.transparent) unpremultiply(out);
}

double estimateRendererBytes(int width, int height, bool msaa) {
  const double pixels = double(width) * double(height);
  const double target = 4 + (msaa ? 4 * 4 : 0);  // RGBA8, and its multisampled twin
  const double layers = 3 * 4 + 3 * 4;           // the layer textures and layerA_, layerB_, mixed_
  const double scenery = 4;                      // the colliders' cached pass (drawBackground)
  const double bloom = 2 * 12.0 / 16;            // two quarter-size float RGB images
  return pixels * (target + layers + scenery + bloom + 4);  // + the read-back image
}

}  // namespace flurry::render
