#include "study/cloth_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "sim/simulation.h"
#include "study/accuracy.h"

namespace flurry::study {

std::vector<ClothSetting> clothSettings() {
  using Acc = sim::Model::Acceleration;
  std::vector<ClothSetting> out;
  for (Acc acc : {Acc::None, Acc::Chebyshev})
    for (int k : {1, 2, 5, 10, 20}) {
      const char* prefix = acc == Acc::None ? "local_global_" : "chebyshev_";
      out.push_back({prefix + std::to_string(k), sim::Model::ImplicitSolver::LocalGlobal, acc, k});
    }
  // Tolerances on the per-step update, capped at 100 iterations. The error left in a step is
  // ~ tol rho / (1 - rho), rho ~ 0.99 where the sheet flaps: these aim at 1 mm and 0.1 mm.
  for (Acc acc : {Acc::None, Acc::Chebyshev})
    for (double tol : {1e-6, 1e-7}) {
      char name[64];
      std::snprintf(name, sizeof name, "%s_tol_%g", acc == Acc::None ? "local_global" : "chebyshev",
                    tol);
      out.push_back({name, sim::Model::ImplicitSolver::LocalGlobal, acc, 100, tol});
    }
  for (int k : {5, 10, 20})
    out.push_back(
        {"lbfgs_" + std::to_string(k), sim::Model::ImplicitSolver::LocalGlobal, Acc::LBFGS, k});
  for (double tol : {1e-6, 1e-7}) {
    char name[64];
    std::snprintf(name, sizeof name, "lbfgs_tol_%g", tol);
    out.push_back({name, sim::Model::ImplicitSolver::LocalGlobal, Acc::LBFGS, 100, tol});
  }
  constexpr auto kMultigrid = sim::Model::GlobalSolve::Multigrid;
  for (int k : {1, 2, 5, 10, 20})
    out.push_back({"multigrid_" + std::to_string(k), sim::Model::ImplicitSolver::LocalGlobal,
                   Acc::None, k, 0, kMultigrid});
  for (double tol : {1e-6, 1e-7}) {
    char name[64];
    std::snprintf(name, sizeof name, "multigrid_tol_%g", tol);
    out.push_back({name, sim::Model::ImplicitSolver::LocalGlobal, Acc::None, 100, tol, kMultigrid});
  }
  out.push_back({"newton_cg", sim::Model::ImplicitSolver::ConjugateGradient, Acc::None, 0});
  out.push_back({"newton_1e-6", sim::Model::ImplicitSolver::Newton, Acc::None, 20, 1e-6});
  return out;
}

sim::Model withSetting(const sim::Model& model, const ClothSetting& setting) {
  sim::Model m = model;
  m.method = sim::Method::ImplicitEuler;
  m.precision = sim::Precision::Double;
  m.implicitSolver = setting.solver;
  m.localGlobalAcceleration = setting.acceleration;
  if (setting.iterations > 0) m.localGlobalIterations = setting.iterations;
  m.localGlobalTolerance = setting.tolerance;
  m.localGlobalSolve = setting.solve;
  if (setting.solver == sim::Model::ImplicitSolver::Newton) {
    m.newtonIterations = setting.iterations;
    m.newtonTolerance = setting.tolerance;
    m.localGlobalTolerance = 0;
  }
  return m;
}

sim::Model convergedSetting(const sim::Model& model, double tolerance) {
  return withSetting(model, {"converged", sim::Model::ImplicitSolver::Newton,
                             sim::Model::Acceleration::None, kReferenceCap, tolerance});
}

std::vector<sim::Vec3> positionsAfter(const sim::Model& model, double seconds, double* wallSeconds,
                                      double* iterationsPerStep, double* maxStrain) {
  auto s = sim::Simulation::create(model);
  const std::int64_t steps = sim::stepAtOrBefore(seconds, model.dt);
  const auto start = std::chrono::steady_clock::now();
  while (s->stepCount() < steps) s->step();
  if (wallSeconds)
    *wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (iterationsPerStep)
    *iterationsPerStep = double(s->solverIterations()) / double(std::max<std::int64_t>(1, steps));
  if (maxStrain) *maxStrain = sim::maxSpringStrain(*s);
  std::vector<sim::Vec3> x(s->particleCount());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = s->position(i);
  return x;
}

ClothRun runCloth(const sim::Model& model, const ClothSetting& setting, double seconds,
                  const std::vector<sim::Vec3>& converged, const std::vector<sim::Vec3>& smallDt,
                  double minSeconds) {
  const sim::Model m = withSetting(model, setting);
  ClothRun r{setting.name};
  double wall = 0;
  const auto x = positionsAfter(m, seconds, &wall, &r.iterationsPerStep, &r.maxStrain);
  r.errorConverged = maxDistance(x, converged);
  r.errorSmallDt = maxDistance(x, smallDt);
  // The runs are deterministic: the errors are the first run's.
  const RepeatedTime t = repeatToMinimum(wall, minSeconds, [&] {
    (void)positionsAfter(m, seconds, &wall);
    return wall;
  });
  const double steps = double(std::max<std::int64_t>(1, sim::stepAtOrBefore(seconds, model.dt)));
  r.msPerStep = 1e3 * t.median / steps;
  r.repetitions = t.repetitions;
  return r;
}

}  // namespace flurry::study
