#include "sim/local_global.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

namespace flurry::sim {

// Chebyshev restarts when the update grows past this factor of the smallest since its start.
constexpr double kRestartGrowth = 4;
// Plain iterations before the weights: two updates give the step's rate (chooseStepRho).
constexpr int kPlain = 2;

Eigen::SparseMatrix<double> localGlobalMatrix(const std::vector<Spring>& springs,
                                              const std::vector<double>& mass,
                                              const std::vector<bool>& free, double h) {
  std::vector<int> unknown(mass.size(), -1);
  int count = 0;
  for (std::size_t i = 0; i < mass.size(); ++i)
    if (free[i]) unknown[i] = count++;
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t i = 0; i < mass.size(); ++i)
    if (unknown[i] >= 0) t.emplace_back(unknown[i], unknown[i], mass[i]);
  for (const Spring& s : springs) {
    const int a = unknown[std::size_t(s.a)], b = unknown[std::size_t(s.b)];
    const double w = h * h * s.stiffness + h * s.damping;
    if (a >= 0) t.emplace_back(a, a, w);
    if (b >= 0) t.emplace_back(b, b, w);
    if (a >= 0 && b >= 0) {
      t.emplace_back(a, b, -w);
      t.emplace_back(b, a, -w);
    }
  }
  Eigen::SparseMatrix<double> A(count, count);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

LocalGlobalSolver::LocalGlobalSolver(const std::vector<Spring>& springs,
                                     const std::vector<double>& mass, const std::vector<bool>& free,
                                     int dim, double h, const LocalGlobalSettings& settings)
    : settings_(settings), dim_(dim), n_(mass.size()) {
  std::vector<int> unknown(n_, -1);  // particle -> free unknown in particle order
  free_ = 0;
  for (std::size_t i = 0; i < n_; ++i)
    if (free[i]) unknown[i] = int(free_++);
  Eigen::SparseMatrix<double> A = localGlobalMatrix(springs, mass, free, h);
  // AMD (Eigen's default) keeps the fill of L within ~2x of nested dissection on these grids.
  // Multigrid keeps the particles' order: its aggregates follow the mesh's neighbours either way.
  const bool direct = settings_.globalSolve == Model::GlobalSolve::Direct || free_ == 0;
  auto factor = direct ? std::make_unique<Factor>(A) : nullptr;

  // Slots: a free particle sits where the fill-reducing permutation puts it, so that the
  // iterate and the right-hand side are used by the factor in place; fixed particles follow.
  slot_.assign(n_, -1);
  mass_.assign(free_, 0.0);
  std::size_t fixed = free_;
  for (std::size_t i = 0; i < n_; ++i) {
    if (unknown[i] < 0) {
      slot_[i] = int(fixed++);
      continue;
    }
    slot_[i] = direct ? factor->permutationP().indices()[unknown[i]] : unknown[i];
    mass_[std::size_t(slot_[i])] = mass[i];
  }
  if (direct) {
    copyFactor(*factor);
  } else {
    multigrid_ = std::make_unique<Multigrid>(A);
    cycled_.assign(3 * free_, 0.0);
  }

  for (const Spring& s : springs) {
    const int a = slot_[std::size_t(s.a)], b = slot_[std::size_t(s.b)];
    if (a >= int(free_) && b >= int(free_)) continue;  // both fixed: no unknown involved
    a_.push_back(a);
    b_.push_back(b);
    rest_.push_back(s.rest);
    wk_.push_back(h * h * s.stiffness);
    wc_.push_back(h * s.damping);
  }
  en_.resize(3 * a_.size());
  X_.assign(3 * n_, 0.0);
  R_.assign(3 * n_, 0.0);
  rhs0_.assign(3 * free_, 0.0);
  if (settings_.acceleration == Model::Acceleration::LBFGS) {
    y_.assign(3 * free_, 0.0);
    G_ = d_ = trialG_ = y_;
    trial_.assign(3 * n_, 0.0);
    s_.assign(3 * free_ * std::size_t(settings_.history), 0.0);
    yk_ = s_;
    rhoK_.assign(std::size_t(settings_.history), 0.0);
  }
  if (settings_.acceleration == Model::Acceleration::Chebyshev) {
    previous_.assign(3 * free_, 0.0);
    rho_ = settings_.rho > 0 ? settings_.rho : estimateRho();
  }
  if (settings_.acceleration != Model::Acceleration::LBFGS) prepareContact(A, factor);
}

void LocalGlobalSolver::copyFactor(const Factor& factor) {
  const bool pattern = Lp_.empty();
  if (pattern) Lp_.assign(1, 0);
  const auto& L = factor.matrixL().nestedExpression();
  std::size_t p = 0;
  for (Eigen::Index j = 0; j < L.cols(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator e(L, j); e; ++e) {
      if (e.row() <= j) continue;
      if (pattern) {
        Li_.push_back(int(e.row()));
        Lx_.push_back(e.value());
      } else {
        Lx_[p] = e.value();
      }
      ++p;
    }
    if (pattern) Lp_.push_back(int(p));
  }
  assert(p == Lx_.size() && "a numeric refactor keeps the pattern");
  invD_.resize(free_);
  for (std::size_t j = 0; j < free_; ++j) invD_[j] = 1 / factor.vectorD()[Eigen::Index(j)];
}

LocalGlobalSettings localGlobalSettings(const Model& model) {
  return {model.localGlobalIterations,
          model.localGlobalAcceleration,
          model.localGlobalRho,
          model.localGlobalHistory,
          model.localGlobalTolerance,
          model.localGlobalSolve,
          {model.newtonIterations, model.newtonTolerance},
          model.colliders};
}

void LocalGlobalSolver::applyInverse(double* b) {
  if (!multigrid_) return backSubstitute(b);
  std::fill(cycled_.begin(), cycled_.end(), 0.0);
  multigrid_->cycle(b, cycled_.data());
  std::copy(cycled_.begin(), cycled_.end(), b);
}

void LocalGlobalSolver::globalStep() {
  if (!multigrid_) return backSubstitute(R_.data());
  std::copy(X_.begin(), X_.begin() + std::ptrdiff_t(cycled_.size()), cycled_.begin());
  multigrid_->cycle(R_.data(), cycled_.data());
  std::copy(cycled_.begin(), cycled_.end(), R_.begin());
}

// Chebyshev's rho from the matrix alone, so that it is the same whichever step factors it (a
// checkpoint restored into a fresh solver steps on bit for bit). Linearised about rest length,
// the local step is exact along a spring and drops its stiffness across it: for motion across
// every spring (a sheet flapping, which converges slowest) an iteration maps an error v to
// A^-1 (A - M) v = v - A^-1 M v. Its largest eigenvalue is 1 - min v^T M v / v^T A v, and the
// Rayleigh quotient of power iterates approaches it from below. It is only a cap (see
// chooseStepRho): a sheet moving in its own plane converges far faster than this bound (~13
// plain iterations a step to 1e-10 m on a 12 x 12 sheet), and weights for the bound overshoot.
// Measured on the 64 x 64 bench sheet with rho = this bound: 2 iterations a step blew up (3e16 m
// after 1 s), 5 and 10 ended 2 m from the converged path.
double LocalGlobalSolver::estimateRho() {
  constexpr int kPowerIterations = 30;  // rho to ~1e-3 below the measured rate on the sheets
  if (free_ == 0) return 0;
  std::vector<double> v(3 * free_, 0.0), w(3 * free_, 0.0);
  for (std::size_t j = 0; j < free_; ++j) v[3 * j] = 1;  // a pinned sheet's lowest mode: one sign
  for (int it = 0; it < kPowerIterations; ++it) {
    for (std::size_t j = 0; j < free_; ++j) w[3 * j] = mass_[j] * v[3 * j];
    applyInverse(w.data());
    double norm = 0;
    for (std::size_t j = 0; j < free_; ++j) norm = std::max(norm, std::abs(v[3 * j] -= w[3 * j]));
    if (norm == 0) return 0;
    for (std::size_t j = 0; j < free_; ++j) v[3 * j] /= norm;
  }
  double vMv = 0, vLv = 0;  // v^T M v and v^T (A - M) v
  for (std::size_t j = 0; j < free_; ++j) vMv += mass_[j] * v[3 * j] * v[3 * j];
  for (std::size_t s = 0; s < a_.size(); ++s) {
    const std::size_t a = std::size_t(a_[s]), b = std::size_t(b_[s]);
    const double d = (a < free_ ? v[3 * a] : 0.0) - (b < free_ ? v[3 * b] : 0.0);
    vLv += (wk_[s] + wc_[s]) * d * d;
  }
  return vLv / (vMv + vLv);
}

// Local step and the right-hand side together: for each spring, with e the current end-to-end
// vector, u = e/|e| and q = e - e^n, the best d = r u and p = q - (u.q) u give
//   b_s = h^2 k d + h c (e^n + p) = h c e + (h^2 k r - h c (u.q)) u,
// added to the rows of its ends (R = rhs0 + sum_s J_s b_s). A coincident pair has no direction:
// u = 0, which drops its elastic force and its damping, as the force code does.
void LocalGlobalSolver::localStep() {
  std::memcpy(R_.data(), rhs0_.data(), sizeof(double) * rhs0_.size());
  double* X = X_.data();
  double* R = R_.data();
  const double* en = en_.data();
  for (std::size_t s = 0, count = a_.size(); s < count; ++s) {
    const std::size_t a = 3 * std::size_t(a_[s]), b = 3 * std::size_t(b_[s]);
    const double e0 = X[a] - X[b], e1 = X[a + 1] - X[b + 1], e2 = X[a + 2] - X[b + 2];
    const double len2 = e0 * e0 + e1 * e1 + e2 * e2;
    const double inv = len2 > 0 ? 1 / std::sqrt(len2) : 0.0;
    const double u0 = e0 * inv, u1 = e1 * inv, u2 = e2 * inv;
    const double uq = u0 * (e0 - en[3 * s]) + u1 * (e1 - en[3 * s + 1]) + u2 * (e2 - en[3 * s + 2]);
    const double wc = wc_[s], along = wk_[s] * rest_[s] - wc * uq;
    const double b0 = wc * e0 + along * u0, b1 = wc * e1 + along * u1, b2 = wc * e2 + along * u2;
    R[a] += b0;
    R[a + 1] += b1;
    R[a + 2] += b2;
    R[b] -= b0;  // rows of fixed ends are scratch: the solve reads only the free ones
    R[b + 1] -= b1;
    R[b + 2] -= b2;
  }
}

// b := (L D L^T)^-1 b for the three coordinates at once (rows of 3): one pass over L each way
// instead of three, and no permutation (the slots are already in the factor's order).
void LocalGlobalSolver::backSubstitute(double* b) const {
  const int* Lp = Lp_.data();
  const int* Li = Li_.data();
  const double* Lx = Lx_.data();
  for (std::size_t j = 0; j < free_; ++j) {  // L z = b
    const double z0 = b[3 * j], z1 = b[3 * j + 1], z2 = b[3 * j + 2];
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) {
      double* r = b + 3 * std::size_t(Li[p]);
      r[0] -= Lx[p] * z0;
      r[1] -= Lx[p] * z1;
      r[2] -= Lx[p] * z2;
    }
  }
  for (std::size_t j = free_; j-- > 0;) {  // L^T x = D^-1 z
    double x0 = b[3 * j] * invD_[j], x1 = b[3 * j + 1] * invD_[j], x2 = b[3 * j + 2] * invD_[j];
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) {
      const double* r = b + 3 * std::size_t(Li[p]);
      x0 -= Lx[p] * r[0];
      x1 -= Lx[p] * r[1];
      x2 -= Lx[p] * r[2];
    }
    b[3 * j] = x0;
    b[3 * j + 1] = x1;
    b[3 * j + 2] = x2;
  }
}

