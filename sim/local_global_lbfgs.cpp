// L-BFGS for the local/global step's minimisation (Liu, Bouaziz & Kavan, "Quasi-Newton Methods
// for Real-Time Simulation of Hyperelastic Materials", 2017): the local/global matrix A, already
// factored, is the first Hessian H_0 = A^-1 of the two-loop recursion, so the first iteration is
// the plain local/global step and later ones add the curvature that A misses (a sheet bending
// out of its plane is far softer than A's springs, which is why plain iterations crawl there).
// The gradient is G(x) = M (x - y) + sum_s J_s^T [h^2 k (|e| - r) + h c u.(e - e^n)] u (the same
// A x - R(x) that local/global's update measures); the line search is Armijo's on
//   E(x) = 1/2 |x - y|_M^2 + sum_s [h^2 k/2 (|e| - r)^2 + h c/2 (u.(e - e^n))^2],
// whose gradient is G but for the damper's du/dx terms (relative size h c |e - e^n| / (h^2 k
// |e|), far below 1e-3 on the demo sheets).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "sim/local_global.h"

namespace flurry::sim {

namespace {

constexpr double kArmijo = 1e-4;  // sufficient decrease
constexpr int kHalvings = 20;     // then the iteration stops where it is
// A pair whose s.y is not this far above zero is not stored: the energy is not convex along s
// (a buckling sheet), and the pair would make H indefinite.
constexpr double kCurvature = 1e-12;

double dot(const double* a, const double* b, std::size_t n) {
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

}  // namespace

double LocalGlobalSolver::energyAndGradient(const double* X, double* G) const {
  double energy = 0;
  for (std::size_t j = 0; j < 3 * free_; ++j) {
    const double d = X[j] - y_[j];
    G[j] = mass_[j / 3] * d;
    energy += 0.5 * mass_[j / 3] * d * d;
  }
  const double* en = en_.data();
  for (std::size_t s = 0, count = a_.size(); s < count; ++s) {
    const std::size_t a = 3 * std::size_t(a_[s]), b = 3 * std::size_t(b_[s]);
    const double e0 = X[a] - X[b], e1 = X[a + 1] - X[b + 1], e2 = X[a + 2] - X[b + 2];
    const double len = std::sqrt(e0 * e0 + e1 * e1 + e2 * e2);
    if (len == 0) continue;  // no direction: no force, as the force code does
    const double uq =
        (e0 * (e0 - en[3 * s]) + e1 * (e1 - en[3 * s + 1]) + e2 * (e2 - en[3 * s + 2])) / len;
    const double stretch = len - rest_[s];
    energy += 0.5 * (wk_[s] * stretch * stretch + wc_[s] * uq * uq);
    const double along = (wk_[s] * stretch + wc_[s] * uq) / len;
    if (a < 3 * free_) G[a] += along * e0, G[a + 1] += along * e1, G[a + 2] += along * e2;
    if (b < 3 * free_) G[b] -= along * e0, G[b + 1] -= along * e1, G[b + 2] -= along * e2;
  }
  return energy;
}

// d = -H G by the two-loop recursion over the `stored` newest pairs (ring buffer, `newest` the
// last written), H_0 = A^-1.
void LocalGlobalSolver::lbfgsDirection(const double* G, double* d, int stored, int newest) {
  const std::size_t rows = 3 * free_, m = std::size_t(settings_.history);
  double alpha[64];
  std::memcpy(d, G, sizeof(double) * rows);
  for (int i = 0; i < stored; ++i) {
    const std::size_t k = (std::size_t(newest) + m - std::size_t(i)) % m;
    alpha[i] = rhoK_[k] * dot(&s_[k * rows], d, rows);
    for (std::size_t j = 0; j < rows; ++j) d[j] -= alpha[i] * yk_[k * rows + j];
  }
  applyInverse(d);
  for (int i = stored - 1; i >= 0; --i) {
    const std::size_t k = (std::size_t(newest) + m - std::size_t(i)) % m;
    const double beta = rhoK_[k] * dot(&yk_[k * rows], d, rows);
    for (std::size_t j = 0; j < rows; ++j) d[j] += (alpha[i] - beta) * s_[k * rows + j];
  }
  for (std::size_t j = 0; j < rows; ++j) d[j] = -d[j];
}

// trial = X + alpha d for the largest alpha = 2^-j with Armijo's decrease of E; puts its energy
// in `energy`, its gradient in trialG_ and alpha in d_'s scale (d_ *= alpha). False when no
// halving decreases E and the whole step does not decrease |G|: at rounding, or d is no
// descent direction.
bool LocalGlobalSolver::lbfgsLineSearch(double& energy, double slope) {
  const std::size_t rows = 3 * free_;
  double alpha = 1, trialEnergy = 0;
  for (int j = 0; j <= kHalvings; ++j) {
    for (std::size_t i = 0; i < rows; ++i) trial_[i] = X_[i] + alpha * d_[i];
    trialEnergy = energyAndGradient(trial_.data(), trialG_.data());
    if (trialEnergy <= energy + kArmijo * alpha * slope) break;
    if (j < kHalvings) {
      alpha /= 2;
      continue;
    }
    // E's gradient is G only but for the damper's du/dx terms: within their reach of the root
    // E stops decreasing along -H G. There the whole step is taken if it shrinks |G|.
    for (std::size_t i = 0; i < rows; ++i) trial_[i] = X_[i] + d_[i];
    trialEnergy = energyAndGradient(trial_.data(), trialG_.data());
    if (dot(trialG_.data(), trialG_.data(), rows) >= dot(G_.data(), G_.data(), rows)) return false;
    alpha = 1;
  }
  for (std::size_t i = 0; i < rows; ++i) d_[i] *= alpha;
  energy = trialEnergy;
  return true;
}

// Each iteration: the direction, a line search along it, the pair (s, y) = (x_{k+1} - x_k,
// G_{k+1} - G_k) into the history. The update measured against the tolerance is max |x_{k+1} -
// x_k|; with an empty history it is local/global's own update.
void LocalGlobalSolver::solveLbfgs() {
  const std::size_t rows = 3 * free_, m = std::size_t(settings_.history);
  std::copy(X_.begin(), X_.end(), trial_.begin());  // the fixed rows, once
  double energy = energyAndGradient(X_.data(), G_.data());
  int stored = 0, newest = -1;
  lastIterations_ = 0;
  for (int k = 0; k < settings_.iterations; ++k) {
    lbfgsDirection(G_.data(), d_.data(), stored, newest);
    double slope = dot(G_.data(), d_.data(), rows);
    if (slope >= 0 && stored > 0) {  // not a descent direction: start again from A^-1
      stored = 0;
      lbfgsDirection(G_.data(), d_.data(), 0, newest);
      slope = dot(G_.data(), d_.data(), rows);
    }
    // The quasi-Newton step's length, before the line search shortens it: the distance to the
    // minimum H predicts (a shortened step says nothing of convergence).
    double update = 0, sy = 0;
    for (std::size_t j = 0; j < rows; ++j) update = std::max(update, std::abs(d_[j]));
    lastIterations_ = k + 1;
    if (!lbfgsLineSearch(energy, slope)) {
      // Near the root E and G disagree (see lbfgsLineSearch): the plain local/global step, whole
      // (the iteration that converges to G's root on its own), and the history dropped.
      stored = 0;
      lbfgsDirection(G_.data(), d_.data(), 0, newest);
      for (std::size_t j = 0; j < rows; ++j) trial_[j] = X_[j] + d_[j];
      energy = energyAndGradient(trial_.data(), trialG_.data());
    }
    const std::size_t slot = (std::size_t(newest + 1)) % m;
    for (std::size_t j = 0; j < rows; ++j) {
      s_[slot * rows + j] = d_[j];
      yk_[slot * rows + j] = trialG_[j] - G_[j];
      sy += d_[j] * yk_[slot * rows + j];
    }
    if (sy > kCurvature * std::sqrt(dot(&s_[slot * rows], &s_[slot * rows], rows) *
                                    dot(&yk_[slot * rows], &yk_[slot * rows], rows))) {
      rhoK_[slot] = 1 / sy;
      newest = int(slot);
      stored = std::min(stored + 1, int(m));
    } else if (stored == int(m)) {
      --stored;  // the rejected pair overwrote the oldest one
    }
    std::swap(X_, trial_);  // both hold the fixed rows
    std::swap(G_, trialG_);
    if (update <= settings_.tolerance) break;
  }
}

}  // namespace flurry::sim
