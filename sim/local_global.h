// Implicit Euler for spring networks by the local/global method of Liu, Bargteil, O'Brien &
// Kavan, "Fast Simulation of Mass-Spring Systems" (SIGGRAPH Asia 2013). Backward Euler is the
// minimiser of
//   g(x) = 1/2 (x - y)^T M (x - y) + sum_s [h^2 k_s/2 (|e_s| - r_s)^2 + h c_s/2 (u_s.(e_s -
//   e_s^n))^2], e_s = x_a - x_b,  u_s = e_s/|e_s|,  y = x_n + h v_n + h^2 M^-1 f_other(x_n, v_n):
// the first spring term is the elastic energy, the second the dissipation of the spring's damper
// (its gradient is h^2 c_s u_s u_s^T (v_a - v_b) at v = (x - x_n)/h, so damping is implicit too).
// Each term is a minimum over an auxiliary vector: (|e| - r)^2 = min over |d| = r of |e - d|^2,
// and (u.q)^2 = min over p with p.u = 0 of |q - p|^2. Alternating a local step (the best d_s and
// p_s along the current directions) with a global step, the linear solve
//   (M + sum_s w_s A_s) x = M y + sum_s J_s b_s,  w_s = h^2 k_s + h c_s,
// never increases g for fixed directions. The matrix is a weighted graph Laplacian plus M, the
// same for x, y and z and for every step, so it is factored once (sparse LDL^T) and a step is a
// few back-substitutions with the three coordinates as one n x 3 right-hand side. Forces other
// than the springs (gravity, drag, wind) enter y explicitly. Pinned particles are eliminated.
//
// The iteration converges linearly, at a rate rho set by the motion across the springs (the
// local step drops their stiffness there): slowly where a sheet flaps (2 iterations leave
// scenes/cloth.toml 5.4 cm from the converged path after 1 s), fast where it hangs in its
// plane (1.9 um on the 64 x 64 bench sheet). Chebyshev acceleration (Wang 2015, "A
// Chebyshev Semi-Iterative Approach for Accelerating Projective and Position-based Dynamics")
// extrapolates x_{k+1} = omega_{k+1} (x^_{k+1} - x_{k-1}) + x_{k-1} with omega_1 = 1,
// omega_2 = 2 / (2 - rho^2), omega_{k+1} = 4 / (4 - rho^2 omega_k): the error shrinks like a
// Chebyshev polynomial, ~ 1 - sqrt(2 (1 - rho)) an iteration. Each step may stop early once the
// update |x^_{k+1} - x_k| = |A^-1 grad g(x_k)| (the plain step from x_k) falls below a tolerance.
//
// Damping was explicit (in y) before: that is unstable once h c / m passes ~0.3 (a 256 x 256
// sheet of the demo cloth tore itself to 100% strain), which the implicit form is not.
#pragma once

#include <Eigen/Sparse>
#include <memory>
#include <vector>

#include "sim/model.h"
#include "sim/multigrid.h"
#include "sim/newton_springs.h"

namespace flurry::sim {

// How a step iterates: a count (the cap, with a tolerance), plain or Chebyshev-accelerated.
struct LocalGlobalSettings {
  int iterations = 2;
  Model::Acceleration acceleration = Model::Acceleration::None;
  double rho = 0;        // Chebyshev's spectral radius; 0: estimateRho()
  int history = 5;       // L-BFGS's (s, y) pairs
  double tolerance = 0;  // m, on max |x^_{k+1} - x_k|; 0: always `iterations`
  Model::GlobalSolve globalSolve = Model::GlobalSolve::Direct;
  NewtonSettings newton;  // implicit_solver = "newton"
  // Contact inside the plain and Chebyshev iterations (sim/local_global_contact.cpp), for the
  // colliders contactInSolve() takes (sim/model.h); the others are left to the step's constraints.
  std::vector<ColliderSpec> colliders;
};
LocalGlobalSettings localGlobalSettings(const Model& model);

// The global step's matrix M + sum_s (h^2 k_s + h c_s) (e_a - e_b)(e_a - e_b)^T over the free
// particles (free[i]), in their order.
Eigen::SparseMatrix<double> localGlobalMatrix(const std::vector<Spring>& springs,
                                              const std::vector<double>& mass,
                                              const std::vector<bool>& free, double h);

class LocalGlobalSolver {
 public:
  // free[i]: particle i moves (not pinned). Factors M + sum w_s A_s for this step h.
  LocalGlobalSolver(const std::vector<Spring>& springs, const std::vector<double>& mass,
                    const std::vector<bool>& free, int dim, double h,
                    const LocalGlobalSettings& settings);
  ~LocalGlobalSolver();

