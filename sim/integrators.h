// The integration methods. All evaluate the same System; the generic ones (Euler, midpoint,
// RK4) see only the lecture's state/derivative interface, X' = F(t, X) with X = [x; v] and
// F = [v; f/m]. Symplectic Euler and velocity Verlet split x and v; implicit Euler linearises the
// forces once per step (Baraff & Witkin 1998). Orders and stability limits: docs/methods.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <memory>

#include "sim/local_global.h"
#include "sim/method.h"
#include "sim/system.h"

namespace flurry::sim {

// Holds no state: scratch vectors and, for local/global, a factorisation derived from the
// model's masses on the first step, so a checkpoint restored into a fresh Integrator steps on
// bit for bit.
template <typename Real>
class Integrator {
 public:
  Integrator(const System<Real>& system, Method method,
             Model::ImplicitSolver solver = Model::ImplicitSolver::ConjugateGradient,
             const LocalGlobalSettings& localGlobal = {});
  Method method() const { return method_; }

  // Advances s.phase from time t by h. Constraints are the caller's next stage.
  void advance(State<Real>& s, double t, Real h);

  // The phase-sized scratch vectors held: what the memory estimate counts for the method
  // (MethodTraits::scratchVectors, sim/method.h).
  int scratchVectors() const {
    int n = 0;
    for (const Vector* k : {&k1_, &k2_, &k3_, &k4_, &tmp_}) n += k->size() > 0 ? 1 : 0;
    return n;
  }

  // Conjugate-gradient iterations of the last implicit step (0 for the other methods).
  int lastSolverIterations() const { return cgIterations_; }

 private:
  using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
  using Map = Eigen::Map<Vector>;

  void derivative(const State<Real>& s, double t, const Real* X, Real* dX) const;
  void euler(State<Real>& s, double t, Real h);
  void symplecticEuler(State<Real>& s, double t, Real h);
  void midpoint(State<Real>& s, double t, Real h);
  void rk4(State<Real>& s, double t, Real h);
  void rk4Affine(State<Real>& s, Real h);
  void verlet(State<Real>& s, double t, Real h);
  void implicitEuler(State<Real>& s, double t, Real h);
  void implicitEulerLocalGlobal(State<Real>& s, double t, Real h);

  const System<Real>& sys_;
  Method method_;
  std::size_t dofs_;  // dim * count: one half of the phase vector
  Vector k1_, k2_, k3_, k4_, tmp_;
  JacobianTriplets<Real> jac_;
  Model::ImplicitSolver solver_;
  LocalGlobalSettings localGlobalSettings_;
  std::unique_ptr<LocalGlobalSolver> localGlobal_;  // factored on the first step (needs h)
  std::unique_ptr<NewtonSpringSolver> newton_;      // or Newton's, made on the first step
  double localGlobalDt_ = 0;
  std::vector<double> localGlobalBuffers_;  // x_n, y, x_{n+1}
  int cgIterations_ = 0;
};

}  // namespace flurry::sim
