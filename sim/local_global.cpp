#include "sim/local_global.h"

#include <cmath>

namespace flurry::sim {

LocalGlobalSolver::LocalGlobalSolver(const std::vector<Spring>& springs,
                                     const std::vector<double>& mass, const std::vector<bool>& free,
                                     int dim, double h, int iterations)
    : springs_(springs),
      mass_(mass),
      dim_(dim),
      iterations_(iterations),
      n_(mass.size()),
      h2_(h * h) {
  index_.assign(n_, -1);
  unknowns_ = 0;
  for (std::size_t i = 0; i < n_; ++i)
    if (free[i]) index_[i] = int(unknowns_++);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t i = 0; i < n_; ++i)
    if (index_[i] >= 0) t.emplace_back(index_[i], index_[i], mass_[i]);
  for (const Spring& s : springs_) {  // h^2 k (e_a - e_b)(e_a - e_b)^T over the free unknowns
    const int a = index_[std::size_t(s.a)], b = index_[std::size_t(s.b)];
    const double w = h2_ * s.stiffness;
    if (a >= 0) t.emplace_back(a, a, w);
    if (b >= 0) t.emplace_back(b, b, w);
    if (a >= 0 && b >= 0) {
      t.emplace_back(a, b, -w);
      t.emplace_back(b, a, -w);
    }
  }
  const auto size = static_cast<Eigen::Index>(unknowns_);
  Eigen::SparseMatrix<double> A(size, size);
  A.setFromTriplets(t.begin(), t.end());
  factor_.compute(A);
}

void LocalGlobalSolver::solve(const std::vector<double>& y, std::vector<double>& x) const {
  x = y;  // the inertial target is the first guess
  const Eigen::Index m = Eigen::Index(unknowns_);
  Eigen::MatrixXd rhs(m, dim_), solution(m, dim_);
  std::vector<double> d(springs_.size() * 3);
  for (int it = 0; it < iterations_; ++it) {
    // Local: each spring's best rest-length vector along its current direction.
    for (std::size_t s = 0; s < springs_.size(); ++s) {
      const Spring& sp = springs_[s];
      double len2 = 0, dx[3] = {0, 0, 0};
      for (int k = 0; k < dim_; ++k) {
        dx[k] = x[k * n_ + std::size_t(sp.a)] - x[k * n_ + std::size_t(sp.b)];
        len2 += dx[k] * dx[k];
      }
      const double scale = len2 > 0 ? sp.rest / std::sqrt(len2) : 0.0;
      for (int k = 0; k < 3; ++k) d[3 * s + std::size_t(k)] = dx[k] * scale;
    }
    // Global: (M + h^2 L) x = M y + h^2 J d, fixed particles moved to the right-hand side.
    for (std::size_t i = 0; i < n_; ++i)
      if (index_[i] >= 0)
        for (int k = 0; k < dim_; ++k) rhs(index_[i], k) = mass_[i] * y[k * n_ + i];
    for (std::size_t s = 0; s < springs_.size(); ++s) {
      const Spring& sp = springs_[s];
      const int a = index_[std::size_t(sp.a)], b = index_[std::size_t(sp.b)];
      const double w = h2_ * sp.stiffness;
      for (int k = 0; k < dim_; ++k) {
        const double dk = d[3 * s + std::size_t(k)];
        if (a >= 0) rhs(a, k) += w * (dk + (b < 0 ? x[k * n_ + std::size_t(sp.b)] : 0.0));
        if (b >= 0) rhs(b, k) += w * (-dk + (a < 0 ? x[k * n_ + std::size_t(sp.a)] : 0.0));
      }
    }
    solution = factor_.solve(rhs);
    for (std::size_t i = 0; i < n_; ++i)
      if (index_[i] >= 0)
        for (int k = 0; k < dim_; ++k) x[k * n_ + i] = solution(index_[i], k);
  }
}

}  // namespace flurry::sim