  // x_{n+1} from x_n and y; planar double arrays of dim * n (x[k * n + i]). x holds the first
  // guess on entry: it only sets the directions of the first local step, and x_n + h v_n (the
  // motion without the explicit forces) gives better ones than y. Fixed particles stay there.
  void solve(const double* xn, const double* y, double* x);
  int iterations() const { return lastIterations_; }  // taken by the last solve
  double rho() const { return rho_; }                 // Chebyshev's, given or the matrix's bound

 private:
  void prepare(const double* xn, const double* y, const double* x);
  void solveIterations();
  void localStep();
  void backSubstitute(double* b) const;
  // b := A^-1 b (the factor), or one V-cycle for it from 0: a fixed linear operator.
  void applyInverse(double* b);
  // R := A^-1 R for the global step: the factor, or one V-cycle from the iterate X.
  void globalStep();
  double iterate(double omega, bool first);  // first: of the step
  double chebyshevWeight(int j, double omega) const;
  void chooseStepRho(double update, double previousUpdate);
  using Factor = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;
  // L's strictly lower entries (with their pattern the first time) and 1/D, from `factor`.
  void copyFactor(const Factor& factor);
  // Contact (sim/local_global_contact.cpp): keeps A and its factor when a collider is taken.
  void prepareContact(Eigen::SparseMatrix<double>& A, std::unique_ptr<Factor>& factor);
  void addContactTargets(bool first);
  bool contactTarget(std::size_t j, double* p) const;
  void refactor();
  double estimateRho();
  // L-BFGS (sim/local_global_lbfgs.cpp).
  void solveLbfgs();
  double energyAndGradient(const double* X, double* G) const;
  void lbfgsDirection(const double* G, double* d, int stored, int newest);
  bool lbfgsLineSearch(double& energy, double slope);

  // Springs as structure of arrays; ends are slots: free unknowns in the factor's (fill-reducing)
  // order, 0..m-1, then the fixed particles. Springs between two fixed particles are dropped.
  std::vector<int> a_, b_;
  std::vector<double> rest_, wk_, wc_;  // r, h^2 k, h c
  std::vector<double> en_;              // e_s^n = x_a^n - x_b^n, 3 per spring
  std::vector<int> slot_;               // particle -> slot
  std::vector<double> mass_;            // by slot (free ones)
  // L (unit lower, compressed columns) and 1/D of P (M + sum w A) P^T = L D L^T.
  std::vector<int> Lp_, Li_;
  std::vector<double> Lx_, invD_;
  std::vector<double> X_, R_, rhs0_;      // iterate, right-hand side, its constant part: 3 per slot
  std::vector<double> previous_;          // Chebyshev's x_{k-1}, 3 per free slot
  std::unique_ptr<Multigrid> multigrid_;  // globalSolve = Multigrid: in place of L and D
  std::vector<double> cycled_;            // its iterate, 3 per free slot
  // L-BFGS: y by slot (3 per free slot), the gradient, direction, trial iterate (3 per slot)
  // and its gradient, and the history's s and y pairs (3 per free slot each) with 1 / s.y.
  std::vector<double> y_, G_, d_, trial_, trialG_, s_, yk_, rhoK_;
  // Contact: the colliders it takes, the diagonal of A by free slot (the same for x, y and z),
  // x_n and A X (3 per free slot), which free slots are held this step and which the factor
  // holds, and the matrix to factor again when they differ.
  std::vector<PlaneCollider> planes_;
  std::vector<SphereCollider> spheres_;
  std::vector<double> diag_, xnSlots_, AX_;
  std::vector<unsigned char> held_, factoredHeld_;
  struct ContactMatrix {
    Eigen::SparseMatrix<double> A;   // M + sum w A_s over the free unknowns, as factored first
    std::unique_ptr<Factor> factor;  // the first factor: its ordering is the slots'
    std::vector<double*> diagonal;   // by free slot: its entry in A
  };
  std::unique_ptr<ContactMatrix> contact_;
  LocalGlobalSettings settings_;
  double rho_ = 0, stepRho_ = 0;  // rho_: given or the matrix's bound
  int dim_, lastIterations_ = 0;
  std::size_t n_, free_;
};

}  // namespace flurry::sim