// The iterate, the inertial part of the right-hand side and the e_s^n, in slots.
void LocalGlobalSolver::prepare(const double* xn, const double* y, const double* x) {
  // R holds x_n by slot until the first local step, for the e_s^n.
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t j = 3 * std::size_t(slot_[i]) + k;
      X_[j] = int(k) < dim_ ? x[k * n_ + i] : 0.0;
      R_[j] = int(k) < dim_ ? xn[k * n_ + i] : 0.0;
      if (slot_[i] < int(free_)) rhs0_[j] = int(k) < dim_ ? mass_[j / 3] * y[k * n_ + i] : 0.0;
      if (slot_[i] < int(free_) && !y_.empty()) y_[j] = int(k) < dim_ ? y[k * n_ + i] : 0.0;
    }
  for (std::size_t s = 0; s < a_.size(); ++s)
    for (std::size_t k = 0; k < 3; ++k)
      en_[3 * s + k] = R_[3 * std::size_t(a_[s]) + k] - R_[3 * std::size_t(b_[s]) + k];
  if (!xnSlots_.empty())
    std::copy(R_.begin(), R_.begin() + std::ptrdiff_t(3 * free_), xnSlots_.begin());
  // The constant part of the right-hand side: M y, and each spring's pull w x_fixed to a pin.
  for (std::size_t s = 0; s < a_.size(); ++s) {
    const std::size_t a = std::size_t(a_[s]), b = std::size_t(b_[s]);
    const double w = wk_[s] + wc_[s];
    for (std::size_t k = 0; k < 3; ++k) {
      if (a >= free_) rhs0_[3 * b + k] += w * X_[3 * a + k];
      if (b >= free_) rhs0_[3 * a + k] += w * X_[3 * b + k];
    }
  }
}

