// Implicit Euler for spring networks solved to convergence by Newton's method: the reference
// that local/global's iterations are measured against (`flurry bench cloth`), and a solver for
// scenes that need the exact step. The step is the root of
//   G(x) = M (x - y) + sum_s J_s^T [h^2 k_s (|e_s| - r_s) + h c_s u_s.(e_s - e_s^n)] u_s
// (e_s = x_a - x_b, u_s = e_s / |e_s|, y the inertial target with the other forces, as in
// sim/local_global.h: G is local/global's A x - R(x)). Each iteration solves K dx = -G with K
// the exact derivative of G (the springs' elastic Hessians and the dampers' unsymmetric
// derivative, by sparse LU; its pattern is analysed once), then backtracks along dx until |G|
// decreases. Rejected: K with the compressed springs' transverse terms clamped (Teran et al.
// 2005's projection, for a symmetric positive definite K): on scenes/cloth.toml a compressed
// bend spring's dropped term is ~10x a particle's mass, and the iteration crawled (|G| halved
// an iteration, 20 a step against 8). Also rejected: a line search on the step's energy, whose
// gradient misses the dampers' du/dx terms: it stalled 1e-5 m from the root on the same scene.
#pragma once

#include <Eigen/SparseLU>
#include <vector>

#include "sim/model.h"

namespace flurry::sim {

struct NewtonSettings {
  int iterations = 50;      // the cap a step
  double tolerance = 1e-9;  // m, on max |dx| of the last Newton step
};

class NewtonSpringSolver {
 public:
  NewtonSpringSolver(const std::vector<Spring>& springs, const std::vector<double>& mass,
                     const std::vector<bool>& free, int dim, double h,
                     const NewtonSettings& settings);

  // As LocalGlobalSolver::solve: x_{n+1} from x_n and y, planar arrays of dim * n; x holds the
  // first guess on entry. Fixed particles stay where x puts them.
  void solve(const double* xn, const double* y, double* x);
  int iterations() const { return lastIterations_; }
  double lastStep() const { return lastStep_; }  // m, max |dx| of the last iteration
  int factorizations() const { return factorizations_; }

 private:
  void prepare(const double* xn, const double* y, const double* x);
  double residual(const std::vector<double>& X, std::vector<double>& G) const;
  const double* endOf(const std::vector<double>& X, int u) const;
  void assemble(const std::vector<double>& X);
  bool lineSearch(double& norm2);

  std::vector<int> a_, b_;                          // ends: free unknown index, or -1 - fixed index
  std::vector<std::size_t> particleA_, particleB_;  // the ends' particles, for e_s^n
  std::vector<double> rest_, wk_, wc_;              // r, h^2 k, h c
  std::vector<double> en_;                          // e_s^n, 3 per spring
  std::vector<double> mass_;                        // by free unknown
  std::vector<int> unknown_;                        // particle -> free unknown or -1 - fixed index
  std::vector<double> X_, Y_, fixed_;  // iterate and target (3 per unknown), fixed positions
  std::vector<double> G_, trial_, trialG_, dx_;
  std::vector<int> valueOf_;     // per spring, 4 blocks of 9: slots in K's value array (-1: none)
  std::vector<int> diagonalOf_;  // per unknown, 9 slots of its diagonal block
  Eigen::SparseMatrix<double> K_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> factor_;
  NewtonSettings settings_;
  int dim_, lastIterations_ = 0, factorizations_ = 0;
  double lastStep_ = 0;
  std::size_t n_, free_ = 0;
};

}  // namespace flurry::sim
