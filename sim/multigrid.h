// Smoothed-aggregation algebraic multigrid (Vanek, Mandel & Brezina 1996, "Algebraic multigrid
// by smoothed aggregation for second and fourth order elliptic problems") for the local/global
// matrix A = M + sum_s w_s A_s: a symmetric M-matrix, a weighted graph Laplacian plus the mass,
// the same for x, y and z. A direct factor of it fills as N log N on a sheet (nested dissection;
// 5.6x the entries for 4x the particles, measured), a V-cycle costs a fixed number of passes
// over A and the coarser operators, so linear in the particle count.
//
// Set-up, once: each level's unknowns are grouped into aggregates of strongly coupled neighbours;
// the tentative prolongation P0 is constant on each aggregate (a Laplacian's smoothest mode),
// smoothed by one damped Jacobi step on the filtered matrix (A with its weak couplings lumped
// onto the diagonal), P = (I - omega D_F^-1 A_F) P0, and the coarse operator is the Galerkin
// product P^T A P, until the coarsest level is small enough to factor. The cycle
// smooths by Gauss-Seidel, forward before the coarse correction and backward after, so that a
// cycle from x = 0 is a symmetric positive definite approximation of A^-1; it corrects each
// level twice from the next coarser one (a W-cycle), which keeps its rate whatever the depth.
#pragma once

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cstddef>
#include <vector>

namespace flurry::sim {

class Multigrid {
 public:
  explicit Multigrid(const Eigen::SparseMatrix<double>& A);

  // One W-cycle for A x = b with the three coordinates as rows of 3 (x[3 i + k]): x holds the
  // first guess on entry (the last iterate, say) and the improved one on return.
  void cycle(const double* b, double* x);
  int levels() const { return int(levels_.size()); }
  // Matrix entries one cycle reads: each level's operator three times (two sweeps and the
  // residual) and its transfers once, times the level's visits (doubling a level: W-cycle).
  std::size_t work() const;

 private:
  using Sparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  struct Level {
    Sparse A;
    Sparse P, R;  // to this level from the next coarser one, and R = P^T
    std::vector<double> invDiagonal;
    std::vector<double> b, x, r;  // rows of 3; level 0's b and x are the caller's
  };
  void addLevel(Sparse A);
  bool coarsen(Level& fine, Sparse& coarse) const;
  // Improves x at level l for A_l x = b: smooth, correct from the coarser level, smooth.
  void cycleAt(std::size_t l, const double* b, double* x);
  void smooth(const Level& level, const double* b, double* x, bool forward) const;

  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarsest_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> coarseRhs_;
};

}  // namespace flurry::sim
