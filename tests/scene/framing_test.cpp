// Demo clips keep their subject in the picture: measured from the simulation's draw lists and
// the camera's projection, no pixels. A scene without [render.camera] is framed on its whole
// clip (scene::frameWholeClip); the loader's old fit to the starting positions lost the thrown
// particle of seed_projectile at frame 15 of 30 and the oscillator's mass in 928 of 3000 frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "render/camera.h"
#include "scene/scene_loader.h"
#include "sim/draw.h"
#include "sim/simulation.h"

namespace flurry {
namespace {

struct Framing {
  std::int64_t frames = 0, framesWithAllInside = 0;
  std::string firstOut;            // "frame 15: point 0 at NDC (1.3, 0.2)"
  double leastShareInside = 1;     // of the drawn points, over the frames
  std::vector<double> upperShare;  // per frame: the share of drawn points in the upper half
};

// Every frame of the clip: does each drawn point's centre, line end and triangle corner project
// inside the image?
Framing measureFraming(const scene::Scene& s) {
  const sim::Model& m = s.model;
  const render::View& v = s.view;
  auto simulation = sim::Simulation::create(m);
  const std::int64_t frames = render::clipFrameCount(m.duration, v.fps);
  Framing out;
  sim::DrawList list;
  for (std::int64_t f = 0; f < frames; ++f) {
    const double t = m.prewarm + double(f) / v.fps;
    const std::int64_t target = sim::stepAtOrBefore(t, m.dt);
    while (simulation->stepCount() < target) simulation->step();
    list.clear();
    sim::appendToDrawList(*simulation, list);
    const auto cam = render::cameraMatrices(v.camera, v.width, v.height, t);
    bool inside = true;
    // Points, and the corners of lines and triangles (a sheet drawn as a surface has no points).
    // Returns the clip-space position.
    const auto check = [&](const char* what, std::size_t i, float x, float y, float z) {
      const Eigen::Vector4f c = cam.viewProjection * Eigen::Vector4f(x, y, z, 1);
      inside = c.w() > 0 && std::abs(c.x()) <= c.w() && std::abs(c.y()) <= c.w();
      if (!inside && out.firstOut.empty())
        out.firstOut = "frame " + std::to_string(f) + ": " + what + " " + std::to_string(i) +
                       " at NDC (" + std::to_string(c.x() / c.w()) + ", " +
                       std::to_string(c.y() / c.w()) + ")";
      return c;
    };
    std::size_t pointsInside = 0, upper = 0;
    for (std::size_t i = 0; i < list.points.size(); ++i) {
      const Eigen::Vector4f c =
          check("point", i, list.points[i].x, list.points[i].y, list.points[i].z);
      pointsInside += inside;
      upper += c.w() > 0 && c.y() > 0;
    }
    out.upperShare.push_back(list.points.empty() ? 0 : double(upper) / double(list.points.size()));
    if (!list.points.empty())
      out.leastShareInside =
          std::min(out.leastShareInside, double(pointsInside) / double(list.points.size()));
    inside = pointsInside == list.points.size();
    for (std::size_t i = 0; i < list.lines.size() && inside; ++i)
      check("line vertex", i, list.lines[i].x, list.lines[i].y, list.lines[i].z);
    for (std::size_t i = 0; i < list.triangles.size() && inside; ++i)
      check("triangle vertex", i, list.triangles[i].x, list.triangles[i].y, list.triangles[i].z);
    ++out.frames;
    out.framesWithAllInside += inside;
  }
  return out;
}

class DemoFraming : public testing::TestWithParam<std::string> {};

TEST_P(DemoFraming, EveryDrawnParticleIsInsideTheViewIn995PerMilleOfFrames) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/" + GetParam());
  ASSERT_TRUE(loaded) << loaded.error().text();
  // As `flurry render` does for a scene without a camera.
  scene::frameWholeClip(loaded->model, loaded->model.duration, loaded->view);
  const Framing f = measureFraming(*loaded);
  EXPECT_GE(double(f.framesWithAllInside), 0.995 * double(f.frames))
      << f.framesWithAllInside << " of " << f.frames << " frames; first out: " << f.firstOut;
}

// Snow is the one scene left out: a snowfall that fills the picture is born above it and settles
// past its sides, so some flake is outside the view in every frame (0 of 300). Its camera is the
// scene's own, and what it must hold is the snowfall: the share of flakes inside the view.
TEST(SnowFraming, MostFlakesAreInsideTheViewInEveryFrame) {
  // 0.708 at the least: the field's strips reach 2 m past the view's sides and each is as wide
  // as the view at its far end, so that the carpet has no edge in the picture (0.795 with the
  // rings before issue 30, which ended in one).
  constexpr double kLeastShare = 0.68;
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  ASSERT_TRUE(loaded->view.cameraGiven);
  const Framing f = measureFraming(*loaded);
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
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/demo_burst.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  ASSERT_TRUE(loaded->view.cameraGiven);
  const Framing f = measureFraming(*loaded);
  const auto reached = std::count_if(f.upperShare.begin(), f.upperShare.end(),
                                     [](double s) { return s >= kUpperShare; });
  std::printf("demo_burst: %lld of %lld frames with %.0f%% of the points in the upper half\n",
              (long long)reached, (long long)f.frames, 100 * kUpperShare);
  EXPECT_GE(double(reached), kFramesShare * double(f.frames));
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

}  // namespace
}  // namespace flurry
