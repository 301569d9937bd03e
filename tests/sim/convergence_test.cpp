// Measured convergence orders against the exact solution of x'' = -w^2 x.
#include <gtest/gtest.h>

#include <cmath>

#include "support.h"

namespace flurry::sim {
namespace {

class Convergence : public testing::TestWithParam<MethodTraits> {};

// Position error at T = 2 (w = 1) for h = T/20 ... T/320: small enough to be asymptotic, large
// enough that RK4's smallest error (~1e-10) stays far above rounding (~1e-15). The issue's
// +-0.15 band is the tolerance on the fitted slope.
TEST_P(Convergence, MeasuredOrderMatchesTheory) {
  const MethodTraits e = GetParam();
  const double w = 1.0, T = 2.0;
  std::vector<double> dts, errors;
  for (int steps : {20, 40, 80, 160, 320}) {
    const double h = T / steps;
    auto s = test::runSteps(test::oscillator(w, h, e.method), steps);
    dts.push_back(h);
    errors.push_back(std::abs(s->position(1).x() - std::cos(w * T)));
  }
  const double slope = test::logLogSlope(dts, errors);
  EXPECT_NEAR(slope, e.order, 0.15)
      << e.name << " errors " << errors.front() << " .. " << errors.back();
}

// Every row of the method table: its order is measured, a new method's too.
INSTANTIATE_TEST_SUITE_P(AllMethods, Convergence, testing::ValuesIn(kMethodTraits),
                         [](const auto& info) { return std::string(info.param.name); });

// With velocity-dependent forces Verlet must stay second order (docs/methods.md): damped
// oscillator, error against the closed form.
TEST(Convergence, VerletStaysSecondOrderUnderDamping) {
  const double w = 1.0, kd = 0.5, gamma = kd / 2, wd = std::sqrt(w * w - gamma * gamma), T = 2.0;
  const double exact = std::exp(-gamma * T) * (std::cos(wd * T) + gamma / wd * std::sin(wd * T));
  std::vector<double> dts, errors;
  for (int steps : {20, 40, 80, 160, 320}) {
    auto s = test::runSteps(test::oscillator(w, T / steps, Method::Verlet, kd), steps);
    dts.push_back(T / steps);
    errors.push_back(std::abs(s->position(1).x() - exact));
  }
  EXPECT_NEAR(test::logLogSlope(dts, errors), 2.0, 0.15);
}

}  // namespace
}  // namespace flurry::sim
