#include "sim/integrators.h"

#include <Eigen/IterativeLinearSolvers>
#include <type_traits>

#include "sim/planar.h"

namespace flurry::sim {

template <typename Real>
Integrator<Real>::Integrator(const System<Real>& system, Method method,
                             Model::ImplicitSolver solver, const LocalGlobalSettings& localGlobal)
    : sys_(system),
      method_(method),
      dofs_(std::size_t(system.dim()) * system.count()),
      solver_(solver),
      localGlobalSettings_(localGlobal) {
  const Eigen::Index phase = Eigen::Index(2 * dofs_);
  k1_.resize(phase);
  tmp_.resize(phase);
  if (method == Method::Midpoint || method == Method::RK4) k2_.resize(phase);
  if (method == Method::RK4) {
    k3_.resize(phase);
    k4_.resize(phase);
  }
}

// F(t, X) = [v; a(t, x, v)]
template <typename Real>
void Integrator<Real>::derivative(const State<Real>& s, double t, const Real* X, Real* dX) const {
  std::copy(X + dofs_, X + 2 * dofs_, dX);
  sys_.accelerations(s, t, X, X + dofs_, dX + dofs_);
}

template <typename Real>
void Integrator<Real>::advance(State<Real>& s, double t, Real h) {
  switch (method_) {
    case Method::Euler:
      return euler(s, t, h);
    case Method::SymplecticEuler:
      return symplecticEuler(s, t, h);
    case Method::Midpoint:
      return midpoint(s, t, h);
    case Method::RK4:
      return rk4(s, t, h);
    case Method::Verlet:
      return verlet(s, t, h);
    case Method::ImplicitEuler:
      return implicitEuler(s, t, h);
  }
}

// X_{n+1} = X_n + h F(t_n, X_n)
template <typename Real>
void Integrator<Real>::euler(State<Real>& s, double t, Real h) {
  derivative(s, t, s.phase.data(), k1_.data());
  Map(s.phase.data(), k1_.size()) += h * k1_;
}

// v_{n+1} = v_n + h a(x_n, v_n);  x_{n+1} = x_n + h v_{n+1}
template <typename Real>
void Integrator<Real>::symplecticEuler(State<Real>& s, double t, Real h) {
  const std::size_t n = s.count;
  Real* x = s.x();
  Real* v = s.v();
  if (sys_.affineOnly()) {
    // Fast path: only uniform affine forces, so a = g + (F - c v) / m needs nothing but v and
    // 1/m; one fused pass reads and writes each array once, like a bare x += v dt kernel.
    const auto& af = sys_.affine();
    const Real* invm = s.invMass.data();
    for (int k = 0; k < s.dim; ++k) {
      Real* xk = x + k * n;
      Real* vk = v + k * n;
      const Real g = af.g[k], F = af.F[k], c = af.c;
      for (const auto& [begin, end] : s.moving.runs())
        for (std::size_t i = begin; i < end; ++i) {
          const Real gi = invm[i] > 0 ? g : Real(0);
          const Real vi = vk[i] + h * (gi + invm[i] * (F - c * vk[i]));
          vk[i] = vi;
          xk[i] += h * vi;
        }
    }
    sys_.countEvaluation();
    return;
  }
  // Only the slots in the state's moving runs: the others are at rest (v = 0) with a = 0, a
  // step that leaves them as they are (pinned ones are put back on their pins anyway).
  Real* a = k1_.data();
  sys_.accelerations(s, t, x, v, a, /*movingOnly=*/true);
  for (int k = 0; k < s.dim; ++k) {
    Real* xk = x + k * n;
    Real* vk = v + k * n;
    const Real* ak = a + k * n;
    for (const auto& [begin, end] : s.moving.runs())
      for (std::size_t i = begin; i < end; ++i) {
        vk[i] += h * ak[i];
        xk[i] += h * vk[i];
      }
  }
}

// X_{n+1} = X_n + h F(t_n + h/2, X_n + h/2 F(t_n, X_n))
template <typename Real>
void Integrator<Real>::midpoint(State<Real>& s, double t, Real h) {
  Map X(s.phase.data(), k1_.size());
  derivative(s, t, X.data(), k1_.data());
  tmp_ = X + (h / 2) * k1_;
  derivative(s, t + double(h) / 2, tmp_.data(), k2_.data());
  X += h * k2_;
}

// Classical fourth-order Runge-Kutta.
template <typename Real>
void Integrator<Real>::rk4(State<Real>& s, double t, Real h) {
  if (sys_.affineOnly()) return rk4Affine(s, h);
  Map X(s.phase.data(), k1_.size());
  const double half = double(h) / 2;
  derivative(s, t, X.data(), k1_.data());
  tmp_ = X + (h / 2) * k1_;
  derivative(s, t + half, tmp_.data(), k2_.data());
  tmp_ = X + (h / 2) * k2_;
  derivative(s, t + half, tmp_.data(), k3_.data());
  tmp_ = X + h * k3_;
  derivative(s, t + double(h), tmp_.data(), k4_.data());
  X += (h / 6) * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
}

// RK4 when every force is uniform and affine in v: per particle v' = alpha - kappa v with
// alpha = g + F/m and kappa = c/m (the particle's own velocity only, no x). RK4's four stages
// then collapse to its stability polynomial. With a1 = alpha - kappa v_n and z = -kappa h:
//   a2 = a1 (1 + z/2),  a3 = a1 (1 + z/2 + z^2/4),  a4 = a1 (1 + z + z^2/2 + z^3/4), so
//   v_{n+1} = v_n + h/6 (a1 + 2 a2 + 2 a3 + a4)  = v_n + h a1 (1 + z/2 + z^2/6 + z^3/24),
//   x_{n+1} = x_n + h/6 (v1 + 2 v2 + 2 v3 + v4)  = x_n + h v_n + h^2 a1 (1/2 + z/6 + z^2/24).
// The same RK4 step (equal to the stage-by-stage form to rounding, tested), in one pass over
// memory with the two polynomials shared by the particle's components: ~10 flops a component
// instead of the stages' ~30, and 1/m read once instead of once a component.
namespace {

// The polynomial RK4 step for a fixed dimension, so the component loop unrolls and, with the
// streams declared unaliased, the particle loop vectorises (unused components' pointers are
// never touched).
template <int Dim, typename Real>
void rk4AffineKernel(Real* __restrict x0, Real* __restrict x1, Real* __restrict x2,
                     Real* __restrict v0, Real* __restrict v1, Real* __restrict v2,
                     const Real* __restrict invm, std::size_t n, Real h, const Real* g,
                     const Real* F, Real c) {
  const Real hh = h * h;
  const Real g0 = g[0], g1 = g[1], g2 = g[2], F0 = F[0], F1 = F[1], F2 = F[2];
  for (std::size_t i = 0; i < n; ++i) {
    const Real m = invm[i], z = -h * (c * m);
    const Real P = Real(1) + z * (Real(0.5) + z * (Real(1) / 6 + z * (Real(1) / 24)));
    const Real Q = Real(0.5) + z * (Real(1) / 6 + z * (Real(1) / 24));
    const Real a0 = (m > 0 ? g0 : Real(0)) + m * (F0 - c * v0[i]);
    x0[i] += h * v0[i] + hh * (a0 * Q);
    v0[i] += h * (a0 * P);
    if constexpr (Dim > 1) {
      const Real a1 = (m > 0 ? g1 : Real(0)) + m * (F1 - c * v1[i]);
      x1[i] += h * v1[i] + hh * (a1 * Q);
      v1[i] += h * (a1 * P);
    }
    if constexpr (Dim > 2) {
      const Real a2 = (m > 0 ? g2 : Real(0)) + m * (F2 - c * v2[i]);
      x2[i] += h * v2[i] + hh * (a2 * Q);
      v2[i] += h * (a2 * P);
    }
  }
}

}  // namespace

template <typename Real>
void Integrator<Real>::rk4Affine(State<Real>& s, Real h) {
  const auto& af = sys_.affine();
  const std::size_t n = s.count;
  Real *x = s.x(), *v = s.v();
  const Real* invm = s.invMass.data();
  auto run = [&](auto kernel) {
    kernel(x, x + n, x + 2 * n, v, v + n, v + 2 * n, invm, n, h, af.g.data(), af.F.data(), af.c);
  };
  if (s.dim == 3)
    run(rk4AffineKernel<3, Real>);
  else if (s.dim == 2)
    run(rk4AffineKernel<2, Real>);
  else
    run(rk4AffineKernel<1, Real>);
  for (int e = 0; e < 4; ++e) sys_.countEvaluation();
}

// Velocity Verlet: x_{n+1} = x_n + h v_n + h^2/2 a_n;  v_{n+1} = v_n + h/2 (a_n + a_{n+1}).
// a_{n+1} needs v_{n+1} when forces depend on velocity; it is evaluated at the Euler predictor
// v_n + h a_n, whose O(h^2) error keeps the method second order (the half-step velocity, a
// common shortcut, would make it first order under drag). a_n is recomputed rather than cached
// from the previous step so the State alone determines the step (replays are bit-exact).
template <typename Real>
void Integrator<Real>::verlet(State<Real>& s, double t, Real h) {
  // Over the moving runs only, as symplecticEuler: outside them v = 0 and a = 0, so x, v and
  // the predictor stay as they are. With springs the forces read every particle's predicted
  // velocity, so then every slot is written (System::stepRuns).
  const auto runs = sys_.stepRuns(s);
  const std::size_t n = s.count;
  Real* x = s.x();
  Real* v = s.v();
  Real* a0 = k1_.data();
  Real* a1 = k1_.data() + dofs_;
  Real* predicted = tmp_.data();
  sys_.accelerations(s, t, x, v, a0, /*movingOnly=*/true);
  for (int k = 0; k < s.dim; ++k) {
    Real *xk = x + k * n, *pk = predicted + k * n;
    const Real *vk = v + k * n, *ak = a0 + k * n;
    for (const auto& [begin, end] : runs)
      for (std::size_t i = begin; i < end; ++i) {
        xk[i] += h * vk[i] + (h * h / 2) * ak[i];
        pk[i] = vk[i] + h * ak[i];
      }
  }
  sys_.accelerations(s, t + double(h), x, predicted, a1, /*movingOnly=*/true);
  for (int k = 0; k < s.dim; ++k) {
    Real* vk = v + k * n;
    const Real *ak0 = a0 + k * n, *ak1 = a1 + k * n;
    for (const auto& [begin, end] : runs)
      for (std::size_t i = begin; i < end; ++i) vk[i] += (h / 2) * (ak0[i] + ak1[i]);
  }
}

// Backward Euler linearised once (Baraff & Witkin 1998, eq. 15–17):
//   (M - h df/dv - h^2 df/dx) dv = h (f_0 + h df/dx v_0),  v_1 = v_0 + dv,  x_1 = x_0 + h v_1.
// Pinned degrees of freedom are constrained to dv = 0 by replacing their rows and columns with
// the identity, which is what Baraff & Witkin's filtered CG does for a fully fixed particle.
// Solved with Jacobi-preconditioned conjugate gradients (the matrix is symmetric positive
// definite since only symmetric, negative semi-definite Jacobian parts are kept).
template <typename Real>
void Integrator<Real>::implicitEuler(State<Real>& s, double t, Real h) {
  if (solver_ != Model::ImplicitSolver::ConjugateGradient) return implicitEulerLocalGlobal(s, t, h);
  using Sparse = Eigen::SparseMatrix<Real>;
  const std::size_t n = s.count;
  const int N = int(dofs_);
  Map x(s.x(), N), v(s.v(), N);
  Eigen::Map<Vector> f(k1_.data(), N);
  sys_.forces(s, t, s.x(), s.v(), f.data());
  sys_.jacobians(s, t, s.x(), s.v(), jac_);

  // Fixed: pinned, and emitter slots that are empty or settled (1/m = 0).
  auto fixed = [&](int dof) { return s.invMass[std::size_t(dof) % n] == 0; };
  Sparse dfdx(N, N);
  dfdx.setFromTriplets(jac_.dfdx.begin(), jac_.dfdx.end());
  std::vector<Eigen::Triplet<Real>> entries;
  entries.reserve(jac_.dfdx.size() + jac_.dfdv.size() + N);
  for (const auto& e : jac_.dfdx)
    if (!fixed(e.row()) && !fixed(e.col()))
      entries.emplace_back(e.row(), e.col(), -h * h * e.value());
  for (const auto& e : jac_.dfdv)
    if (!fixed(e.row()) && !fixed(e.col())) entries.emplace_back(e.row(), e.col(), -h * e.value());
  for (int d = 0; d < N; ++d)
    entries.emplace_back(d, d, fixed(d) ? Real(1) : s.mass[std::size_t(d) % n]);
  Sparse A(N, N);
  A.setFromTriplets(entries.begin(), entries.end());

  Vector rhs = h * (f + h * (dfdx * v));
  for (int d = 0; d < N; ++d)
    if (fixed(d)) rhs[d] = 0;

  Eigen::ConjugateGradient<Sparse, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<Real>>
      cg;
  cg.setTolerance(std::is_same_v<Real, float> ? Real(1e-5) : Real(1e-8));
  cg.setMaxIterations(std::max(100, 4 * N));
  cg.compute(A);
  Vector dv = cg.solve(rhs);
  cgIterations_ = int(cg.iterations());
  v += dv;
  x += h * v;
}

// Liu et al.'s local/global form of the same backward Euler step (sim/local_global.h): the
// springs (elastic force and damping) are implicit, every other force goes into the inertial
// target y explicitly.
template <typename Real>
void Integrator<Real>::implicitEulerLocalGlobal(State<Real>& s, double t, Real h) {
  const std::size_t n = s.count, N = dofs_;
  if ((!localGlobal_ && !newton_) || localGlobalDt_ != double(h)) {
    std::vector<double> mass(n);
    std::vector<bool> free(n);
    for (std::size_t i = 0; i < n; ++i) {
      mass[i] = double(s.mass[i]);
      free[i] = s.invMass[i] > 0;
    }
    if (solver_ == Model::ImplicitSolver::Newton)
      newton_ = std::make_unique<NewtonSpringSolver>(sys_.springs(), mass, free, s.dim, double(h),
                                                     localGlobalSettings_.newton);
    else
      localGlobal_ = std::make_unique<LocalGlobalSolver>(sys_.springs(), mass, free, s.dim,
                                                         double(h), localGlobalSettings_);
    localGlobalDt_ = double(h);
    localGlobalBuffers_.resize(3 * N);
  }
  Real* f = k1_.data();
  sys_.forces(s, t, s.x(), s.v(), f, /*withSprings=*/false);
  double* xn = localGlobalBuffers_.data();
  double* y = xn + N;
  double* x = y + N;
  const double hd = double(h);
  for (std::size_t d = 0; d < N; ++d) {
    const double invm = double(s.invMass[d % n]);
    xn[d] = double(s.x()[d]);
    x[d] = xn[d] + hd * double(s.v()[d]);
    y[d] = x[d] + hd * hd * invm * double(f[d]);
  }
  if (newton_)
    newton_->solve(xn, y, x);
  else
    localGlobal_->solve(xn, y, x);
  for (std::size_t d = 0; d < N; ++d) {
    s.v()[d] = Real((x[d] - xn[d]) / hd);
    s.x()[d] = Real(x[d]);
  }
  cgIterations_ = newton_ ? newton_->iterations() : localGlobal_->iterations();
}

template class Integrator<float>;
template class Integrator<double>;

}  // namespace flurry::sim