// One local/global iteration, x^ = A^-1 R(x_k), then with Chebyshev weight omega
//   x_{k+1} = omega (x^ - x_{k-1}) + x_{k-1}   (omega = 1: the plain iterate).
// Returns the plain update max |x^ - x_k| = max |A^-1 grad g(x_k)|: the local step at x_k gives
// the quadratic model whose gradient A x_k - R(x_k) is g's own there (the auxiliary d and p are
// optimal, so their variation drops out).
double LocalGlobalSolver::iterate(double omega, bool first) {
  localStep();
  if (contact_) addContactTargets(first);
  globalStep();
  double* X = X_.data();
  double* R = R_.data();
  double update = 0;
  const std::size_t rows = 3 * free_;
  if (previous_.empty()) {
    for (std::size_t j = 0; j < rows; ++j) update = std::max(update, std::abs(R[j] - X[j]));
  } else {
    double* P = previous_.data();
    for (std::size_t j = 0; j < rows; ++j) {
      update = std::max(update, std::abs(R[j] - X[j]));
      const double next = omega * (R[j] - P[j]) + P[j];
      P[j] = X[j];
      R[j] = next;
    }
  }
  std::copy(X_.begin() + std::ptrdiff_t(rows), X_.end(),
            R_.begin() + std::ptrdiff_t(rows));  // fixed rows back from scratch
  std::swap(X_, R_);
  return update;
}

