// Emitters and the snow scene's physics: birth schedule, terminal speed, the ground, flat memory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "scene/scene_loader.h"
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
  ASSERT_TRUE(loaded) << loaded.error().text();
  Model m = loaded->model;
  m.emitters.resize(1);      // the field in front of the camera alone:
  m.emitters[0].rate = 400;  // the scene's physics at a test's size
  auto s = Simulation::create(m);
  const std::int64_t steps = stepsToReach(8, m.dt), every = std::max<std::int64_t>(1, steps / 16);
  for (std::int64_t step = 0; step < steps; ++step) {
    s->step();
    if (step % every) continue;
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

// Snow's flakes at time T under `method` at step dt, from the scene's own physics at a test's size.
struct Flakes {
  Model model;
  double dt = 0;
  std::vector<Vec3> x;
  std::vector<char> alive;
};
Flakes snowFlakes(const Model& scene, Method method, double dt, double T) {
  Flakes f{scene, dt, {}, {}};
  f.model.method = method;
  f.model.dt = dt;
  auto s = Simulation::create(f.model);
  for (std::int64_t n = stepsToReach(T, dt); s->stepCount() < n;) s->step();
  for (std::size_t i = 0; i < s->particleCount(); ++i) {
    f.x.push_back(s->position(i));
    f.alive.push_back(s->isAlive(i));
  }
  return f;
}

// Mean distance in pixels, through the scene's camera at its image height, between the flakes of
// `a` and of the reference `r` that were spawned at the same instant in both. (Births fall on
// step boundaries: particle k, due at start + k / rate, enters at the first step time at or
// after that, so only those whose step times agree have had the same flight to compare.)
double meanPixelError(const Flakes& a, const Flakes& r, double T, const render::View& view,
                      std::size_t& compared) {
  const Emitter& e = r.model.emitters.at(0);
  const double cap = double(e.capacity());
  const double f = 0.5 * view.height / std::tan(0.5 * view.camera.fovDegrees * M_PI / 180);
  const Vec3 eye = view.camera.position.cast<double>();
  // The particle in slot i: k = i mod capacity, born within the last lifetime, from k0 on.
  const double k0 = std::floor((T - e.start - e.lifetime) * e.rate);
  double sum = 0;
  compared = 0;
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    if (!a.alive[i] || !r.alive[i]) continue;
    const double k = k0 + std::fmod(double(i) - std::fmod(k0, cap) + cap, cap);
    const double due = e.start + k / e.rate;
    auto entered = [&](double dt) { return std::ceil(due / dt - 1e-9) * dt; };
    if (std::abs(entered(a.dt) - entered(r.dt)) > 1e-9) continue;
    sum += (a.x[i] - r.x[i]).norm() * f / (r.x[i] - eye).norm();
    ++compared;
  }
  return compared ? sum / double(compared) : INFINITY;
}

// The scene's method and step earn their place: against RK4 at 1/16 of the step, after 6 s (the
// flakes born in the first second have landed, the later ones are in the air), velocity Verlet
// at 1/30 s keeps flakes 0.015 px from where they should be on average, 25x closer than
// symplectic Euler at 1/60 s (0.37 px) for the same number of force evaluations. (With the full
// scene at 12 s: 0.074 against 0.37 px.) An error far below what the step can give would mean a
// broken comparison.
TEST(Snow, ItsStepKeepsFlakesWithinATenthOfAPixel) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  Model m = loaded->model;
  m.emitters.resize(1);  // the field in front of the camera alone, at a test's rate
  m.emitters[0].rate = 1000;
  const double T = 6, dt = m.dt;
  const Flakes ref = snowFlakes(m, Method::RK4, dt / 16, T);
  const Flakes scene = snowFlakes(m, m.method, dt, T);
  const Flakes before = snowFlakes(m, Method::SymplecticEuler, 1.0 / 60, T);  // the old choice
  std::size_t n = 0, nBefore = 0;
  const double err = meanPixelError(scene, ref, T, loaded->view, n);
  const double errBefore = meanPixelError(before, ref, T, loaded->view, nBefore);
  std::printf(
      "snow, mean flake error at %.0f s: %s at 1/%.0f s %.3f px (%zu flakes), "
      "symplectic Euler at 1/%.0f s %.3f px (%zu)\n",
      T, std::string(methodName(m.method)).c_str(), 1 / dt, err, n, 60.0, errBefore, nBefore);
  EXPECT_GT(n, 300u);
  EXPECT_LT(err, 0.1);
  EXPECT_GT(err, 1e-4);
  EXPECT_LT(err * 3, errBefore);
}

// (On screen, projected through the camera: tests/render/golden_test.cpp, SnowScene.)
TEST(Snow, DefaultSceneHasAHundredThousandFlakesAlive) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  // Alive at the first frame (t = prewarm) and after it: the sum of rate x min(t, lifetime).
  double alive = 0;
  for (const Emitter& e : loaded->model.emitters)
    alive += e.rate * std::min(loaded->model.prewarm, e.lifetime);
  EXPECT_GE(alive, 1e5) << "too few flakes";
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
  // The runs kept up to date by setMass and freeze are the runs rebuilt from 1/m alone (what a
  // checkpoint load does).
  auto rebuilt = [&] {
    MovingBlocks fresh;
    fresh.rebuild(state.invMass);
    return fresh.runs();
  };
  EXPECT_EQ(state.moving.runs(), Runs{});
  for (std::size_t slot : {5, 63, 64, 200, 1000}) state.setMass(slot, 3e-6f);
  EXPECT_EQ(state.moving.runs(), (Runs{{0, 128}, {192, 256}, {960, 1001}}));
  EXPECT_EQ(state.moving.runs(), rebuilt());
  state.freeze(5);  // 63 keeps block 0 moving
  EXPECT_EQ(state.moving.runs(), (Runs{{0, 128}, {192, 256}, {960, 1001}}));
  state.freeze(63);
  state.freeze(63);           // frozen twice: counted once
  state.setMass(200, 4e-6f);  // reborn in place: still one particle
  state.freeze(200);
  EXPECT_EQ(state.moving.runs(), (Runs{{64, 128}, {960, 1001}}));
  EXPECT_EQ(state.moving.runs(), rebuilt());
  state.setMass(1000, 0);  // no mass: 1/m = 0
  EXPECT_EQ(state.moving.runs(), (Runs{{64, 128}}));
  EXPECT_EQ(state.moving.runs(), rebuilt());
}

}  // namespace
}  // namespace flurry::sim
