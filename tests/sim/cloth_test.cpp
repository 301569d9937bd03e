// Cloth: implicit Euler at the frame step, where the explicit methods fail.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene_loader.h"
#include "support.h"

namespace flurry::sim {
namespace {

// The demo cloth's springs and masses (scenes/cloth.toml) on a 12 x 12 sheet, pinned along the
// top, gravity only: w dt ~ 24 at dt = 1/60 s.
Model smallCloth(Method method, bool localGlobal = false) {
  auto r = scene::loadSceneString(R"(dimension = 3
dt = 0.0166666666666667
method = "implicit_euler"
[[grid]]
origin = [-0.2, 0.5, 0]
spacing = [0.031746, 0.031746, 0]
counts = [12, 12, 1]
mass = 0.001
structural = 2000.0
shear = 500.0
bend = 50.0
spring_damping = 0.02
pin = "top"
[[force]]
type = "gravity"
)",
                                  "cloth");
  EXPECT_TRUE(r) << r.error().text();
  Model m = r->model;
  m.method = method;
  if (localGlobal) m.implicitSolver = Model::ImplicitSolver::LocalGlobal;
  return m;
}

// Hanging at rest: the weight below the top row (12 particles x 1 g x 9.81) over a 2000 N/m
// structural spring of 3.2 cm gives ~0.2% strain at the top; 1% bounds it with the shear and
// bend springs' share. Energy (kinetic + elastic + gravity) only falls after the first seconds.
class ClothSolvers : public testing::TestWithParam<bool> {};

TEST_P(ClothSolvers, ImplicitEulerHangsAtRestAtTheFrameStep) {
  auto s = Simulation::create(smallCloth(Method::ImplicitEuler, GetParam()));
  double energyAt10 = 0, peakAfter10 = -1e300;
  for (int step = 1; step <= 60 * 60; ++step) {
    s->step();
    ASSERT_FALSE(s->findBlowUp()) << "step " << step;
    if (step == 600) energyAt10 = s->energy();
    if (step > 600) peakAfter10 = std::max(peakAfter10, s->energy());
  }
  EXPECT_LT(maxSpringStrain(*s), 0.01) << "max strain " << maxSpringStrain(*s);
  EXPECT_LE(peakAfter10, energyAt10 + 1e-9 * std::abs(energyAt10)) << "energy grew";
  double speed = 0;
  for (std::size_t i = 0; i < s->particleCount(); ++i)
    speed = std::max(speed, s->velocity(i).norm());
  EXPECT_LT(speed, 1e-3);  // at rest
  std::printf("[ cloth 12x12, implicit Euler (%s), dt = 1/60 s, 60 s: max strain %.4f%% ]\n",
              GetParam() ? "local/global" : "CG", 100 * maxSpringStrain(*s));
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, ClothSolvers, testing::Values(false, true),
                         [](const auto& info) {
                           return info.param ? "LocalGlobal" : "ConjugateGradient";
                         });

// The two solvers take the same backward Euler step: after 2 s from the same start their
// sheets agree to a fraction of the sag (local/global stops after 10 iterations, CG at 1e-8).
TEST(Cloth, LocalGlobalAndNewtonCgAgree) {
  auto cg = test::runSteps(smallCloth(Method::ImplicitEuler, false), 120);
  auto lg = test::runSteps(smallCloth(Method::ImplicitEuler, true), 120);
  double worst = 0;
  for (std::size_t i = 0; i < cg->particleCount(); ++i)
    worst = std::max(worst, (cg->position(i) - lg->position(i)).norm());
  EXPECT_LT(worst, 0.01) << "max position difference " << worst << " m";
}

TEST(Cloth, SymplecticEulerBlowsUpAtTheFrameStep) {
  auto s = Simulation::create(smallCloth(Method::SymplecticEuler));
  std::optional<BlowUp> blowUp;
  for (int step = 0; step < 600 && !blowUp; ++step) {
    s->step();
    blowUp = s->findBlowUp();
  }
  ASSERT_TRUE(blowUp) << "symplectic Euler survived w dt ~ 24";
  EXPECT_NE(describeBlowUp(*blowUp, s->model()).find("implicit_euler"), std::string::npos);
}

// advanceTo, the one stepping loop, stops on the step that blew up (the one a step-by-step scan
// finds) with describeBlowUp's text, and before the first step after a stop is asked for.
TEST(Simulation, AdvanceToStopsAtTheBlowUpStepOrWhenAskedTo) {
  const Model m = smallCloth(Method::SymplecticEuler);
  auto scanned = Simulation::create(m);
  std::optional<BlowUp> blowUp;
  while (scanned->stepCount() < 600 && !blowUp) {
    scanned->step();
    blowUp = scanned->findBlowUp();
  }
  ASSERT_TRUE(blowUp);
  auto advanced = Simulation::create(m);
  const Status reached = advanced->advanceTo(600);
  ASSERT_FALSE(reached);
  EXPECT_EQ(reached.error().kind, ErrorKind::BlowUp);
  EXPECT_EQ(reached.error().message, describeBlowUp(*blowUp, m));
  EXPECT_EQ(advanced->stepCount(), blowUp->step);

  auto stopped = Simulation::create(smallCloth(Method::ImplicitEuler));
  int asked = 0;
  const Status early = stopped->advanceTo(100, [&] { return ++asked > 10; });
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().kind, ErrorKind::Interrupted);
  EXPECT_EQ(stopped->stepCount(), 10);
  EXPECT_TRUE(stopped->advanceTo(12));  // no token: on to the target
  EXPECT_EQ(stopped->stepCount(), 12);
}

// A particle hanging from a pinned one on a spring settles where k x = m g: extension m g / k.
TEST(Cloth, HangingSpringSagsByMgOverKWithBothSolvers) {
  Model m;
  m.dimension = 2;
  m.dt = 1.0 / 60;
  m.method = Method::ImplicitEuler;
  m.positions = {Vec3(0, 0, 0), Vec3(0, -0.5, 0)};
  m.velocities = {Vec3::Zero(), Vec3::Zero()};
  m.masses = {1, 0.2};
  m.pinned = {0};
  m.springs = {Spring{0, 1, 80.0, 0.5, 0.5}};
  m.forces = {Gravity{Vec3(0, -9.81, 0)}};
  for (bool localGlobal : {false, true}) {
    m.implicitSolver =
        localGlobal ? Model::ImplicitSolver::LocalGlobal : Model::ImplicitSolver::ConjugateGradient;
    m.localGlobalIterations = 50;  // a single spring: converged, so the fixed point is exact
    auto s = test::runSteps(m, 60 * 30);
    const double sag = -s->position(1).y() - 0.5;
    EXPECT_NEAR(sag, 0.2 * 9.81 / 80.0, 1e-9) << (localGlobal ? "local/global" : "CG");
  }
}

}  // namespace
}  // namespace flurry::sim
