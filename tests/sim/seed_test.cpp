// The lecture's worked examples, to the digit.
#include <gtest/gtest.h>

#include "scene/scene_loader.h"
#include "sim/system.h"
#include "support.h"

namespace flurry::sim {
namespace {

// Exact arithmetic on dyadic numbers: only rounding could differ, and there is none here.
constexpr double kSeedTolerance = 1e-12;

Model loadSeed(const char* name) {
  auto r = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(r) << r.error().text();
  return r->model;
}

TEST(Seed, ProjectileExplicitEulerMatchesTheLecture) {
  auto s = Simulation::create(loadSeed("seed_projectile.toml"));
  s->step();
  EXPECT_NEAR(s->time(), 0.5, kSeedTolerance);
  EXPECT_NEAR(s->position(0).x(), -2.0, kSeedTolerance);
  EXPECT_NEAR(s->position(0).y(), 1.5, kSeedTolerance);
  EXPECT_NEAR(s->velocity(0).x(), 0.0, kSeedTolerance);
  EXPECT_NEAR(s->velocity(0).y(), 0.5, kSeedTolerance);
  s->step();
  EXPECT_NEAR(s->time(), 1.0, kSeedTolerance);
  EXPECT_NEAR(s->position(0).x(), -2.0, kSeedTolerance);
  EXPECT_NEAR(s->position(0).y(), 1.75, kSeedTolerance);
  EXPECT_NEAR(s->velocity(0).y(), -2.0, kSeedTolerance);
}

TEST(Seed, ProjectileInFloatStorageAgreesToFloatPrecision) {
  Model m = loadSeed("seed_projectile.toml");
  m.precision = Precision::Float;
  auto s = test::runSteps(m, 2);
  EXPECT_NEAR(s->position(0).y(), 1.75, 1e-6);  // float epsilon ~1.2e-7 times |x| ~ 2
  EXPECT_NEAR(s->velocity(0).y(), -2.0, 1e-6);
}

TEST(Seed, SpringPairForcesMatchTheLecture) {
  Model m = loadSeed("seed_spring_pair.toml");
  System<double> sys(m);
  State<double> s = sys.initialState(m);
  std::vector<double> f(s.dofs());
  sys.forces(s, 0.0, s.x(), s.v(), f.data());
  const std::size_t n = s.count;
  EXPECT_NEAR(f[0 * n + 0], 1.0, kSeedTolerance);  // f_1 = (1, 0)
  EXPECT_NEAR(f[1 * n + 0], 0.0, kSeedTolerance);
  EXPECT_NEAR(f[0 * n + 1], -1.0, kSeedTolerance);  // f_2 = (-1, 0)
  EXPECT_NEAR(f[1 * n + 1], 0.0, kSeedTolerance);
}

}  // namespace
}  // namespace flurry::sim
