// The draw list: springs coloured by strain when the look asks for it.
#include <gtest/gtest.h>

#include "scene/scene_loader.h"
#include "sim/draw.h"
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

// The physics reports facts, not the layer: every alive flake is a point, and the settled ones
// (on the ground, y = 0) name their point and their emitter's fade; the settled set only grows
// between two frames of the same flakes.
TEST(DrawList, SettledFlakesAreReportedAsFacts) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  Model m = loaded->model;
  m.emitters[0].rate = 400;
  auto sim = Simulation::create(m);
  while (sim->time() < 9.0 - 1e-9) sim->step();
  DrawList list;
  appendToDrawList(*sim, list);
  EXPECT_DOUBLE_EQ(list.time, sim->time());
  EXPECT_EQ(list.points.size(), sim->aliveCount());
  ASSERT_GT(list.settled.size(), 100u);
  ASSERT_EQ(list.fades.size(), m.emitters.size());
  EXPECT_EQ(list.fades[0].fade, m.emitters[0].fade);
  for (const SettledPoint& s : list.settled) {
    ASSERT_LT(s.point, list.points.size());
    EXPECT_EQ(list.points[s.point].y, 0.0f);  // on the ground
    EXPECT_LE(s.settled, list.time);
    EXPECT_LT(s.birth, s.settled);
    EXPECT_GT(s.death, list.time);
  }
}

}  // namespace
}  // namespace flurry::sim
