// The draw list: springs coloured by strain when the look asks for it.
#include "sim/draw.h"

#include <gtest/gtest.h>

#include "scene/scene_loader.h"
#include "sim/simulation.h"

namespace flurry::sim {
namespace {

// Three springs of rest length 1: one at rest, one stretched by strainScale, one compressed by
// half of it.
Model threeSprings() {
  Model m;
  m.dimension = 3;
  m.positions = {Vec3(0, 0, 0),    Vec3(1, 0, 0), Vec3(0, 2, 0),
                 Vec3(1.05, 2, 0), Vec3(0, 4, 0), Vec3(0.975, 4, 0)};
  m.velocities.assign(6, Vec3::Zero());
  m.masses.assign(6, 1.0);
  for (int k = 0; k < 3; ++k) m.springs.push_back({2 * k, 2 * k + 1, 10, 0, 1.0});
  m.look.springStrainColors = true;
  m.look.strainScale = 0.05;
  return m;
}

std::array<std::uint8_t, 4> rgba(const LineVertex& v) {
  return {v.r, v.g, v.b, v.a};
}
std::array<std::uint8_t, 4> bytes(const Eigen::Vector4d& c) {
  return {colorByte(c[0]), colorByte(c[1]), colorByte(c[2]), colorByte(c[3])};
}

TEST(DrawList, SpringsColouredByStrain) {
  const Model m = threeSprings();
  auto sim = Simulation::create(m);
  DrawList list;
  appendToDrawList(*sim, list);
  ASSERT_EQ(list.lines.size(), 6u);
  const Eigen::Vector4d rest = m.look.springColor;
  Eigen::Vector4d stretched = kStretchColor, halfCompressed = 0.5 * (rest + kCompressColor);
  stretched[3] = halfCompressed[3] = rest[3];
  EXPECT_EQ(rgba(list.lines[0]), bytes(rest));
  EXPECT_EQ(rgba(list.lines[1]), bytes(rest));  // both ends of a segment share its colour
  EXPECT_EQ(rgba(list.lines[2]), bytes(stretched));
  EXPECT_EQ(rgba(list.lines[4]), bytes(halfCompressed));
  EXPECT_EQ(rgba(list.lines[5]), bytes(halfCompressed));
}

TEST(DrawList, StrainBeyondTheScaleSaturatesAndPlainSpringsKeepTheirColour) {
  Look look;
  look.strainScale = 0.05;
  EXPECT_EQ(bytes(strainColor(look, 0.5)), bytes(strainColor(look, 0.05)));
  Model m = threeSprings();
  m.look.springStrainColors = false;
  auto sim = Simulation::create(m);
  DrawList list;
  appendToDrawList(*sim, list);
  for (const LineVertex& v : list.lines) EXPECT_EQ(rgba(v), bytes(m.look.springColor));
}

// The settled layer of the snow scene (at a test's emission rate): settled points lie on the
// ground, every alive flake is drawn once (live or settled), and the settled set is the same
// from any frame of an epoch.
TEST(DrawList, SettledLayerHoldsGroundFlakesThatDoNotChangeThisEpoch) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  Model m = loaded->model;
  ASSERT_GT(m.look.settledLayer, 0.0);
  m.emitters[0].rate = 400;
  auto sim = Simulation::create(m);
  while (sim->time() < 9.0 - 1e-9) sim->step();  // epoch [9, 10) with settled_layer = 1
  DrawList a;
  appendToDrawList(*sim, a);
  for (int k = 0; k < 20; ++k) sim->step();  // a third of a second later, same epoch
  DrawList b;
  appendToDrawList(*sim, b);
  EXPECT_EQ(a.settledKey, 9);
  EXPECT_EQ(b.settledKey, 9);
  ASSERT_GT(a.settledPoints.size(), 100u);
  EXPECT_EQ(a.settledPoints.size(), b.settledPoints.size());
  for (std::size_t i = 0; i < a.settledPoints.size() && i < b.settledPoints.size(); ++i) {
    EXPECT_EQ(a.settledPoints[i].x, b.settledPoints[i].x);
    EXPECT_EQ(a.settledPoints[i].a, b.settledPoints[i].a);
    EXPECT_EQ(a.settledPoints[i].y, 0.0f);
  }
  EXPECT_EQ(b.points.size() + b.settledPoints.size(), sim->aliveCount());
}

// Later in the snowfall flakes on the ground fade (the last 3 s of their 14): those fading
// through the whole epoch [14, 15) join the layer with their alpha at both ends, which differ by
// one epoch of the fade, 0.9 * 255 / 3 = 76.5 (76 or 77 after rounding each); the layer is the
// same from any frame of the epoch, and settledMix is the frame's place in it.
TEST(DrawList, FlakesFadingThroughTheEpochJoinTheLayerWithBothAlphas) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  Model m = loaded->model;
  ASSERT_EQ(m.emitters[0].fade, 3.0);
  ASSERT_EQ(m.look.settledLayer, 1.0);
  m.emitters[0].rate = 400;
  auto sim = Simulation::create(m);
  while (sim->time() < 14.0 - 1e-9) sim->step();
  DrawList a;
  appendToDrawList(*sim, a);
  for (std::int64_t k = stepsToReach(0.5, m.dt); k > 0; --k) sim->step();  // half the epoch
  DrawList b;
  appendToDrawList(*sim, b);
  EXPECT_EQ(a.settledKey, 14);
  EXPECT_EQ(b.settledKey, 14);
  EXPECT_NEAR(a.settledMix, 0.0f, 1e-6);
  EXPECT_NEAR(b.settledMix, 0.5f, 1e-5);
  ASSERT_EQ(b.settledEndAlpha.size(), b.settledPoints.size());
  ASSERT_EQ(a.settledEndAlpha, b.settledEndAlpha);
  ASSERT_EQ(a.settledPoints.size(), b.settledPoints.size());
  std::size_t fading = 0;
  for (std::size_t i = 0; i < b.settledPoints.size(); ++i) {
    EXPECT_EQ(a.settledPoints[i].a, b.settledPoints[i].a);
    EXPECT_EQ(a.settledPoints[i].x, b.settledPoints[i].x);
    const int drop = int(b.settledPoints[i].a) - int(b.settledEndAlpha[i]);
    if (drop == 0) continue;
    ++fading;
    EXPECT_TRUE(drop == 76 || drop == 77) << "point " << i << " drops " << drop;
  }
  EXPECT_GT(fading, 200u);  // ~400 a second start fading: two seconds' worth fade all epoch
  EXPECT_EQ(b.points.size() + b.settledPoints.size(), sim->aliveCount());
}

}  // namespace
}  // namespace flurry::sim
