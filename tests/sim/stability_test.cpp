// Stability where methods fail, on x'' = -w^2 x (w = 1, so wh = h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support.h"

namespace flurry::sim {
namespace {

// Blown up: energy above 1e4 times its start, or non-finite, within 4000 steps. Just below a
// limit the bounded energy of symplectic Euler peaks near 1/(1 - (wh/2)^2) ~ 500 at 0.1% below,
// under the threshold; 0.1% above it grows ~6% a step, past it in far fewer than 4000 steps. So
// the verdict flips within ~0.1% of the true limit, ten times finer than the 1% asserted.
bool blowsUp(Method method, double wh) {
  auto s = Simulation::create(test::oscillator(1.0, wh, method));
  const double e0 = s->energy();
  for (int i = 0; i < 4000; ++i) {
    s->step();
    const double e = s->energy();
    if (!std::isfinite(e) || e > 1e4 * e0) return true;
  }
  return false;
}

double criticalStep(Method method, double lo, double hi) {
  EXPECT_FALSE(blowsUp(method, lo));
  EXPECT_TRUE(blowsUp(method, hi));
  while (hi - lo > 1e-4 * lo) {
    const double mid = 0.5 * (lo + hi);
    (blowsUp(method, mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Stability, SymplecticEulerLimitIsTwo) {
  EXPECT_NEAR(criticalStep(Method::SymplecticEuler, 1.0, 3.0), 2.0, 0.02);
}

TEST(Stability, VerletLimitIsTwo) {
  EXPECT_NEAR(criticalStep(Method::Verlet, 1.0, 3.0), 2.0, 0.02);
}

TEST(Stability, Rk4LimitIsTwoRootTwo) {
  const double limit = 2 * std::numbers::sqrt2;
  EXPECT_NEAR(criticalStep(Method::RK4, 1.0, 4.0), limit, 0.01 * limit);
}

// Explicit Euler multiplies w^2 x^2 + v^2 by exactly 1 + (wh)^2 each step; midpoint by
// 1 + (wh)^4 / 4. 1e-9 relative: the energies are O(1), rounding is ~1e-16 per step.
TEST(Stability, EulerAndMidpointEnergyGrowthIsExact) {
  for (double wh : {0.01, 0.1, 0.5, 1.0}) {
    for (Method method : {Method::Euler, Method::Midpoint}) {
      auto s = Simulation::create(test::oscillator(1.0, wh, method));
      const double expected = method == Method::Euler ? 1 + wh * wh : 1 + std::pow(wh, 4) / 4;
      double previous = s->energy();
      for (int i = 0; i < 20; ++i) {
        s->step();
        const double e = s->energy();
        EXPECT_NEAR(e / previous, expected, 1e-9 * expected) << methodName(method) << " wh=" << wh;
        previous = e;
      }
    }
  }
}

TEST(Stability, ImplicitEulerStaysBoundedAtHundred) {
  auto s = Simulation::create(test::oscillator(1.0, 100.0, Method::ImplicitEuler));
  const double e0 = s->energy();
  for (int i = 0; i < 1000; ++i) {
    s->step();
    ASSERT_LE(s->energy(), e0 * (1 + 1e-12)) << "step " << i;  // backward Euler only dissipates
  }
  EXPECT_FALSE(s->findBlowUp().has_value());
}

// Symplectic methods: the energy error oscillates but does not drift over 1e5 steps at wh = 0.1.
// Compare the largest relative error in the first and the last 10% of the run: a drift would
// make the second grow; bounded oscillation keeps them equal (5% slack for the sampling of the
// oscillation). The size bound is the method's: O(wh) for symplectic Euler, O(wh^2) for Verlet.
TEST(Stability, SymplecticMethodsHaveNoEnergyDrift) {
  for (auto [method, bound] :
       {std::pair{Method::SymplecticEuler, 0.06}, std::pair{Method::Verlet, 0.003}}) {
    auto s = Simulation::create(test::oscillator(1.0, 0.1, method));
    const double e0 = s->energy();
    const int steps = 100000, window = steps / 10;
    double first = 0, last = 0;
    for (int i = 1; i <= steps; ++i) {
      s->step();
      const double err = std::abs(s->energy() - e0) / e0;
      if (i <= window) first = std::max(first, err);
      if (i > steps - window) last = std::max(last, err);
    }
    EXPECT_LT(last, 1.05 * first) << methodName(method);
    EXPECT_LT(last, bound) << methodName(method);
  }
}

}  // namespace
}  // namespace flurry::sim
