// Determinism is a contract: the same model gives bit-identical state, run after run. The hashes
// below are committed constants; a change that alters them changes results and must say so.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>

#include "sim/random.h"
#include "support.h"

namespace flurry::sim {
namespace {

// 1,000 particles (a jittered 10x10x10 block) with every force kind, springs along x, ten
// pinned particles and a ground plane.
Model everyForceScene(Method method, Precision precision) {
  Model m;
  m.dimension = 3;
  m.dt = 0.002;
  m.method = method;
  m.precision = precision;
  m.seed = 1234;
  for (int c = 0; c < 10; ++c)
    for (int b = 0; b < 10; ++b)
      for (int a = 0; a < 10; ++a) {
        std::uint64_t i = m.positions.size();
        auto u = [&](int k) { return uniform01(hashCounter(m.seed, 1, i, k)) - 0.5; };
        m.positions.emplace_back(0.1 * a + 0.01 * u(0), 0.5 + 0.1 * b + 0.01 * u(1), 0.1 * c);
        m.velocities.emplace_back(u(2), u(3), u(4));
        m.masses.push_back(0.01 * (1 + u(5)));
      }
  for (int i = 0; i < 1000; ++i)
    if (i % 10 != 9) m.springs.push_back(Spring{i, i + 1, 50.0, 0.05, 0.1});
  for (int p = 990; p < 1000; ++p) m.pinned.push_back(p);
  Turbulence turbulence;
  turbulence.coupling = 0.01;
  Vortex vortex;
  vortex.center = Vec3(0.5, 1, 0.5);
  vortex.axis = Vec3(0, 1, 0);
  vortex.coupling = 0.01;
  m.forces = {Gravity{Vec3(0, -9.81, 0)},
              ConstantForce{Vec3(0.001, 0, 0)},
              WindDrag{Vec3(1, 0, 0.5), 0.002},
              LinearDrag{0.001},
              QuadraticDrag{0.002},
              vortex,
              turbulence,
              PenaltyWall{Vec3(1.2, 0, 0), Vec3(-1, 0, 0), 100.0, 0.1}};
  m.colliders = {PlaneCollider{Vec3(0, 0.3, 0), Vec3(0, 1, 0), 0.4, 0.3}};
  return m;
}

struct Case {
  Method method;
  Precision precision;
  std::uint64_t hash;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << methodName(c.method);
}

class Determinism : public testing::TestWithParam<Case> {};

TEST_P(Determinism, FiveHundredStepsHashToTheCommittedConstant) {
  const Case c = GetParam();
  const Model m = everyForceScene(c.method, c.precision);
  auto first = test::runSteps(m, 500);
  auto second = test::runSteps(m, 500);  // reset, step, compare
  EXPECT_EQ(first->stateHash(), second->stateHash());
  Model threaded = m;
  threaded.threads = 2;  // the per-particle forces split over two threads: the same bits
  EXPECT_EQ(test::runSteps(threaded, 500)->stateHash(), c.hash);
  EXPECT_FALSE(first->findBlowUp().has_value());
  for (std::size_t i = 0; i < first->particleCount(); ++i)  // the ground plane holds (y >= 0.3)
    ASSERT_GE(first->position(i).y(), 0.3 - 1e-6) << "particle " << i;
  EXPECT_EQ(first->stateHash(), c.hash) << std::hex << "got 0x" << first->stateHash();
}

// With 1 and with 2 threads (the per-particle forces: vortex, turbulence, quadratic drag, wall).
INSTANTIATE_TEST_SUITE_P(
    EveryForce, Determinism,
    testing::Values(Case{Method::SymplecticEuler, Precision::Double, 0x90e52ba09a0a8dbeULL},
                    Case{Method::RK4, Precision::Double, 0x81864908a26c10d2ULL},
                    Case{Method::Verlet, Precision::Double, 0xef3e1c67ab841f6eULL},
                    Case{Method::ImplicitEuler, Precision::Double, 0xad81854c572a855eULL},
                    Case{Method::SymplecticEuler, Precision::Float, 0x4fb50e0d535d75f9ULL}),
    [](const auto& info) {
      return std::string(methodName(info.param.method)) +
             (info.param.precision == Precision::Float ? "_float" : "_double");
    });

// A snowfall in small: births drawn from (seed, emitter, particle) hashes, deaths, turbulence,
// a sticky ground.
Model emittedSnow(Method method, Precision precision) {
  Model m;
  m.dimension = 3;
  m.dt = 1.0 / 60;
  m.seed = 77;
  m.method = method;
  m.precision = precision;
  Emitter e;
  e.rate = 600;
  e.lifetime = 2;
  e.boxMin = Vec3(-2, 1.5, -2);
  e.boxMax = Vec3(2, 2, 2);
  e.velocityJitter = 0.3;
  e.massMin = 2e-6;
  e.massMax = 5e-6;
  m.emitters = {e};
  Turbulence turbulence;
  turbulence.coupling = 1.5e-5;
  m.forces = {Gravity{}, QuadraticDrag{3e-5}, turbulence};
  m.colliders = {PlaneCollider{Vec3::Zero(), Vec3(0, 1, 0), 0, 0, true}};
  return m;
}

// Emitters too.
TEST(Determinism, EmittedSnowHashesToTheCommittedConstant) {
  Model m = emittedSnow(Method::SymplecticEuler, Precision::Double);
  auto a = test::runSteps(m, 300), b = test::runSteps(m, 300);
  EXPECT_EQ(a->stateHash(), b->stateHash());
  m.threads = 3;
  EXPECT_EQ(test::runSteps(m, 300)->stateHash(), a->stateHash());
  EXPECT_EQ(a->stateHash(), 0x9fa49bfbe6b1ccd2ULL) << std::hex << "got 0x" << a->stateHash();
}

// Velocity Verlet passes over the 64-slot blocks with no moving particle (State::moving); the
// constants are what it gave when it still updated every slot (f27eed8), in both precisions and
// on 1 and 3 threads. (Since the hash covers the masses, the settle times and the step count,
// the constants are those of the same trajectories with those arrays mixed in.)
TEST(Determinism, EmittedSnowUnderVerletHashesAsWhenEverySlotWasUpdated) {
  for (const auto& [precision, hash] : {std::pair{Precision::Double, 0x5ef706bac46188caULL},
                                        std::pair{Precision::Float, 0x7f3c7afbc4b0aa2dULL}})
    for (const int threads : {1, 3}) {
      Model m = emittedSnow(Method::Verlet, precision);
      m.threads = threads;
      const std::uint64_t got = test::runSteps(m, 300)->stateHash();
      EXPECT_EQ(got, hash) << std::hex << "got 0x" << got << ", " << threads << " threads";
    }
}

}  // namespace
}  // namespace flurry::sim
