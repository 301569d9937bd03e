// Small models for physics tests, built in code so each test shows exactly what it runs.
#pragma once

#include <cmath>
#include <memory>

#include "sim/model.h"
#include "sim/simulation.h"

namespace flurry::sim::test {

// x'' = -omega^2 x: a unit mass on a zero-rest-length spring to a pinned anchor at the origin,
// released from x = 1 at rest. The force is exactly -k x (k = omega^2), so theory applies as is.
inline Model oscillator(double omega, double dt, Method method, double damping = 0) {
  Model m;
  m.dimension = 2;
  m.dt = dt;
  m.method = method;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  m.velocities = {Vec3::Zero(), Vec3::Zero()};
  m.masses = {1, 1};
  m.pinned = {0};
  m.springs = {Spring{0, 1, omega * omega, damping, 0.0}};
  return m;
}

inline std::unique_ptr<Simulation> runSteps(const Model& m, std::int64_t steps) {
  auto s = Simulation::create(m);
  for (std::int64_t i = 0; i < steps; ++i) s->step();
  return s;
}

// Least-squares slope of log(y) against log(x).
inline double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += std::log(x[i]) / x.size();
    my += std::log(y[i]) / y.size();
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxy / sxx;
}

}  // namespace flurry::sim::test