// Wang 2015's weights after kPlain unaccelerated iterations: omega = 1, then 2 / (2 - rho^2),
// then omega <- 4 / (4 - rho^2 omega), which rises towards 2 / (1 + sqrt(1 - rho^2)).
double LocalGlobalSolver::chebyshevWeight(int j, double omega) const {
  const double rho2 = stepRho_ * stepRho_;
  if (j < kPlain) return 1;
  if (j == kPlain) return 2 / (2 - rho2);
  return 4 / (4 - rho2 * omega);
}

// rho for this step: the scene's, else the ratio of the last two plain updates, at most the
// matrix's bound. The matrix bound holds for motion across the springs (flapping); a sheet
// moving in its plane converges much faster, and weights for the bound would overshoot there. The
// early ratio underestimates the asymptotic one (the fast modes are still decaying): safe, if less
// accelerated. Where the slow modes dominate (a sheet thrown out of its plane) a scene does better
// to give rho.
void LocalGlobalSolver::chooseStepRho(double update, double previousUpdate) {
  if (settings_.rho > 0) {
    stepRho_ = settings_.rho;
    return;
  }
  stepRho_ = previousUpdate > 0 ? std::min(rho_, update / previousUpdate) : 0.0;
}

void LocalGlobalSolver::solve(const double* xn, const double* y, double* x) {
  prepare(xn, y, x);
  if (!y_.empty())
    solveLbfgs();
  else
    solveIterations();
  for (std::size_t i = 0; i < n_; ++i)
    for (int k = 0; k < dim_; ++k)
      x[std::size_t(k) * n_ + i] = X_[3 * std::size_t(slot_[i]) + std::size_t(k)];
}

// Plain or Chebyshev-accelerated iterations until the update is at most the tolerance.
void LocalGlobalSolver::solveIterations() {
  const bool chebyshev = !previous_.empty();
  double omega = 1, smallest = std::numeric_limits<double>::infinity(), previousUpdate = 0;
  int start = 0;  // the iteration Chebyshev's weights count from
  lastIterations_ = 0;
  for (int k = 0; k < settings_.iterations; ++k) {
    omega = chebyshev ? chebyshevWeight(k - start, omega) : 1;
    const double update = iterate(omega, k == 0);
    lastIterations_ = k + 1;
    if (update <= settings_.tolerance) break;
    if (chebyshev && k - start == kPlain - 1) chooseStepRho(update, previousUpdate);
    // A rho above the rate of the modes still moving over-relaxes them (and the local step is
    // nonlinear): growth of the update is the sign; the weights start again from 1 (plain).
    if (chebyshev && update > kRestartGrowth * smallest) {
      start = k + 1;
      smallest = std::numeric_limits<double>::infinity();
    }
    smallest = std::min(smallest, update);
    previousUpdate = update;
  }
}

}  // namespace flurry::sim
