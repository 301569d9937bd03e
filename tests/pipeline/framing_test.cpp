// Demo clips keep their subject in the picture, and the camera frames the motion that is
// rendered, after the options (pipeline/framing.h): under
// --method euler the orbit's outward spiral stays in the picture and off its HUD lines, every
// --compare tile holds its own run, and --title leaves room above the motion. Measured from the
// simulation's draw lists, the camera's projection and the overlays' text boxes: no pixels.
// Before, the scene's camera (fitted to its own RK4 circle) cut explicit Euler's spiral at the
// frame's edge from t = 17 s, and --title covered the projectile's peak.
#include "pipeline/framing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pipeline/overlays.h"
#include "pipeline/render_plan.h"
#include "render/camera.h"
#include "sim/draw.h"
#include "sim/simulation.h"

namespace flurry::pipeline {
namespace {

struct Framing {
  std::int64_t frames = 0, bad = 0;  // frames with some point, line or triangle vertex out
  std::string first;                 // "frame 512: point 1 at px (640.2, 731.0)"
  double leastShareInside = 1;       // of the drawn points, over the frames
  std::vector<double> upperShare;    // per frame: the share of drawn points in the upper half
};

// How a drawn point counts as inside: its centre, or its whole disc and clear of the text.
enum class Held { Centre, DiscClearOfText };

// Every frame of `model`'s clip as `p` renders it (its view, a tile's with --compare): each drawn
// point, line vertex and triangle corner inside the image; with DiscClearOfText each point's
// whole disc, and all of them outside the box of every overlay's text of that frame (and of
// `extra`).
Framing measure(const RenderPlan& p, const sim::Model& model, Held held = Held::DiscClearOfText,
                const std::vector<render::TextBox>& extra = {}) {
  const render::View& v = p.view;
  auto font = loadRenderFont(v);
  EXPECT_TRUE(font) << font.error().text();
  auto overlays = FrameOverlays::create(
      v, model, "scene", "", {}, *font, false,
      p.layout.columns > 0 ? std::optional(tileTextScale(p.layout)) : std::nullopt);
  EXPECT_TRUE(overlays);
  const media::Image image(v.width, v.height);
  auto simulation = sim::Simulation::create(model);
  const std::int64_t frames = render::clipFrameCount(p.duration, p.simFps);
  const bool discs = held == Held::DiscClearOfText;
  Framing out;
  sim::DrawList list;
  for (std::int64_t f = 0; f < frames; ++f) {
    const double t = model.prewarm + double(f) / p.simFps;
    while (simulation->stepCount() < sim::stepAtOrBefore(t, model.dt)) simulation->step();
    list.clear();
    sim::appendToDrawList(*simulation, list);
    std::vector<render::TextBox> boxes = extra;
    if (*overlays && discs) {
      SimulationFeed::Frame frame;
      frame.index = f, frame.time = t;
      for (const render::TextBox& b : (*overlays)->boxes(image, frame)) boxes.push_back(b);
    }
    const render::CameraMatrices cam = render::cameraMatrices(v.camera, v.width, v.height, t);
    bool good = true;
    // A point's disc (`size` m across, pixelsPerUnit / w px a metre) or a vertex; whether it is
    // held, and whether it lies in the image's upper half.
    auto check = [&](const char* what, std::size_t i, float x, float y, float z, float size) {
      const Eigen::Vector4f c = cam.viewProjection * Eigen::Vector4f(x, y, z, 1);
      const float px = (c.x() / c.w() + 1) * 0.5f * float(v.width);
      const float py = (1 - c.y() / c.w()) * 0.5f * float(v.height);
      const float r = discs ? 0.5f * size * cam.pixelsPerUnit / c.w() : 0;
      bool ok =
          c.w() > 0 && px >= r && px <= float(v.width) - r && py >= r && py <= float(v.height) - r;
      for (const render::TextBox& b : boxes)
        ok = ok && !(px + r >= b.x0 && px - r <= b.x1 && py + r >= b.y0 && py - r <= b.y1);
      if (!ok && good && out.first.empty())
        out.first = "frame " + std::to_string(f) + ": " + what + " " + std::to_string(i) +
                    " at px (" + std::to_string(px) + ", " + std::to_string(py) + ")";
      good = good && ok;
      return std::pair{ok, c.w() > 0 && py < 0.5f * float(v.height)};
    };
    std::size_t inside = 0, upper = 0;
    for (std::size_t i = 0; i < list.points.size(); ++i) {
      const auto [ok, high] = check("point", i, list.points[i].x, list.points[i].y,
                                    list.points[i].z, list.points[i].size);
      inside += ok, upper += high;
    }
    if (!list.points.empty()) {
      const double n = double(list.points.size());
      out.leastShareInside = std::min(out.leastShareInside, double(inside) / n);
    }
    out.upperShare.push_back(list.points.empty() ? 0 : double(upper) / double(list.points.size()));
    for (std::size_t i = 0; i < list.lines.size(); ++i)
      check("line vertex", i, list.lines[i].x, list.lines[i].y, list.lines[i].z, 0);
    for (std::size_t i = 0; i < list.triangles.size(); ++i)  // a sheet drawn as a surface
      check("triangle vertex", i, list.triangles[i].x, list.triangles[i].y, list.triangles[i].z, 0);
    ++out.frames;
    out.bad += !good;
  }
  return out;
}

RenderPlan prepared(const RenderOptions& o) {
  auto planned = planRender(o);
  EXPECT_TRUE(planned) << planned.error().text();
  if (!planned) return {};
  const Status ok = prepareRender(o, *planned, {});
  EXPECT_TRUE(ok) << ok.error().text();
  return std::move(*planned);
}

RenderOptions options(const std::string& scene, int width, int height) {
  RenderOptions o;
  o.scene = std::string(FLURRY_SOURCE_DIR) + "/scenes/" + scene;
  o.width = width, o.height = height, o.quiet = true;
  return o;
}

struct Size {
  int width, height;
};
constexpr Size kSizes[] = {{1280, 720}, {640, 360}};

TEST(RenderFraming, CourseScenesUnderExplicitEulerStayInTheViewAndOffTheirText) {
  for (const char* scene : {"course/orbit.toml", "course/orbit_charts.toml"})
    for (const Size s : kSizes) {
      RenderOptions o = options(scene, s.width, s.height);
      o.method = "euler";
      const RenderPlan p = prepared(o);
      const Framing f = measure(p, p.scene.model);
      EXPECT_EQ(f.bad, 0) << scene << " at " << s.width << "x" << s.height << ": " << f.bad
                          << " of " << f.frames << " frames; first: " << f.first;
      if (std::string(scene) == "course/orbit.toml") {  // its camera holds the circle alone
        EXPECT_GT(p.zoom, 1.0f) << "the spiral needs more room than the circle";
      }
    }
}

TEST(RenderFraming, EveryCompareTileHoldsItsOwnRun) {
  for (const char* choices :
       {"euler,symplectic_euler,rk4", "euler,rk4", "euler,midpoint,rk4,verlet", "dt=0.05,0.2"})
    for (const Size s : kSizes) {
      RenderOptions o = options("course/orbit.toml", s.width, s.height);
      o.compare = choices;
      o.title = "Integrators compared";
      const RenderPlan p = prepared(o);
      ASSERT_EQ(p.tilePrepared.size(), p.compared.size());
      for (std::size_t k = 0; k < p.compared.size(); ++k) {
        const Framing f = measure(p, p.compared[k]);
        EXPECT_EQ(f.bad, 0) << choices << ", tile " << p.comparedLabels[k] << " at " << s.width
                            << "x" << s.height << ": " << f.bad << " of " << f.frames
                            << " frames; first: " << f.first;
      }
    }
}

// The title's box, as FrameOverlays draws it over a single frame.
render::TextBox titleBox(const RenderPlan& p, const std::string& title) {
  auto font = loadRenderFont(p.view);
  render::Overlay o = titleOverlay();
  return render::measureText(media::Image(p.view.width, p.view.height), **font, title, o,
                             render::frameTextScale(media::Image(p.view.width, p.view.height)));
}

TEST(RenderFraming, ATitleLeavesRoomAboveTheMotion) {
  const std::string title = "A projectile, thrown at 45 degrees";
  for (const char* scene : {"seed_projectile.toml", "oscillator.toml"})
    for (const Size s : kSizes) {
      RenderOptions o = options(scene, s.width, s.height);
      o.title = title;
      const RenderPlan p = prepared(o);
      const Framing f = measure(p, p.scene.model, Held::DiscClearOfText, {titleBox(p, title)});
      EXPECT_EQ(f.bad, 0) << scene << " at " << s.width << "x" << s.height << ": " << f.bad
                          << " of " << f.frames << " frames; first: " << f.first;
    }
}

// The scene's camera is its author's: an override whose motion fits in it keeps it exactly.
TEST(RenderFraming, TheScenesCameraIsKeptWhereTheRenderedMotionFits) {
  RenderOptions o = options("course/orbit.toml", 1280, 720);
  o.method = "verlet";
  o.title = "Verlet";
  const RenderPlan p = prepared(o);
  EXPECT_EQ(p.zoom, 1.0f);
  EXPECT_EQ(p.view.camera.rect, p.scene.view.camera.rect);
}

TEST(RenderFraming, ZoomToHoldFindsTheLeastFactor) {
  // An orthographic camera over [-1, 1]^2 on a square image; a box reaching x = 3 needs 3x.
  render::Camera c;
  c.kind = render::Camera::Kind::Orthographic;
  c.position = {0, 0, 10};
  c.lookAt = {0, 0, 0};
  c.rect = {-1, 1, -1, 1};
  const std::vector<sim::Box> frames = {sim::Box{{-0.5, -0.5, 0}, {3, 0.5, 0}}};
  const std::vector<RunBoxes> runs = {{&frames, 0, 30}};
  const float f = zoomToHold(c, 100, 100, render::RowSpan{0, 100}, runs);
  EXPECT_NEAR(f, 3.0f, 3e-3f);  // the bisection's 1 part in 1000
  // Rows 0-50 taken by text: a box across the middle row is never below it, zooming about the
  // centre; 16 says so.
  EXPECT_EQ(zoomToHold(c, 100, 100, render::RowSpan{50, 100}, runs), 16.0f);
  const std::vector<sim::Box> high = {sim::Box{{0, 0, 0}, {0.1, 0.9, 0}}};
  // Below row 25 (NDC 0.5): 0.9 / 0.5 = 1.8x.
  EXPECT_NEAR(zoomToHold(c, 100, 100, render::RowSpan{25, 100}, {{&high, 0, 30}}), 1.8f, 3e-3f);
}

// Demo clips keep their subject in the picture, as `flurry render` frames them (a scene without
// [render.camera] fitted to its whole clip): each drawn point's centre, line end and triangle
// corner inside the image in 99.5% of the frames. The loader's old fit to the starting positions
// lost the thrown particle of seed_projectile at frame 15 of 30 and the oscillator's mass in 928
// of 3000 frames.
class DemoFraming : public testing::TestWithParam<std::string> {};

TEST_P(DemoFraming, EveryDrawnParticleIsInsideTheViewIn995PerMilleOfFrames) {
  const RenderPlan p = prepared(options(GetParam(), 0, 0));
  const Framing f = measure(p, p.scene.model, Held::Centre);
  EXPECT_GT(f.frames, 0);
  std::printf("%s: %lld of %lld frames all inside\n", GetParam().c_str(),
              (long long)(f.frames - f.bad), (long long)f.frames);
  EXPECT_GE(double(f.frames - f.bad), 0.995 * double(f.frames))
      << f.frames - f.bad << " of " << f.frames << " frames; first out: " << f.first;
}

INSTANTIATE_TEST_SUITE_P(Scenes, DemoFraming,
                         testing::Values("seed_projectile.toml", "seed_spring_pair.toml",
                                         "oscillator.toml", "pendulum_chain.toml", "cloth.toml",
                                         "cloth_small.toml", "cloth_drape.toml", "demo_burst.toml",
                                         "fireworks.toml", "course/orbit.toml",
                                         "course/orbit_charts.toml"),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.find('.'));
                           for (char& c : n)
                             if (c == '_' || c == '/') c = 'X';
                           return n;
                         });

