// Emitters and the snow scene's physics: birth schedule, terminal speed, the ground, flat memory.
#include <gtest/gtest.h>

#include <cmath>

#include "cli/scene_loader.h"
#include "sim/system.h"
#include "support.h"

namespace flurry::sim {
namespace {

Model fallingFlakes(double rate, double lifetime, double mass) {
  Model m;
  m.dimension = 3;
  m.dt = 1.0 / 60;
  m.method = Method::SymplecticEuler;
  m.seed = 9;
  Emitter e;
  e.rate = rate;
  e.lifetime = lifetime;
  e.boxMin = Vec3(-1, 50, -1);
  e.boxMax = Vec3(1, 51, 1);
  e.massMin = e.massMax = mass;
  m.emitters = {e};
  m.forces = {Gravity{Vec3(0, -9.81, 0)}, QuadraticDrag{3e-5}};
  return m;
}

// Particle k is born at k / rate, so after t seconds floor(t * rate) + 1 have been born.
TEST(Emitter, EmissionCountIsRateTimesTime) {
  Model m = fallingFlakes(250, 100, 3e-6);
  auto s = Simulation::create(m);
  for (int step = 0; step < 600; ++step) {
    s->step();
    const double t = s->time();
    ASSERT_EQ(s->emittedCount(), std::int64_t(std::floor(t * 250 + 1e-9)) + 1) << "t = " << t;
  }
  EXPECT_EQ(s->aliveCount(), std::size_t(s->emittedCount()));  // none has reached its lifetime
}

// m v' = m g - c |v| v: terminal speed sqrt(m g / c) = 0.99045 m/s for 3 mg at c = 3e-5 kg/m.
// Flakes older than 4 s (40 drag time constants m / (c v) = 0.1 s) are within 2%.
TEST(Emitter, FlakesReachTheAnalyticTerminalSpeed) {
  Model m = fallingFlakes(50, 100, 3e-6);
  auto s = test::runSteps(m, 600);
  const double terminal = std::sqrt(3e-6 * 9.81 / 3e-5);
  int checked = 0;
  for (std::size_t i = 0; i < s->particleCount(); ++i) {
    if (!s->isAlive(i) || s->position(i).y() > 51 - 4.0 * terminal) continue;  // the older ones
    EXPECT_NEAR(s->velocity(i).norm(), terminal, 0.02 * terminal) << "flake " << i;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// Capacity is ceil(rate * lifetime) + 1 slots from the start; over a run 30x the lifetime the
// slot count never changes while births go on and the living stay at rate * lifetime.
TEST(Emitter, MemoryStaysFlatOverALongRun) {
  Model m = fallingFlakes(300, 2.0, 3e-6);
  auto s = Simulation::create(m);
  const std::size_t capacity = s->particleCount();
  EXPECT_EQ(capacity, 601u);
  for (int step = 0; step < 60 * 60; ++step) {
    s->step();
    ASSERT_EQ(s->particleCount(), capacity);
  }
  EXPECT_GT(s->emittedCount(), 300 * 59);
  EXPECT_NEAR(double(s->aliveCount()), 300 * 2.0, 2);  // rate x lifetime, +-1 at the ends
}

// The snow scene itself: flakes settle on the sticky ground and none is ever below it.
TEST(Snow, NoFlakeGoesBelowTheGroundAndFlakesSettle) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error;
  Model m = *loaded.model;
  m.emitters[0].rate = 400;  // the scene's physics at a test's size
  auto s = Simulation::create(m);
  for (int step = 0; step < 8 * 60; ++step) {
    s->step();
    if (step % 30) continue;
    for (std::size_t i = 0; i < s->particleCount(); ++i) {
      if (s->isAlive(i)) {
        ASSERT_GE(s->position(i).y(), 0.0) << "flake " << i << " step " << step;
      }
    }
  }
  int settled = 0;
  for (std::size_t i = 0; i < s->particleCount(); ++i)
    if (s->isAlive(i) && s->position(i).y() == 0.0) {
      EXPECT_EQ(s->velocity(i), Vec3::Zero());
      ++settled;
    }
  EXPECT_GT(settled, 100);
}

// (On screen, projected through the camera: tests/render/golden_test.cpp, SnowScene.)
TEST(Snow, DefaultSceneHasAHundredThousandFlakesAlive) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error;
  const Emitter& e = loaded.model->emitters.at(0);
  // Alive at the first frame (t = prewarm) and after it: rate x min(t, lifetime).
  EXPECT_GE(e.rate * std::min(loaded.model->prewarm, e.lifetime), 1e5) << "too few flakes";
}

// The moving runs (the 64-slot blocks an explicit step may not pass over) follow births and
// freezes: each block holding a particle with 1/m > 0 is in a run, no other block is, and
// neighbouring blocks merge. (That a step over the runs alone gives the same bits is
// determinism_test's EmittedSnowHashesToTheCommittedConstant, whose constant predates them.)
TEST(Emitter, MovingRunsFollowBirthsAndFreezes) {
  Model m = fallingFlakes(100, 10, 3e-6);  // 1,001 empty slots
  System<float> system(m);
  State<float> state = system.initialState(m);
  using Runs = std::vector<std::array<std::size_t, 2>>;
  EXPECT_EQ(system.movingRuns(), Runs{});
  for (std::size_t slot : {5, 63, 64, 200, 1000}) system.setSlot(slot, 3e-6f);
  EXPECT_EQ(system.movingRuns(), (Runs{{0, 128}, {192, 256}, {960, 1001}}));
  system.freeze(state, 5);  // 63 keeps block 0 moving
  EXPECT_EQ(system.movingRuns(), (Runs{{0, 128}, {192, 256}, {960, 1001}}));
  system.freeze(state, 63);
  system.freeze(state, 63);    // frozen twice: counted once
  system.setSlot(200, 4e-6f);  // reborn in place: still one particle
  system.freeze(state, 200);
  EXPECT_EQ(system.movingRuns(), (Runs{{64, 128}, {960, 1001}}));
  system.setSlot(1000, 0);  // no mass: 1/m = 0
  EXPECT_EQ(system.movingRuns(), (Runs{{64, 128}}));
}

}  // namespace
}  // namespace flurry::sim
