#include "study/accuracy.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>

#include "sim/simulation.h"
#include "sim/system.h"

namespace flurry::study {
namespace odeint = boost::numeric::odeint;
using Phase = std::vector<double>;

namespace {

std::vector<sim::Vec3> positionsOf(const Phase& X, std::size_t n, int dim) {
  std::vector<sim::Vec3> out(n, sim::Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) out[i][k] = X[k * n + i];
  return out;
}

// Samples of a run: the step nearest below each reference time.
}  // namespace

Status referenceTrajectory(const sim::Model& model, const std::vector<double>& times,
                           ReferenceStepper stepper, double tolerance, Trajectory& out) {
  if (!model.emitters.empty())
    return badInput(
        "the reference solver follows a fixed set of particles: remove the "
        "[[emitter]] tables for an accuracy study");
  if (!model.colliders.empty())
    return badInput(
        "the reference solver cannot follow contact constraints: remove the "
        "[[collider]] tables for an accuracy study");
  sim::Model m = model;
  m.precision = sim::Precision::Double;
  sim::System<double> system(m);
  sim::State<double> s = system.initialState(m);
  const std::size_t dofs = s.dofs();
  // The adapter: odeint sees X' = [v; a(t, x, v)] over flurry's own force code.
  auto rhs = [&](const Phase& X, Phase& dX, double t) {
    std::copy(X.begin() + dofs, X.end(), dX.begin());
    system.accelerations(s, t, X.data(), X.data() + dofs, dX.data() + dofs);
  };
  Phase X = s.phase;
  out.times.clear();
  out.positions.clear();
  auto observe = [&](const Phase& state, double t) {
    out.times.push_back(t);
    out.positions.push_back(positionsOf(state, s.count, s.dim));
  };
  // integrate_times starts at its first time, which must be the initial state's: t = 0.
  std::vector<double> grid{0.0};
  grid.insert(grid.end(), times.begin(), times.end());
  const double dt0 = std::max(1e-6, times.back() * 1e-4);
  if (stepper == ReferenceStepper::DormandPrince5) {
    auto controlled =
        odeint::make_controlled(tolerance, tolerance, odeint::runge_kutta_dopri5<Phase>());
    odeint::integrate_times(controlled, rhs, X, grid.begin(), grid.end(), dt0, observe);
  } else {
    auto controlled =
        odeint::make_controlled(tolerance, tolerance, odeint::runge_kutta_fehlberg78<Phase>());
    odeint::integrate_times(controlled, rhs, X, grid.begin(), grid.end(), dt0, observe);
  }
  if (!out.times.empty() && times.front() > 0) {  // drop the t = 0 observation
    out.times.erase(out.times.begin());
    out.positions.erase(out.positions.begin());
  }
  return {};
}

double maxDifference(const Trajectory& a, const Trajectory& b) {
  double worst = 0;
  for (std::size_t k = 0; k < std::min(a.times.size(), b.times.size()); ++k)
    worst = std::max(worst, maxDistance(a.positions[k], b.positions[k]));
  return worst;
}

namespace {

// One timed run of runAgainst.
Run runOnce(const sim::Model& model, sim::Method method, double dt, const Trajectory& ref) {
  sim::Model m = model;
  m.method = method;
  m.dt = dt;
  Run r{method, dt};
  auto s = sim::Simulation::create(m);
  std::vector<sim::Vec3> x(s->particleCount());
  const double divergence = 1e3 * sceneSize(model);  // an error this large is a blow-up
  double sumSquares = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < ref.times.size() && !r.blewUp; ++k) {
    if (!s->advanceTo(sim::stepAtOrBefore(ref.times[k], dt))) {
      r.blewUp = true;
      break;
    }
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = s->position(i);
    const double e = maxDistance(x, ref.positions[k]);
    if (!std::isfinite(e) || e > divergence) r.blewUp = true;  // diverged, if still finite
    sumSquares += e * e;
    r.errorFinal = e;
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.steps = s->stepCount();
  r.forceEvals = s->forceEvaluations();
  r.work = r.forceEvals + s->solverIterations();
  r.errorL2 = std::sqrt(sumSquares / double(std::max<std::size_t>(1, ref.times.size())));
  if (r.blewUp) r.errorFinal = r.errorL2 = std::numeric_limits<double>::infinity();
  return r;
}

// Least-squares slope of y against x.
std::optional<double> slope(const double* x, const double* y, std::size_t n) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i] / double(n), my += y[i] / double(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  if (sxx == 0) return std::nullopt;
  return sxy / sxx;
}

// Whether every local slope of points [a, b) lies within the band around their fitted slope.
bool straight(const std::vector<double>& lx, const std::vector<double>& ly, std::size_t a,
              std::size_t b, double fit) {
  const double band = 0.2 + 0.1 * std::abs(fit);
  for (std::size_t i = a + 1; i < b; ++i)
    if (std::abs((ly[i] - ly[i - 1]) / (lx[i] - lx[i - 1]) - fit) > band) return false;
  return true;
}

}  // namespace

