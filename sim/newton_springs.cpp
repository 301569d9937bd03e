#include "sim/newton_springs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace flurry::sim {

namespace {

// Armijo's sufficient decrease of |G| and the halvings before a step is taken as it is.
constexpr double kSufficientDecrease = 1e-4;
constexpr int kHalvings = 20;

// The slot of (row, col) in a compressed-column matrix's values; the pattern holds it.
int valueSlot(const Eigen::SparseMatrix<double>& K, int row, int col) {
  const int* begin = K.innerIndexPtr() + K.outerIndexPtr()[col];
  const int* end = K.innerIndexPtr() + K.outerIndexPtr()[col + 1];
  return int(std::lower_bound(begin, end, row) - K.innerIndexPtr());
}

}  // namespace

NewtonSpringSolver::NewtonSpringSolver(const std::vector<Spring>& springs,
                                       const std::vector<double>& mass,
                                       const std::vector<bool>& free, int dim, double h,
                                       const NewtonSettings& settings)
    : settings_(settings), dim_(dim), n_(mass.size()) {
  unknown_.assign(n_, 0);
  int fixedCount = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    unknown_[i] = free[i] ? int(free_++) : -1 - fixedCount++;
    if (free[i]) mass_.push_back(mass[i]);
  }
  for (const Spring& s : springs) {
    const int a = unknown_[std::size_t(s.a)], b = unknown_[std::size_t(s.b)];
    if (a < 0 && b < 0) continue;  // between two fixed particles: no unknown involved
    a_.push_back(a);
    b_.push_back(b);
    particleA_.push_back(std::size_t(s.a));
    particleB_.push_back(std::size_t(s.b));
    rest_.push_back(s.rest);
    wk_.push_back(h * h * s.stiffness);
    wc_.push_back(h * s.damping);
  }
  // The pattern: every unknown's diagonal block and the blocks between a spring's free ends.
  std::vector<Eigen::Triplet<double>> t;
  auto block = [&](int p, int q) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) t.emplace_back(3 * p + r, 3 * q + c, 1.0);
  };
  for (std::size_t j = 0; j < free_; ++j) block(int(j), int(j));
  for (std::size_t s = 0; s < a_.size(); ++s)
    if (a_[s] >= 0 && b_[s] >= 0) block(a_[s], b_[s]), block(b_[s], a_[s]);
  const auto m = Eigen::Index(3 * free_);
  K_.resize(m, m);
  K_.setFromTriplets(t.begin(), t.end());
  K_.makeCompressed();
  factor_.analyzePattern(K_);

  auto slots = [&](int p, int q, int* out) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out[3 * r + c] = p >= 0 && q >= 0 ? valueSlot(K_, 3 * p + r, 3 * q + c) : -1;
  };
  diagonalOf_.resize(9 * free_);
  for (std::size_t j = 0; j < free_; ++j) slots(int(j), int(j), &diagonalOf_[9 * j]);
  valueOf_.resize(36 * a_.size());
  for (std::size_t s = 0; s < a_.size(); ++s) {
    int* v = &valueOf_[36 * s];
    slots(a_[s], a_[s], v);
    slots(b_[s], b_[s], v + 9);
    slots(a_[s], b_[s], v + 18);
    slots(b_[s], a_[s], v + 27);
  }
  en_.resize(3 * a_.size());
  fixed_.assign(3 * std::size_t(fixedCount), 0.0);
  X_.assign(3 * free_, 0.0);
  Y_ = G_ = trial_ = trialG_ = dx_ = X_;
}

// The iterate and the target by unknown, the fixed positions and the e_s^n.
void NewtonSpringSolver::prepare(const double* xn, const double* y, const double* x) {
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t k = 0; k < 3 && int(k) < dim_; ++k) {
      const int u = unknown_[i];
      if (u >= 0) {
        X_[3 * std::size_t(u) + k] = x[k * n_ + i];
        Y_[3 * std::size_t(u) + k] = y[k * n_ + i];
      } else {
        fixed_[3 * std::size_t(-1 - u) + k] = x[k * n_ + i];
      }
    }
  for (std::size_t s = 0; s < a_.size(); ++s)
    for (std::size_t k = 0; k < 3 && int(k) < dim_; ++k)
      en_[3 * s + k] = xn[k * n_ + particleA_[s]] - xn[k * n_ + particleB_[s]];
}

// An end's position: a free unknown's in X, else the fixed particle's.
const double* NewtonSpringSolver::endOf(const std::vector<double>& X, int u) const {
  return u >= 0 ? &X[3 * std::size_t(u)] : &fixed_[3 * std::size_t(-1 - u)];
}

// G(X) (see the header) and |G|^2.
double NewtonSpringSolver::residual(const std::vector<double>& X, std::vector<double>& G) const {
  for (std::size_t j = 0; j < 3 * free_; ++j) G[j] = mass_[j / 3] * (X[j] - Y_[j]);
  for (std::size_t s = 0; s < a_.size(); ++s) {
    const int a = a_[s], b = b_[s];
    const double *pa = endOf(X, a), *pb = endOf(X, b);
    double e[3], len2 = 0;
    for (int k = 0; k < 3; ++k) e[k] = pa[k] - pb[k], len2 += e[k] * e[k];
    if (len2 == 0) continue;  // no direction: no force, as the force code does
    const double len = std::sqrt(len2);
    double uq = 0;
    for (int k = 0; k < 3; ++k) uq += e[k] / len * (e[k] - en_[3 * s + std::size_t(k)]);
    const double along = (wk_[s] * (len - rest_[s]) + wc_[s] * uq) / len;
    for (int k = 0; k < 3; ++k) {
      if (a >= 0) G[3 * std::size_t(a) + std::size_t(k)] += along * e[k];
      if (b >= 0) G[3 * std::size_t(b) + std::size_t(k)] -= along * e[k];
    }
  }
  double norm2 = 0;
  for (double g : G) norm2 += g * g;
  return norm2;
}

