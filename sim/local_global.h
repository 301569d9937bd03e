// Implicit Euler for spring networks by the local/global method of Liu, Bargteil, O'Brien &
// Kavan, "Fast Simulation of Mass-Spring Systems" (SIGGRAPH Asia 2013). Backward Euler is the
// minimiser of
//   g(x) = 1/2 (x - y)^T M (x - y) + h^2 sum_s k_s/2 (|x_a - x_b| - r_s)^2,
//   y = x_n + h v_n + h^2 M^-1 f_other(x_n, v_n),
// and each spring's energy equals min over |d_s| = r_s of k_s/2 |x_a - x_b - d_s|^2. Alternating
// a local step (d_s = r_s (x_a - x_b)/|x_a - x_b|, the best direction) with a global step, the
// linear solve (M + h^2 L) x = M y + h^2 J d with L the spring Laplacian, never increases g.
// The matrix does not change, so it is factored once (sparse LDL^T); a step is a few cheap
// iterations of back-substitution. Forces other than the springs' elastic part (gravity, drag,
// spring damping, wind) enter y explicitly. Pinned particles are eliminated from the solve.
#pragma once

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <vector>

#include "sim/model.h"

namespace flurry::sim {

class LocalGlobalSolver {
 public:
  // free[i]: particle i moves (not pinned). Factors M + h^2 L for this dt.
  LocalGlobalSolver(const std::vector<Spring>& springs, const std::vector<double>& mass,
                    const std::vector<bool>& free, int dim, double h, int iterations);

  // x (in: x_n, out: x_{n+1}) given y, planar double arrays of dim * n.
  void solve(const std::vector<double>& y, std::vector<double>& x) const;
  int iterations() const { return iterations_; }

 private:
  std::vector<Spring> springs_;
  std::vector<double> mass_;
  std::vector<int> index_;  // particle -> free unknown, -1 when fixed
  int dim_, iterations_;
  std::size_t n_, unknowns_;
  double h2_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor_;
};

}  // namespace flurry::sim
