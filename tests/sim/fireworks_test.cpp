// Fireworks: bursts on the fuse, as many sparks as configured, on schedule, colours over life.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene_loader.h"
#include "sim/draw_list.h"
#include "support.h"

namespace flurry::sim {
namespace {

// Shells at t = 0.5, 1.0 and 2.0 s with a 1 s fuse, each bursting into 50 sparks of 1.5 s.
const char* kShow = R"(dimension = 3
dt = 0.01
[[emitter]]
name = "shells"
times = [0.5, 1.0, 2.0]
velocity = [0, 20, 0]
lifetime = 1.0
fade = 0
colors = [[1.0, 0.2, 0.1]]
burst = "sparks"
burst_count = 50
burst_speed_min = 5
burst_speed_max = 8
[[emitter]]
name = "sparks"
size_min = 0.03
lifetime = 1.5
fade = 0.5
hot = 0.2
trail = 4
[[force]]
type = "gravity"
)";

Model show() {
  auto r = scene::loadSceneString(kShow, "show");
  EXPECT_TRUE(r) << r.error().text();
  return r->model;
}

std::int64_t sparks(const Simulation& s) {
  std::int64_t alive = 0;
  for (std::size_t i = 3; i < s.particleCount(); ++i)
    alive += s.isAlive(i);  // slots after the shells
  return alive;
}

TEST(Fireworks, BurstsOnTheFuseIntoTheConfiguredSparkCount) {
  auto s = Simulation::create(show());
  // The pool holds every spark alive at once: 3 bursts within a spark's 1.5 s life, x 50.
  EXPECT_EQ(s->particleCount(), 3u + 3 * 50 + 1);
  while (s->time() < 1.5 - 1e-9) {
    s->step();
    const double t = s->time();
    if (t < 1.5 - 1e-9) {
      ASSERT_EQ(sparks(*s), 0) << "burst before the fuse ended, t = " << t;
    }
  }
  EXPECT_EQ(sparks(*s), 50);  // the first shell, born at 0.5 s with a 1 s fuse
}

// The schedule: bursts at 1.5, 2.0 and 3.0 s, sparks living 1.5 s: the number alive over time
// is 50 x the bursts in (t - 1.5, t].
TEST(Fireworks, SparkCountOverTimeFollowsTheSchedule) {
  auto s = Simulation::create(show());
  const double bursts[] = {1.5, 2.0, 3.0};
  const std::size_t capacity = s->particleCount();
  for (int step = 1; step <= 500; ++step) {
    s->step();
    const double t = s->time();
    int live = 0;
    for (double b : bursts) live += (b <= t + 1e-9 && t < b + 1.5 - 1e-9);
    ASSERT_EQ(sparks(*s), 50 * live) << "t = " << t;
    ASSERT_EQ(s->particleCount(), capacity);  // the pool never grows
  }
}

// White-hot for the first 20% of life, then the shell's colour, alpha fading over the last
// 0.5 s: read back from the draw list.
TEST(Fireworks, ColoursFollowTheLifeCurve) {
  auto s = Simulation::create(show());
  auto sparkColour = [&]() {
    DrawList list;
    s->appendPoints(list);
    // Points come in slot order; skip the living shells (bright white, fade 0, colour red).
    for (const PointVertex& p : list.points) {
      if (p.size == 0.03f) return p;  // sparks are 3 cm, shells the look's 5 cm
    }
    return PointVertex{};
  };
  auto runTo = [&](double t) {
    while (s->time() < t - 1e-9) s->step();
  };
  runTo(1.51);  // a spark 0.01 s old: white-hot
  PointVertex p = sparkColour();
  EXPECT_GT(p.g, 240);
  EXPECT_GT(p.b, 240);
  runTo(2.2);  // the first burst's sparks are 0.7 s old: past the hot 20% (0.3 s): shell red
  s->step();
  DrawList list;
  s->appendPoints(list);
  bool sawRed = false;
  for (const PointVertex& q : list.points)
    sawRed =
        sawRed || (q.size == 0.03f && q.r == 255 && q.g == std::uint8_t(std::lround(0.2 * 255)) &&
                   q.b == std::uint8_t(std::lround(0.1 * 255)));
  EXPECT_TRUE(sawRed);
  runTo(2.9);  // 1.4 s old, 0.1 s left of a 0.5 s fade: alpha ~ 0.2
  list.clear();
  s->appendPoints(list);
  int fading = 0;
  for (const PointVertex& q : list.points) fading += (q.size == 0.03f && q.a > 30 && q.a < 75);
  EXPECT_GE(fading, 50);
  EXPECT_FALSE(list.lines.empty());  // trails
}

TEST(Fireworks, TheDemoSceneLoadsAndItsPoolsAreBounded) {
  auto r = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/fireworks.toml");
  ASSERT_TRUE(r) << r.error().text();
  auto s = Simulation::create(r->model);
  const std::size_t slots = s->particleCount();
  for (int step = 0; step < 600; ++step) {
    s->step();
    ASSERT_FALSE(s->findBlowUp());
  }
  EXPECT_EQ(s->particleCount(), slots);
  EXPECT_GT(s->emittedCount(), 13 * 400);  // every scheduled shell burst
}

TEST(Fireworks, BurstMustNameAPool) {
  std::string text = kShow;
  text.replace(text.find("burst = \"sparks\""), 16, "burst = \"nothing\"");
  auto r = scene::loadSceneString(text, "show");
  EXPECT_FALSE(r);
  EXPECT_NE(r.error().text().find("must name another [[emitter]]"), std::string::npos) << r.error().text();
}

}  // namespace
}  // namespace flurry::sim