// K = dG/dx = M + sum_s J_s^T H_s J_s, with for each spring (l = |e|, P = I - u u^T)
//   H = h^2 k (u u^T + (1 - r/l) P) + h c (u u^T + u (P q)^T / l + (u.q) P / l):
// the elastic term's Hessian and the damper's exact derivative (unsymmetric: u.q varies with
// the direction), so that the iteration converges quadratically near the root.
void NewtonSpringSolver::assemble(const std::vector<double>& X) {
  double* values = K_.valuePtr();
  std::fill(values, values + K_.nonZeros(), 0.0);
  for (std::size_t j = 0; j < free_; ++j)
    for (int k = 0; k < 3; ++k) values[diagonalOf_[9 * j + std::size_t(4 * k)]] = mass_[j];
  for (std::size_t s = 0; s < a_.size(); ++s) {
    const int a = a_[s], b = b_[s];
    const double *pa = endOf(X, a), *pb = endOf(X, b);
    double u[3], q[3], len2 = 0;
    for (int k = 0; k < 3; ++k) u[k] = pa[k] - pb[k], len2 += u[k] * u[k];
    if (len2 == 0) continue;  // no direction: no force, no derivative (as residual())
    const double len = std::sqrt(len2);
    double uq = 0;
    for (int k = 0; k < 3; ++k) {
      q[k] = u[k] - en_[3 * s + std::size_t(k)];
      u[k] /= len;
      uq += u[k] * q[k];
    }
    double pq[3];  // P q / l
    for (int k = 0; k < 3; ++k) pq[k] = (q[k] - uq * u[k]) / len;
    const double across = wk_[s] * (1 - rest_[s] / len) + wc_[s] * uq / len;
    const int* slot = &valueOf_[36 * s];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const double hrc = (wk_[s] + wc_[s]) * u[r] * u[c] - across * u[r] * u[c] +
                           (r == c ? across : 0.0) + wc_[s] * u[r] * pq[c];
        const int i = 3 * r + c;
        if (a >= 0) values[diagonalOf_[9 * std::size_t(a) + std::size_t(i)]] += hrc;
        if (b >= 0) values[diagonalOf_[9 * std::size_t(b) + std::size_t(i)]] += hrc;
        if (slot[18 + i] >= 0) values[slot[18 + i]] -= hrc, values[slot[27 + i]] -= hrc;
      }
  }
}

// X + alpha dx for the largest alpha = 2^-j that decreases |G|^2 by Armijo's rule (dx, the
// Newton step, descends |G|^2 at the rate -2 |G|^2). Leaves the new iterate in X_, G_ and its
// |G|^2 in `norm2`; false, and X_ as it was, when no halving decreases it (rounding).
bool NewtonSpringSolver::lineSearch(double& norm2) {
  double alpha = 1, trialNorm2 = 0;
  for (int j = 0;; ++j) {
    for (std::size_t i = 0; i < X_.size(); ++i) trial_[i] = X_[i] + alpha * dx_[i];
    trialNorm2 = residual(trial_, trialG_);
    if (trialNorm2 <= (1 - 2 * kSufficientDecrease * alpha) * norm2) break;
    if (j == kHalvings) return false;
    alpha /= 2;
  }
  std::swap(X_, trial_);
  std::swap(G_, trialG_);
  norm2 = trialNorm2;
  lastStep_ = 0;
  for (double d : dx_) lastStep_ = std::max(lastStep_, std::abs(alpha * d));
  return true;
}

void NewtonSpringSolver::solve(const double* xn, const double* y, double* x) {
  prepare(xn, y, x);
  double norm2 = residual(X_, G_);
  lastIterations_ = 0;
  lastStep_ = 0;
  Eigen::Map<Eigen::VectorXd> dx(dx_.data(), Eigen::Index(dx_.size()));
  for (int k = 0; k < settings_.iterations && norm2 > 0; ++k) {
    assemble(X_);
    factor_.factorize(K_);
    ++factorizations_;
    if (factor_.info() != Eigen::Success) break;  // singular: keep the last iterate
    dx = -factor_.solve(Eigen::Map<const Eigen::VectorXd>(G_.data(), Eigen::Index(G_.size())));
    lastIterations_ = k + 1;
    if (!lineSearch(norm2)) break;
    if (lastStep_ <= settings_.tolerance) break;
  }
  for (std::size_t i = 0; i < n_; ++i)
    if (unknown_[i] >= 0)
      for (int k = 0; k < dim_; ++k)
        x[std::size_t(k) * n_ + i] = X_[3 * std::size_t(unknown_[i]) + std::size_t(k)];
}

}  // namespace flurry::sim
