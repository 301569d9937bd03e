// The Renderer's settled-layer cache: the layer drawn once and kept in its own framebuffer, its
// end-of-epoch twin for fading points, and their mix (which points go in: settled_layer.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/gl_object.h"
#include "render/renderer.h"

namespace flurry::render {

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
                     cacheTop_ == view.backgroundTop && cacheBottom_ == view.backgroundBottom &&
                     cacheScenery_ == view.scenery;
  if (!valid) {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, cacheFbo_);
    drawBackground(view, cam);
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
    cacheScenery_ = view.scenery;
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
  drawBackground(view, cam);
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

}  // namespace flurry::render