// Snow is the one scene left out: a snowfall that fills the picture is born above it and settles
// past its sides, so some flake is outside the view in every frame (0 of 300). Its camera is the
// scene's own, and what it must hold is the snowfall: the share of flakes inside the view.
TEST(SnowFraming, MostFlakesAreInsideTheViewInEveryFrame) {
  // 0.708 at the least: the field's strips reach 2 m past the view's sides and each is as wide
  // as the view at its far end, so that the carpet has no edge in the picture (0.795 with the
  // rings before issue 30, which ended in one).
  constexpr double kLeastShare = 0.68;
  const RenderPlan p = prepared(options("snow.toml", 0, 0));
  ASSERT_TRUE(p.view.cameraGiven);
  const Framing f = measure(p, p.scene.model, Held::Centre);
  EXPECT_EQ(f.frames, 300);
  EXPECT_GE(f.leastShareInside, kLeastShare);
  std::printf("snow: at least %.3f of the drawn flakes inside the view in every frame\n",
              f.leastShareInside);
}

// Issue 30: demo_burst lay flat on the floor from 2.4 s, the upper half of its frame empty: 5%
// of its points above the image's middle row in 36 of 180 frames. Now the bounce reaches it: at
// least 5% of the points (200 of 4,096, a visible cloud, not stray sparks) in the upper half in
// 80% of the frames.
TEST(DemoBurstFraming, ParticlesReachTheUpperHalfOfTheFrameInMostFrames) {
  constexpr double kUpperShare = 0.05;  // of the drawn points
  constexpr double kFramesShare = 0.8;  // of the frames
  const RenderPlan p = prepared(options("demo_burst.toml", 0, 0));
  ASSERT_TRUE(p.view.cameraGiven);
  const Framing f = measure(p, p.scene.model, Held::Centre);
  const auto reached = std::count_if(f.upperShare.begin(), f.upperShare.end(),
                                     [](double s) { return s >= kUpperShare; });
  std::printf("demo_burst: %lld of %lld frames with %.0f%% of the points in the upper half\n",
              (long long)reached, (long long)f.frames, 100 * kUpperShare);
  EXPECT_GE(double(reached), kFramesShare * double(f.frames));
}

}  // namespace
}  // namespace flurry::pipeline
