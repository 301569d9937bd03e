// Chebyshev-accelerated local/global (Wang 2015) and the tolerance stopping rule: the same fixed
// point as the plain iterations, reached in fewer; a stop as soon as the step is converged;
// replays bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/cloth_sheet.h"
#include "support.h"

namespace flurry::sim {
namespace {

using Acc = Model::Acceleration;

// The cloth bench's sheet (scene/cloth_sheet.h) at 12 x 12, solved by local/global with the
// given acceleration, tolerance and cap.
Model sheet(Acc acceleration, double tolerance, int cap) {
  Model m = scene::clothSheet(12);
  m.implicitSolver = Model::ImplicitSolver::LocalGlobal;
  m.localGlobalAcceleration = acceleration;
  m.localGlobalTolerance = tolerance;
  m.localGlobalIterations = cap;
  return m;
}

// The sheet thrown out of its plane at 1 m/s: it flaps, the motion across the springs that the
// plain iterations converge slowest (hanging in its plane it converges in ~13 a step).
Model thrown(Model m) {
  for (Vec3& v : m.velocities) v = Vec3(0, 0, 1);
  return m;
}

// Both solved to an update of 1e-11 m a step over 10 steps of the thrown sheet. The error left
// in a step is ~ update rho / (1 - rho), rho ~ 0.999 plain here: ~1e-8 m a step, so 10 steps
// stay inside 1e-6 m of each other while a 2-iteration plain solve is far further away.
constexpr double kConverged = 1e-11;      // m, the update both stop at
constexpr double kSameFixedPoint = 1e-6;  // m, after 10 steps
constexpr int kCap = 20000;               // never reached: both converge (checked)
// With rho = 0.99 given, Chebyshev needed 9x fewer iterations than plain
// (1206 against 10716), asserted 4x. The default rho (chooseStepRho) gains little here.
constexpr int kFewer = 4;
constexpr double kThrownRho = 0.99;

TEST(LocalGlobal, ChebyshevReachesTheSameFixedPointInFewerIterations) {
  auto plain = test::runSteps(thrown(sheet(Acc::None, kConverged, kCap)), 10);
  Model tuned = thrown(sheet(Acc::Chebyshev, kConverged, kCap));
  tuned.localGlobalRho = kThrownRho;
  auto chebyshev = test::runSteps(tuned, 10);
  EXPECT_LT(maxDistance(*plain, *chebyshev), kSameFixedPoint);
  EXPECT_LT(plain->solverIterations(), 10 * kCap);  // converged, not capped
  std::printf(
      "[ thrown 12x12 sheet, 10 steps to 1e-11 m: plain %lld, chebyshev %lld iterations ]\n",
      (long long)plain->solverIterations(), (long long)chebyshev->solverIterations());
  EXPECT_LT(kFewer * chebyshev->solverIterations(), plain->solverIterations())
      << "plain " << plain->solverIterations() << ", chebyshev " << chebyshev->solverIterations();
  auto two = test::runSteps(thrown(sheet(Acc::None, 0, 2)), 10);
  EXPECT_GT(maxDistance(*plain, *two), 100 * kSameFixedPoint);  // the test can tell them apart
}

// L-BFGS with the local/global matrix as its first Hessian (Liu, Bouaziz & Kavan 2017) on the
// same thrown sheet: the same fixed point in far fewer iterations than plain, with no rho to
// choose (Chebyshev needs its rho tuned to do as well: 1206 iterations).
constexpr int kLbfgsFewer = 4;  // measured 6.7x (1593 against 10716 iterations)

TEST(LocalGlobal, LbfgsReachesTheSameFixedPointInFewerIterations) {
  auto plain = test::runSteps(thrown(sheet(Acc::None, kConverged, kCap)), 10);
  auto lbfgs = test::runSteps(thrown(sheet(Acc::LBFGS, kConverged, kCap)), 10);
  std::printf("[ thrown 12x12 sheet, 10 steps to 1e-11 m: plain %lld, lbfgs %lld iterations ]\n",
              (long long)plain->solverIterations(), (long long)lbfgs->solverIterations());
  EXPECT_LT(maxDistance(*plain, *lbfgs), kSameFixedPoint);
  EXPECT_LT(kLbfgsFewer * lbfgs->solverIterations(), plain->solverIterations());
}

// Newton's method (sim/newton_springs.h) solved to a step of 1e-11 m lands on the same fixed
// point as plain local/global, in a handful of iterations a step.
constexpr int kNewtonIterationsPerStep = 10;

TEST(NewtonSprings, ReachesLocalGlobalsFixedPointInAFewIterations) {
  auto plain = test::runSteps(thrown(sheet(Acc::None, kConverged, kCap)), 10);
  Model m = thrown(sheet(Acc::None, 0, 2));
  m.implicitSolver = Model::ImplicitSolver::Newton;
  m.newtonTolerance = kConverged;
  m.newtonIterations = 100;
  auto newton = test::runSteps(m, 10);
  std::printf("[ thrown 12x12 sheet, 10 steps: newton %lld iterations ]\n",
              (long long)newton->solverIterations());
  EXPECT_LT(maxDistance(*plain, *newton), kSameFixedPoint);
  EXPECT_LE(newton->solverIterations(), 10 * kNewtonIterationsPerStep);
}

// A rho above the true rate makes the weights amplify the slowest mode; the restart on growth
// of the update must still bring it to the same fixed point.
TEST(LocalGlobal, ChebyshevWithTooLargeRhoStillConverges) {
  Model m = thrown(sheet(Acc::Chebyshev, kConverged, kCap));
  m.localGlobalRho = 0.9999;
  auto over = test::runSteps(m, 10);
  auto plain = test::runSteps(thrown(sheet(Acc::None, kConverged, kCap)), 10);
  EXPECT_LT(maxDistance(*plain, *over), kSameFixedPoint);
  EXPECT_LT(over->solverIterations(), 10 * kCap);
}

// The first step of a sheet at rest in its hanging shape starts at the answer (x_n + h v_n with
// v = 0 and the springs already balancing gravity): one iteration shows the update is below the
// tolerance. The first step of the flat sheet flung sideways at 3 m/s is far from converged
// after 20 iterations, so the cap ends it.
constexpr double kTolerance = 1e-6;  // m
constexpr int kSmallCap = 20;

TEST(LocalGlobal, ToleranceStopsAnEasyStepEarlyAndAHardOneAtTheCap) {
  Model hanging = sheet(Acc::Chebyshev, kConverged, kCap);
  auto settled = test::runSteps(hanging, 60 * 30);  // 30 s: at rest
  Model easy = sheet(Acc::Chebyshev, kTolerance, kSmallCap);
  for (std::size_t i = 0; i < easy.positions.size(); ++i) {
    easy.positions[i] = settled->position(i);
    easy.velocities[i] = Vec3::Zero();
  }
  auto e = test::runSteps(easy, 1);
  EXPECT_LE(e->solverIterations(), 2);
  Model hard = sheet(Acc::Chebyshev, kTolerance, kSmallCap);
  for (std::size_t i = 0; i < hard.velocities.size(); ++i)
    hard.velocities[i] = Vec3(0, 0, i % 2 ? 3.0 : -3.0);
  EXPECT_EQ(test::runSteps(hard, 1)->solverIterations(), kSmallCap);
}

// The state hash after `steps` steps of `m` run straight, and after a checkpoint taken halfway
// was restored into a fresh simulation (whose solver factors at the halfway step, not at 0).
std::pair<std::uint64_t, std::uint64_t> straightAndRestoredHalfway(const Model& m, int steps) {
  std::vector<unsigned char> saved;
  auto half = test::runSteps(m, steps / 2);
  half->saveState(saved);
  auto restored = Simulation::create(m);
  EXPECT_TRUE(restored->loadState(saved.data(), saved.size(), half->stateHash()));
  for (int i = steps / 2; i < steps; ++i) restored->step();
  return {test::runSteps(m, steps)->stateHash(), restored->stateHash()};
}

// Chebyshev's rho comes from the matrix, not from the step that factored it, and the stopping
// rule depends on the state alone: two runs give the same bytes.
TEST(LocalGlobal, ChebyshevWithToleranceIsDeterministic) {
  const Model m = sheet(Acc::Chebyshev, kTolerance, 100);
  EXPECT_EQ(test::runSteps(m, 120)->stateHash(), test::runSteps(m, 120)->stateHash());
  const auto [straight, restored] = straightAndRestoredHalfway(m, 120);
  EXPECT_EQ(restored, straight);
}

// Contact inside the local/global solve (sim/local_global_contact.cpp). A particle at rest on a
// plane tilted by theta, under gravity, at the frame step: Coulomb friction holds it while
// tan(theta) < mu, and otherwise it slides at a = g (sin(theta) - mu cos(theta)) (implicit Euler's
// discrete x_n = a h^2 n (n + 1) / 2 from rest).
constexpr double kTilt = 0.5;            // rad: tan 0.546
constexpr double kFrameStep = 1.0 / 30;  // s
constexpr int kSlideSteps = 30;
// m: the hold is a pin of weight 1e6 times the row, so the particle leaks ~1e-6 of the push (g h^2)
// a step; 30 steps move a held one ~2e-7 m.
constexpr double kSlideTolerance = 1e-6;

Model onTiltedPlane(double mu) {
  Model m;
  m.dimension = 3;
  m.dt = kFrameStep;
  m.method = Method::ImplicitEuler;
  m.implicitSolver = Model::ImplicitSolver::LocalGlobal;
  m.positions = {Vec3::Zero()};
  m.velocities = {Vec3::Zero()};
  m.masses = {0.01};
  m.forces = {Gravity{}};
  m.colliders = {PlaneCollider{Vec3::Zero(), Vec3(-std::sin(kTilt), std::cos(kTilt), 0), 0.0, mu}};
  return m;
}

TEST(LocalGlobalContact, FrictionHoldsAParticleOnASlopeBelowItsAngleAndLetsItSlideAbove) {
  auto held = test::runSteps(onTiltedPlane(0.6), kSlideSteps);
  EXPECT_LT(held->position(0).norm(), kSlideTolerance);
  constexpr double mu = 0.2;
  auto slid = test::runSteps(onTiltedPlane(mu), kSlideSteps);
  const double a = 9.81 * (std::sin(kTilt) - mu * std::cos(kTilt));
  const double expected = a * kFrameStep * kFrameStep * kSlideSteps * (kSlideSteps + 1) / 2;
  const Vec3 down(-std::cos(kTilt), -std::sin(kTilt), 0);  // along the slope
  EXPECT_NEAR(slid->position(0).dot(down), expected, kSlideTolerance);
  EXPECT_NEAR(slid->position(0).dot(Vec3(-std::sin(kTilt), std::cos(kTilt), 0)), 0.0,
              kSlideTolerance);  // on the plane, not in it
}

// The drape's failure at the frame step: projected after the step, the sheet resting on the
// ball sank g h^2 into it each step and the springs out of the pushed ring carried it (g h^2 /
// spacing: 8.7% measured at 1/60 s on scenes/cloth_drape.toml). A 16 x 16 sheet laid on the
// ball at 1/30 s, held in the solve, rests with its threads within 2% (1.2% measured); the
// conjugate-gradient solver, whose contact is the projection after the step, stretches them
// past 5% (so the bound can fail).
constexpr double kHeldRestStrain = 0.02;
constexpr double kProjectedRestStrain = 0.05;

Model sheetOnBall(Model::ImplicitSolver solver, int n = 16) {
  Model m = scene::clothSheet(n);
  for (Vec3& x : m.positions) x = Vec3(x.x(), 1.02, x.y() - 1.5);  // flat, 2 cm above the top
  m.pinned.clear();
  m.dt = kFrameStep;
  m.implicitSolver = solver;
  m.localGlobalIterations = 10;
  m.colliders = {SphereCollider{Vec3::Zero(), 1.0, 0.0, 0.8}};
  return m;
}

double maxThreadStrain(const Simulation& s) {
  double worst = 0, shortest = s.model().springs.front().rest;
  for (const Spring& spring : s.model().springs) shortest = std::min(shortest, spring.rest);
  for (const Spring& spring : s.model().springs)
    if (spring.rest < 1.01 * shortest)
      worst = std::max(
          worst, std::abs((s.position(spring.a) - s.position(spring.b)).norm() / spring.rest - 1));
  return worst;
}

TEST(LocalGlobalContact, ASheetRestsOnABallAtTheFrameStepWithoutTheProjectionsStretch) {
  auto held = test::runSteps(sheetOnBall(Model::ImplicitSolver::LocalGlobal), 150);
  EXPECT_LT(maxThreadStrain(*held), kHeldRestStrain);
  auto projected = test::runSteps(sheetOnBall(Model::ImplicitSolver::ConjugateGradient), 150);
  EXPECT_GT(maxThreadStrain(*projected), kProjectedRestStrain) << maxThreadStrain(*held);
}

// Which particles are held, and so the factor, follow from the state: a run restored halfway
// (its fresh solver factored without contact) steps on bit for bit.
TEST(LocalGlobalContact, RestoredMidContactStepsOnBitForBit) {
  const auto [straight, restored] =
      straightAndRestoredHalfway(sheetOnBall(Model::ImplicitSolver::LocalGlobal), 40);
  EXPECT_EQ(restored, straight);
}

// With a multigrid cycle for the global step (sim/multigrid.h) contact rebuilds the hierarchy
// where the factor would be computed again: a 24 x 24 sheet (576 particles, two levels) rests on
// the ball as the direct solve's does, and replays bit for bit from a restored state.
Model multigridSheetOnBall() {
  Model m = sheetOnBall(Model::ImplicitSolver::LocalGlobal, 24);
  m.localGlobalSolve = Model::GlobalSolve::Multigrid;
  return m;
}

TEST(LocalGlobalContact, AMultigridSolveHoldsTheSheetOnTheBallAsTheDirectOneDoes) {
  auto direct = test::runSteps(sheetOnBall(Model::ImplicitSolver::LocalGlobal, 24), 150);
  auto cycled = test::runSteps(multigridSheetOnBall(), 150);
  std::printf("[ 24 x 24 on the ball, 150 steps: thread strain direct %.4f, multigrid %.4f ]\n",
              maxThreadStrain(*direct), maxThreadStrain(*cycled));
  EXPECT_LT(maxThreadStrain(*cycled), kHeldRestStrain);
  double lowest = 1e9;  // the ball's top is at y = 1: a sheet that fell through ends far below
  for (std::size_t i = 0; i < cycled->particleCount(); ++i)
    lowest = std::min(lowest, cycled->position(i).y());
  EXPECT_GT(lowest, -1.0);
}

TEST(LocalGlobalContact, AMultigridSolveRestoredMidContactStepsOnBitForBit) {
  const auto [straight, restored] = straightAndRestoredHalfway(multigridSheetOnBall(), 40);
  EXPECT_EQ(restored, straight);
}

}  // namespace
}  // namespace flurry::sim
