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
  m.look.springColorBy = Look::SpringColoring::Strain;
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
  m.look.springColorBy = Look::SpringColoring::Plain;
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
  m.emitters.resize(1);  // the field in front of the camera alone, at a test's rate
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

namespace flurry::sim {
namespace {

// A 3 x 2 sheet folded along its middle column: the left cell lies in z = 0 (normal +z), the
// right one is bent up to x = 1 + cos(a), z = sin(a). Lit along +z with no ambient, a particle
// on the left edge shades |n.l| = 1, one on the right edge |cos(a)|, both ends of each spring
// by its own particle: the brightness follows |n.l| end by end.
Model foldedSheet(double angle) {
  auto r = scene::loadSceneString(R"(dimension = 3
[[grid]]
spacing = [1, 1, 0]
counts = [3, 2, 1]
structural = 1
[render]
light = [0, 0, 2]
ambient = 0
[render.springs]
color = [1, 1, 1, 1]
color_by = "normal"
)",
                                  "sheet");
  EXPECT_TRUE(r) << r.error().text();
  Model m = r->model;
  for (int i : {2, 5})
    m.positions[std::size_t(i)] = Vec3(1 + std::cos(angle), i / 3, std::sin(angle));
  return m;
}

TEST(DrawList, SpringsShadedByTheSurfaceNormalFollowTwoSidedLambert) {
  const double angle = 1.0;  // rad
  const Model m = foldedSheet(angle);
  ASSERT_EQ(m.faces.size(), 4u);  // two triangles a cell
  auto sim = Simulation::create(m);
  DrawList list;
  appendToDrawList(*sim, list);
  ASSERT_EQ(list.lines.size(), 2 * m.springs.size());
  const std::uint8_t lit = colorByte(1.0), edgeOn = colorByte(std::abs(std::cos(angle)));
  for (std::size_t s = 0; s < m.springs.size(); ++s)
    for (int end = 0; end < 2; ++end) {
      const int p = end == 0 ? m.springs[s].a : m.springs[s].b;
      const LineVertex& v = list.lines[2 * s + std::size_t(end)];
      if (p % 3 == 0) {
        EXPECT_EQ(v.r, lit) << "particle " << p;
      } else if (p % 3 == 2) {
        EXPECT_EQ(v.r, edgeOn) << "particle " << p;
      }
      EXPECT_EQ(v.a, 255);  // shading changes the colour, not the opacity
    }
  // Two-sided: the sheet's back (light along -z) shades the same.
  Look back = m.look;
  back.light = -back.light;
  EXPECT_DOUBLE_EQ(shade(back, Eigen::Vector3d(0, 0, 1)), shade(m.look, Eigen::Vector3d(0, 0, 1)));
  EXPECT_DOUBLE_EQ(shade(m.look, Eigen::Vector3d::Zero()), 1.0);  // on no face: unshaded
}

TEST(DrawList, TheSurfaceIsItsFacesWithShadedCorners) {
  Model m = foldedSheet(1.0);
  m.look.showSprings = false;
  m.look.showSurface = true;
  m.look.surfaceColor = {0.5, 0.5, 0.5, 1};
  auto sim = Simulation::create(m);
  DrawList list;
  appendToDrawList(*sim, list);
  ASSERT_EQ(list.triangles.size(), 3 * m.faces.size());
  EXPECT_TRUE(list.lines.empty());
  const Face& f = m.faces[0];  // the left cell's: its corner 0 is particle 0, lit fully
  EXPECT_EQ(f.a, 0);
  EXPECT_EQ(list.triangles[0].r, colorByte(0.5));
  EXPECT_EQ(list.triangles[0].x, 0.0f);
}

}  // namespace
}  // namespace flurry::sim
