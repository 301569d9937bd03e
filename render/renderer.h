// Draws a sim::DrawList into an RGBA8 image with a headless GL context.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "media/image.h"
#include "render/bloom.h"
#include "render/camera.h"
#include "render/context.h"
#include "render/gl_object.h"
#include "render/point_order.h"
#include "render/settled_layer.h"
#include "render/view.h"
#include "sim/draw_list.h"

namespace flurry::render {

struct Limits {
  int maxImageSize = 0;    // the smaller of GL_MAX_RENDERBUFFER_SIZE and GL_MAX_VIEWPORT_DIMS
  float maxPointSize = 0;  // px
};

// Bytes a Renderer of width x height holds, estimated before it is made: the framebuffer (and
// its 4 samples a pixel with MSAA), the settled layer's targets and their CPU copies, the
// bloom's images (made only when a frame blooms; counted always), the read-back image.
double estimateRendererBytes(int width, int height, bool msaa);

class Renderer {
 public:
  // Creates framebuffers and programs for width x height. On failure: BadInput for a size
  // outside what this GL can render (the user can choose another), NoGl for the rest (shader
  // errors, incomplete framebuffer: the machine's GL cannot do it).
  static Result<std::unique_ptr<Renderer>> create(GlContext& context, int width, int height,
                                                  bool msaa);
  ~Renderer() = default;  // the GL objects delete themselves (render/gl_object.h)
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Background, then triangles (far to near), then lines, then points, blended as the view says;
  // read back into `out`. With view.settledLayer > 0 the settled points that allows come from a
  // cached layer (render/settled_layer.h).
  void render(const sim::DrawList& list, const View& view, double time, media::Image& out);
  // The same with the layer given: its points drawn first (cached while they stay the same),
  // then the list's points but those layer.inLayer marks. layer.key < 0: no layer.
  void render(const sim::DrawList& list, const SettledLayer& layer, const View& view, double time,
              media::Image& out);
  const Limits& limits() const { return limits_; }
  // Points outside the clip volume are dropped and the rest drawn in screen-tile order
  // (visibleInTileOrder). On by default; off (drawn as given, GL clips; small points still
  // before the others) only for comparisons.
  void setPointOrdering(bool on) { orderPoints_ = on; }

 private:
  explicit Renderer(GlContext& context) : gl_(context.gl()) {}
  Status init(int width, int height, bool msaa);
  Eigen::Vector2f measureSpriteShift();
  // The background gradient, or with colliders to show the scenery pass in its place.
  void drawBackground(const View& view, const CameraMatrices& cam);
  void drawScenery(const View& view, const CameraMatrices& cam);
  void setBlend(const View& view);
  void drawTriangles(const std::vector<sim::TriangleVertex>& triangles, const CameraMatrices& cam);
  void drawLines(const std::vector<sim::LineVertex>& lines, const View& view,
                 const CameraMatrices& cam);
  void drawPoints(const std::vector<sim::PointVertex>& points, const CameraMatrices& cam,
                  const std::vector<std::uint8_t>* exclude = nullptr);
  void drawSettledLayer(const SettledLayer& layer, const View& view, const CameraMatrices& cam,
                        GLuint target);
  void drawEndLayer(const SettledLayer& layer, const View& view, const CameraMatrices& cam);
  void mixOnCpu(GLuint target, float mix);

  const GlFunctions& gl_;
  Limits limits_;
  BloomBuffers bloom_;  // applyBloom's images, kept between frames
  // Added to multisampled sprites' window positions, px (measureSpriteShift).
  Eigen::Vector2f spriteShift_{0, 0};
  // The frame's Scenery::fog and its planes (normal, offset), for drawPoints.
  float fog_ = 0;
  std::vector<float> fogPlanes_;
  int width_ = 0, height_ = 0;
  bool msaa_ = true;
  bool orderPoints_ = true;
  GlFramebuffer msFbo_, fbo_;
  GlRenderbuffer msColor_, color_;
  GlProgram pointProgram_, tentProgram_, spriteProgram_, lineProgram_, backgroundProgram_,
      layerProgram_, sceneryProgram_, triangleProgram_;
  GlVertexArray pointVao_, lineVao_, triangleVao_, emptyVao_;
  GlBuffer pointVbo_, lineVbo_, triangleVbo_;
  // drawTriangles' painter's order: (depth, triangle) and the triangles so sorted.
  std::vector<std::pair<float, std::uint32_t>> triangleDepth_;
  std::vector<sim::TriangleVertex> sortedTriangles_;
  std::vector<sim::PointVertex> visible_;  // drawPoints' points, culled and in tile order
  SettledLayer layer_;                     // render()'s split of the list's settled points
  TileOrder tileOrder_;
  // The settled layer (drawSettledLayer) and what it was drawn for.
  GlFramebuffer cacheFbo_;
  GlRenderbuffer cacheColor_;
  std::vector<sim::PointVertex> cachePoints_;
  std::vector<std::uint8_t> cacheEndAlpha_;
  bool cacheDrawn_ = false;
  // The layer at its epoch's end when settled points fade (SettledLayer::endAlpha): drawn
  // into endFbo_ (multisampled, with MSAA) and kept, resolved, in the texture endTexture_, which
  // each frame blends over the start layer inside mixBox_ (x, y, width, height in pixels: where
  // the fading points reach).
  GlFramebuffer endFbo_, endTexFbo_;
  GlRenderbuffer endColor_;
  GlTexture endTexture_;
  std::vector<sim::PointVertex> endPoints_;  // also the layer's points at one frame's alphas
  int mixBox_[4] = {0, 0, 0, 0};
  // The scenery pass is costly on a CPU GL (~80 ms at 1280x720): drawn once into sceneryTexture_
  // (single-sampled: its edges are anti-aliased in the shader) for a camera, background and
  // scenery, and copied under each frame.
  GlFramebuffer sceneryFbo_;
  GlTexture sceneryTexture_;
  Scenery sceneryDrawn_;
  Eigen::Matrix4f sceneryCamera_ = Eigen::Matrix4f::Zero();
  Eigen::Vector3f sceneryTop_{-1, -1, -1}, sceneryBottom_{-1, -1, -1};
  bool cacheAtTime_ = false;  // the layer holds fading points at one frame's alphas: not reused
  // Without MSAA the mix is done on the CPU (mixOnCpu): both layers' box read back once an
  // epoch, mixed each frame and uploaded into mixTexture_.
  std::vector<std::uint8_t> layerA_, layerB_, mixed_;
  GlTexture mixTexture_;
  GlFramebuffer mixFbo_;
  Eigen::Matrix4f cacheCamera_ = Eigen::Matrix4f::Zero();
  Eigen::Vector3f cacheTop_ = Eigen::Vector3f::Zero(), cacheBottom_ = Eigen::Vector3f::Zero();
  Scenery cacheScenery_;  // under the layer, and its fog on the layer's points
};

// Vertex layout of the line program for the bound VAO and the bound buffer of sim::LineVertex
// pairs (also used by bench/render_frame's baseline).
void setLineAttributes(const GlFunctions& gl);

// The largest image the GL of this machine can render, probed once with a context.
Limits queryLimits(const GlFunctions& gl);

}  // namespace flurry::render