double maxDistance(const std::vector<sim::Vec3>& a, const std::vector<sim::Vec3>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, (a[i] - b[i]).norm());
  return worst;
}

RepeatedTime repeatToMinimum(double first, double minSeconds,
                             const std::function<double()>& rerun) {
  std::vector<double> times{first};
  for (double total = first; total < minSeconds; total += times.back()) times.push_back(rerun());
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  return {n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]), int(n)};
}

Run runAgainst(const sim::Model& model, sim::Method method, double dt, const Trajectory& ref,
               double minSeconds) {
  Run r = runOnce(model, method, dt, ref);
  // A blown-up run's time means nothing: it is not repeated.
  const RepeatedTime t = repeatToMinimum(r.wallSeconds, r.blewUp ? 0 : minSeconds, [&] {
    return runOnce(model, method, dt, ref).wallSeconds;
  });
  r.wallSeconds = t.median;
  r.repetitions = t.repetitions;
  return r;
}

std::optional<OrderFit> fittedOrder(const std::vector<Run>& runs, double size) {
  std::vector<const Run*> usable;
  for (const Run& r : runs)
    if (!r.blewUp && r.errorFinal > 1e-11 && r.errorFinal < 0.1 * size) usable.push_back(&r);
  std::sort(usable.begin(), usable.end(), [](const Run* a, const Run* b) { return a->dt < b->dt; });
  std::vector<double> lx, ly;
  for (const Run* r : usable) lx.push_back(std::log(r->dt)), ly.push_back(std::log(r->errorFinal));
  auto fitOver = [&](std::size_t a, std::size_t n) -> std::optional<OrderFit> {
    const auto fit = slope(&lx[a], &ly[a], n);
    if (!fit || !straight(lx, ly, a, a + n, *fit)) return std::nullopt;
    return OrderFit{*fit, usable[a]->dt, usable[a + n - 1]->dt, int(n)};
  };
  // From the smallest dt up (the asymptote is there), the first start with a straight window of
  // 3 runs at least, grown as far as it stays straight; else the two smallest dts.
  for (std::size_t a = 0; a + 3 <= lx.size(); ++a)
    for (std::size_t n = lx.size() - a; n >= 3; --n)
      if (auto fit = fitOver(a, n)) return fit;
  if (lx.size() >= 2) return fitOver(0, 2);
  return std::nullopt;
}

double maxAngularFrequency(const sim::Model& model) {
  sim::Model m = model;
  m.precision = sim::Precision::Double;
  sim::System<double> system(m);
  sim::State<double> s = system.initialState(m);
  sim::JacobianTriplets<double> jac;
  system.jacobians(s, 0, s.x(), s.v(), jac);
  const int N = int(s.dofs());
  if (jac.dfdx.empty() || N == 0) return 0;
  Eigen::SparseMatrix<double> K(N, N);
  K.setFromTriplets(jac.dfdx.begin(), jac.dfdx.end());
  // Symmetric scaling M^-1/2 (-K) M^-1/2 over the free degrees of freedom; power iteration.
  Eigen::VectorXd scale(N);
  for (int d = 0; d < N; ++d) {
    const std::size_t i = std::size_t(d) % s.count;
    scale[d] = system.isPinned(i) ? 0.0 : 1.0 / std::sqrt(s.mass[i]);
  }
  // Start from a fixed pseudo-random vector: a uniform one is orthogonal to every mode in which
  // particles move against each other (it is the rigid translation).
  Eigen::VectorXd v(N);
  for (int d = 0; d < N; ++d) v[d] = (0.5 + std::sin(12.9898 * (d + 1))) * scale[d];
  double lambda = 0;
  for (int it = 0; it < 500 && v.norm() > 0; ++it) {
    v.normalize();
    Eigen::VectorXd w = -(scale.asDiagonal() * (K * (scale.asDiagonal() * v)));
    lambda = v.dot(w);
    v = w;
  }
  return lambda > 0 ? std::sqrt(lambda) : 0;
}

