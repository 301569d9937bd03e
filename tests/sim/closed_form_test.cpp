// Closed forms: free fall, linear drag (with and without gravity), harmonic oscillators.
#include <gtest/gtest.h>

#include <cmath>

#include "support.h"

namespace flurry::sim {
namespace {

using test::oscillator;
using test::runSteps;

Model oneParticle(Vec3 x0, Vec3 v0, double mass, Method method, double dt) {
  Model m;
  m.dimension = 3;
  m.dt = dt;
  m.method = method;
  m.positions = {x0};
  m.velocities = {v0};
  m.masses = {mass};
  return m;
}

// Under constant acceleration the Taylor series ends at t^2, so the second-order and higher
// methods are exact; only rounding remains (a few ulps of |x| ~ 10 over 50 steps).
constexpr double kExactArithmetic = 1e-11;

TEST(ClosedForm, FreeFallIsExactForSecondOrderMethods) {
  const Vec3 x0(1, 2, 3), v0(0.5, 4, -1), g(0, -9.81, 0.3);
  for (Method method : {Method::Midpoint, Method::RK4, Method::Verlet}) {
    Model m = oneParticle(x0, v0, 2.0, method, 0.02);
    m.forces = {Gravity{g}};
    auto s = runSteps(m, 50);
    const double t = s->time();
    Vec3 x = x0 + v0 * t + 0.5 * g * t * t, v = v0 + g * t;
    EXPECT_LT((s->position(0) - x).norm(), kExactArithmetic) << methodName(method);
    EXPECT_LT((s->velocity(0) - v).norm(), kExactArithmetic) << methodName(method);
  }
}

// The two Euler variants have closed forms of their own under constant g:
//   explicit:   x_n = x0 + n h v0 + g h^2 n (n - 1) / 2
//   symplectic: x_n = x0 + n h v0 + g h^2 n (n + 1) / 2
TEST(ClosedForm, FreeFallEulerVariantsFollowTheirSums) {
  const Vec3 x0(0, 10, 0), v0(1, 0, 0), g(0, -9.81, 0);
  const double h = 0.05;
  const int n = 40;
  for (Method method : {Method::Euler, Method::SymplecticEuler}) {
    Model m = oneParticle(x0, v0, 1.0, method, h);
    m.forces = {Gravity{g}};
    auto s = runSteps(m, n);
    double sum = method == Method::Euler ? n * (n - 1) / 2.0 : n * (n + 1) / 2.0;
    Vec3 x = x0 + n * h * v0 + g * h * h * sum;
    EXPECT_LT((s->position(0) - x).norm(), kExactArithmetic) << methodName(method);
    EXPECT_LT((s->velocity(0) - (v0 + n * h * g)).norm(), kExactArithmetic);
  }
}

// m v' = m g - c v:  v(t) = v_T + (v0 - v_T) e^{-ct/m},  v_T = m g / c,
//                    x(t) = x0 + v_T t + (v0 - v_T) (m/c) (1 - e^{-ct/m}).
// RK4 at h = 1e-3 with c/m = 0.5 has a global error ~ (h c/m)^4 ~ 1e-13; 1e-10 leaves room for
// rounding over 3000 steps.
TEST(ClosedForm, LinearDragWithGravityApproachesTerminalVelocity) {
  const double mass = 2.0, c = 1.0, h = 1e-3;
  const Vec3 x0(0, 0, 0), v0(3, 5, -2), g(0, -9.81, 0);
  for (bool withGravity : {false, true}) {
    Model m = oneParticle(x0, v0, mass, Method::RK4, h);
    m.forces = {LinearDrag{c}};
    if (withGravity) m.forces.push_back(Gravity{g});
    auto s = runSteps(m, 3000);
    const double t = s->time(), decay = std::exp(-c * t / mass);
    Vec3 vT = withGravity ? Vec3(mass * g / c) : Vec3::Zero();
    Vec3 v = vT + (v0 - vT) * decay;
    Vec3 x = x0 + vT * t + (v0 - vT) * (mass / c) * (1 - decay);
    EXPECT_LT((s->velocity(0) - v).norm(), 1e-10);
    EXPECT_LT((s->position(0) - x).norm(), 1e-10);
  }
}

// x'' = -w^2 x from x = 1, v = 0: x = cos(wt). RK4's phase error is ~ t w (wh)^4 / 120 in x,
// w times that in v: at w = 2, h = 0.0025, t = 5 about 5e-11 and 1e-10; bounds are 4x that.
TEST(ClosedForm, UndampedOscillatorIsACosine) {
  const double w = 2.0, h = 0.0025;
  auto s = runSteps(oscillator(w, h, Method::RK4), 2000);
  const double t = s->time();
  EXPECT_NEAR(s->position(1).x(), std::cos(w * t), 2e-10);
  EXPECT_NEAR(s->velocity(1).x(), -w * std::sin(w * t), 4e-10);
}

// x'' + 2 gamma x' + w^2 x = 0 with spring damping k_d = 2 gamma m:
// x = e^{-gamma t} (cos(wd t) + gamma/wd sin(wd t)), wd = sqrt(w^2 - gamma^2).
TEST(ClosedForm, DampedOscillatorDecaysAsTheory) {
  const double w = 3.0, kd = 0.8, gamma = kd / 2, wd = std::sqrt(w * w - gamma * gamma);
  auto s = runSteps(oscillator(w, 0.002, Method::RK4, kd), 2500);
  const double t = s->time();
  const double x = std::exp(-gamma * t) * (std::cos(wd * t) + gamma / wd * std::sin(wd * t));
  EXPECT_NEAR(s->position(1).x(), x, 1e-10);
}

}  // namespace
}  // namespace flurry::sim

namespace flurry::sim {
namespace {

// The fused RK4 of uniform affine forces evaluates RK4's stability polynomial instead of the
// four stages (sim/integrators.cpp): the same step to rounding. A zero quadratic drag forces the
// generic stage-by-stage path; after 300 steps the two agree to 1e-13 relative, a few hundred
// ulps of accumulated reordering (a wrong polynomial coefficient would be off by ~h^2 a ~ 1e-4).
constexpr double kReorderedRounding = 1e-13;

TEST(FusedKernels, Rk4OfAffineForcesMatchesTheGenericFormToRounding) {
  Model m;
  m.dimension = 3;
  m.dt = 0.013;
  m.method = Method::RK4;
  for (int i = 0; i < 100; ++i) {
    m.positions.emplace_back(i * 0.1, std::sin(i), 0.5);
    m.velocities.emplace_back(std::cos(i), 0.3 * i, -1);
    m.masses.push_back(0.5 + 0.01 * i);
  }
  m.forces = {Gravity{Vec3(0, -9.81, 0.5)}, LinearDrag{0.2}, WindDrag{Vec3(2, 0, 1), 0.1}};
  for (int dim : {3, 2}) {
    m.dimension = dim;
    Model generic = m;
    generic.forces.push_back(QuadraticDrag{0.0});
    auto fused = test::runSteps(m, 300);
    auto reference = test::runSteps(generic, 300);
    for (std::size_t i = 0; i < 100; ++i) {
      const Vec3 x = reference->position(i), v = reference->velocity(i);
      EXPECT_LE((fused->position(i) - x).norm(), kReorderedRounding * x.norm()) << i;
      EXPECT_LE((fused->velocity(i) - v).norm(), kReorderedRounding * v.norm()) << i;
    }
  }
}

}  // namespace
}  // namespace flurry::sim
