// The settled-layer policy (render/settled_layer.h) on the snow scene's draw lists: plain CPU,
// no GL.
#include "render/settled_layer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene_loader.h"
#include "sim/draw.h"
#include "sim/simulation.h"

namespace flurry::render {
namespace {

struct Snow {
  sim::Model model;
  double epoch = 0;
};

Snow snow() {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  EXPECT_TRUE(loaded) << loaded.error().text();
  Snow s{loaded->model, loaded->view.settledLayer};
  s.model.emitters.resize(1);      // the field in front of the camera alone,
  s.model.emitters[0].rate = 400;  // at a test's emission rate
  return s;
}

std::size_t inLayer(const SettledLayer& layer) {
  std::size_t n = 0;
  for (auto f : layer.inLayer) n += f;
  return n;
}

// The settled layer holds ground flakes that do not change this epoch: they lie on the ground,
// every alive flake is drawn once (live or in the layer), and the layer is the same from any
// frame of an epoch.
TEST(SettledLayer, HoldsGroundFlakesThatDoNotChangeThisEpoch) {
  Snow s = snow();
  ASSERT_GT(s.epoch, 0.0);
  auto sim = sim::Simulation::create(s.model);
  while (sim->time() < 9.0 - 1e-9) sim->step();  // epoch [9, 10) with settled_layer = 1
  sim::DrawList a;
  sim::appendToDrawList(*sim, a);
  for (int k = 0; k < 20; ++k) sim->step();  // a third of a second later, same epoch
  sim::DrawList b;
  sim::appendToDrawList(*sim, b);
  SettledLayer la, lb;
  splitSettled(a, s.epoch, la);
  splitSettled(b, s.epoch, lb);
  EXPECT_EQ(la.key, 9);
  EXPECT_EQ(lb.key, 9);
  ASSERT_GT(la.points.size(), 100u);
  EXPECT_EQ(la.points.size(), lb.points.size());
  for (std::size_t i = 0; i < la.points.size() && i < lb.points.size(); ++i) {
    EXPECT_EQ(la.points[i].x, lb.points[i].x);
    EXPECT_EQ(la.points[i].a, lb.points[i].a);
    EXPECT_EQ(la.points[i].y, 0.0f);
  }
  EXPECT_EQ(inLayer(lb), lb.points.size());  // each layer point leaves the live ones once
  EXPECT_EQ(b.points.size(), sim->aliveCount());
}

// Later in the snowfall flakes on the ground fade (the last 3 s of their lifetime L): those
// fading through the whole epoch [L, L + 1) join the layer with their alpha at both ends, which
// differ by one epoch of the fade, 0.9 * 255 / 3 = 76.5 (76 or 77 after rounding each); the layer
// is the same from any frame of the epoch, and its mix is the frame's place in it.
TEST(SettledLayer, FlakesFadingThroughTheEpochJoinWithBothAlphas) {
  Snow s = snow();
  ASSERT_EQ(s.model.emitters[0].fade, 3.0);
  ASSERT_EQ(s.epoch, 1.0);
  const double life = s.model.emitters[0].lifetime;
  ASSERT_EQ(life, std::floor(life));  // an epoch starts at L
  auto sim = sim::Simulation::create(s.model);
  while (sim->time() < life - 1e-9) sim->step();
  sim::DrawList a;
  sim::appendToDrawList(*sim, a);
  for (std::int64_t k = sim::stepsToReach(0.5, s.model.dt); k > 0; --k) sim->step();
  sim::DrawList b;
  sim::appendToDrawList(*sim, b);
  SettledLayer la, lb;
  splitSettled(a, s.epoch, la);
  splitSettled(b, s.epoch, lb);
  EXPECT_EQ(la.key, std::int64_t(life));
  EXPECT_EQ(lb.key, std::int64_t(life));
  EXPECT_NEAR(la.mix, 0.0f, 1e-6);
  EXPECT_NEAR(lb.mix, 0.5f, 1e-5);
  ASSERT_EQ(lb.endAlpha.size(), lb.points.size());
  ASSERT_EQ(la.endAlpha, lb.endAlpha);
  ASSERT_EQ(la.points.size(), lb.points.size());
  std::size_t fading = 0;
  for (std::size_t i = 0; i < lb.points.size(); ++i) {
    EXPECT_EQ(la.points[i].a, lb.points[i].a);
    EXPECT_EQ(la.points[i].x, lb.points[i].x);
    const int drop = int(lb.points[i].a) - int(lb.endAlpha[i]);
    if (drop == 0) continue;
    ++fading;
    EXPECT_TRUE(drop == 76 || drop == 77) << "point " << i << " drops " << drop;
  }
  EXPECT_GT(fading, 200u);  // ~400 a second start fading: two seconds' worth fade all epoch
  EXPECT_EQ(b.points.size(), sim->aliveCount());
}

// The policy reads only the facts: a point settled after the epoch's start, one still white-hot
// at it, and one whose fade starts inside the epoch stay live; one that keeps its look and one
// fading through the whole epoch join the layer.
TEST(SettledLayer, JoinsOnlyPointsWhoseLookIsKnownForTheWholeEpoch) {
  sim::DrawList list;
  list.time = 3.25;  // epoch [3, 4) of 1 s
  list.fades = {{0, 0, 1}, {0.5, 0, 1}, {0, 2, 1}};
  for (int k = 0; k < 5; ++k) list.points.push_back({float(k), 0, 0, 0.1f, 255, 255, 255, 255});
  list.settled = {{0, 0, 2.0, 0, 100},   // keeps its look: in
                  {1, 0, 3.1, 0, 100},   // settled after the epoch's start: live
                  {2, 1, 1.0, 0, 8},     // white-hot until t = 4: live
                  {3, 2, 1.0, 0, 5.5},   // fade starts at 3.5, inside the epoch: live
                  {4, 2, 1.0, 0, 4.5}};  // fading from 2.5 to 4.5, all epoch: in
  SettledLayer layer;
  splitSettled(list, 1.0, layer);
  EXPECT_EQ(layer.key, 3);
  EXPECT_FLOAT_EQ(layer.mix, 0.25f);
  EXPECT_EQ(layer.inLayer, (std::vector<std::uint8_t>{1, 0, 0, 0, 1}));
  ASSERT_EQ(layer.points.size(), 2u);
  EXPECT_EQ(layer.points[1].a, sim::colorByte(1.5 / 2));  // alpha at the start: (4.5 - 3) / 2
  ASSERT_EQ(layer.endAlpha.size(), 2u);
  EXPECT_EQ(layer.endAlpha[0], 255);
  EXPECT_EQ(layer.endAlpha[1], sim::colorByte(0.5 / 2));
}

}  // namespace
}  // namespace flurry::render