bool blowsUp(const sim::Model& model, sim::Method method, double dt, std::int64_t steps) {
  sim::Model m = model;
  m.method = method;
  m.dt = dt;
  auto s = sim::Simulation::create(m);
  const double e0 = s->energy();
  sim::Vec3 centre = sim::Vec3::Zero();
  for (const auto& p : model.positions) centre += p / double(model.positions.size());
  const double escape = 100 * sceneSize(model);
  const std::int64_t window = std::max<std::int64_t>(1, steps / 10);
  double first = 0, last = 0;
  for (std::int64_t i = 1; i <= steps; ++i) {
    if (!s->advanceTo(i)) return true;
    const double e = s->energy();
    if (!std::isfinite(e)) return true;
    if (i <= window) first += std::abs(e) / double(window);
    if (i > steps - window) last += std::abs(e) / double(window);
    if (i % 64 == 0 || i == steps)
      for (std::size_t p = 0; p < s->particleCount(); ++p)
        if ((s->position(p) - centre).norm() > escape) return true;
  }
  // A total energy near zero (a chain released from rest at the height where potential energy
  // is zero) makes "10x the initial value" meaningless; such scenes rely on the escape test.
  if (std::abs(e0) < 1e-9 * std::max(1.0, first)) return false;
  return last > 10 * std::max(first, std::abs(e0));
}

std::optional<double> maxStableDt(const sim::Model& model, sim::Method method, double start,
                                  double ceiling, double relative, std::int64_t minSteps) {
  auto unstable = [&](double dt) {
    const std::int64_t steps =
        std::max<std::int64_t>(minSteps, sim::stepsToReach(model.duration, dt));
    return blowsUp(model, method, dt, steps);
  };
  double lo = start, hi = start;
  if (unstable(lo)) {
    // At most 10 halvings: below that the run would take > 1000x the steps (Euler and midpoint
    // grow at every dt; over a long duration their "limit" is tiny and not worth the time).
    while (unstable(lo) && lo > start / 1024) lo /= 2;
    hi = 2 * lo;
  } else {
    while (!unstable(hi)) {
      lo = hi;
      hi *= 2;
      if (hi > ceiling) return std::nullopt;
    }
  }
  while (hi - lo > relative * lo) {
    const double mid = 0.5 * (lo + hi);
    (unstable(mid) ? hi : lo) = mid;
  }
  return lo;
}

std::optional<double> theoreticalLimit(sim::Method method) {
  const double limit = sim::methodTraits(method).oscillatorLimit;
  // Euler and midpoint: unstable at any wh; implicit: stable at any.
  if (limit <= 0 || limit == sim::kUnconditionallyStable) return std::nullopt;
  return limit;
}

std::string theoryText(sim::Method method) {
  return std::string(sim::methodTraits(method).stabilityText);
}

double sceneSize(const sim::Model& model) {
  sim::Vec3 lo = model.positions[0], hi = model.positions[0];
  for (const auto& p : model.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return std::max(1.0, (hi - lo).norm());
}

}  // namespace flurry::study

namespace flurry::study {

Status chooseMethod(const sim::Model& model, Choice& out, const sim::StopToken& stop) {
  const double pilot = std::min(model.duration, 2.0);
  const double scale = model.duration / pilot;
  std::vector<double> times;
  for (int k = 1; k <= 4; ++k) times.push_back(pilot * k / 4);
  Trajectory reference;
  if (Status ok =
          referenceTrajectory(model, times, ReferenceStepper::DormandPrince5, 1e-12, reference);
      !ok)
    return ok;
  const double omega = maxAngularFrequency(model);
  bool found = false;
  int candidates = 0;
  for (sim::Method method : sim::kAllMethods) {
    auto limit = theoreticalLimit(method);
    // dt halving from a quarter of the pilot: the first that meets the tolerance is this method's
    // cheapest; stop at 2^14 steps per sample.
    for (int j = 0; j <= 14; ++j) {
      const double dt = pilot / 4 / std::pow(2.0, j);
      if (limit && omega > 0 && omega * dt > 0.9 * *limit) continue;
      if (stop && stop()) return Error{ErrorKind::Interrupted, "interrupted", {}};
      Run r = runAgainst(model, method, dt, reference);
      ++candidates;
      if (r.blewUp) continue;
      const double estimate = std::max(r.errorFinal, r.errorL2) * scale;
      if (estimate > model.tolerance) continue;
      const auto work = std::int64_t(double(r.work) * scale);
      if (!found || work < out.work) {
        out = Choice{method, dt, estimate, work, ""};
        found = true;
      }
      break;
    }
  }
  if (!found)
    return badInput(
        "method = \"auto\": no method reaches tolerance " + std::to_string(model.tolerance) +
        " m within 2^14 steps per pilot sample; loosen the tolerance or choose a method");
  char line[400];
  std::snprintf(line, sizeof line,
                "method auto: %s at dt = %.6g s, the least work (%lld force evaluations) of %d "
                "candidates whose error, %.3g m over %.3g s (pilot %.3g s against odeint dopri5, "
                "extrapolated), is within the tolerance %.3g m",
                std::string(sim::methodName(out.method)).c_str(), out.dt, (long long)out.work,
                candidates, out.estimatedError, model.duration, pilot, model.tolerance);
  out.reason = line;
  return {};
}

}  // namespace flurry::study
