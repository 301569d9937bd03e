// The multigrid cycle for the local/global matrix (sim/multigrid.h): an error cut by the same
// factor a cycle whatever the sheet's size, work linear in the particles, a cycle from zero that
// is symmetric (L-BFGS takes it as its first inverse Hessian), and local/global with it reaching
// the direct solve's fixed point, with contact too.
#include "sim/multigrid.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>

#include "scene/cloth_sheet.h"
#include "sim/local_global.h"
#include "support.h"

namespace flurry::sim {
namespace {

using Acc = Model::Acceleration;
constexpr double kFrame = 1.0 / 60;  // s, the bench's step

// The bench sheet's global-step matrix at n x n (top row pinned).
Eigen::SparseMatrix<double> sheetMatrix(int n) {
  const Model m = scene::clothSheet(n);
  std::vector<bool> free(m.masses.size(), true);
  for (int p : m.pinned) free[std::size_t(p)] = false;
  return localGlobalMatrix(m.springs, m.masses, free, kFrame);
}

// Deterministic right-hand sides, rows of 3.
std::vector<double> rightHandSide(Eigen::Index rows) {
  std::vector<double> b(3 * std::size_t(rows));
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::sin(0.37 * double(i) + 1.3);
  return b;
}

// The error after each of `cycles` cycles from x = 0 over the first one's, per cycle (geometric
// mean), in the energy norm's stand-in max |x - x*|.
double factorPerCycle(int n, int cycles) {
  const Eigen::SparseMatrix<double> A = sheetMatrix(n);
  const std::vector<double> b = rightHandSide(A.rows());
  Eigen::Matrix<double, Eigen::Dynamic, 3> B(A.rows(), 3);
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (int k = 0; k < 3; ++k) B(i, k) = b[std::size_t(3 * i + k)];
  const Eigen::Matrix<double, Eigen::Dynamic, 3> exact =
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(A).solve(B);
  auto error = [&](const std::vector<double>& x) {
    double worst = 0;
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(x[std::size_t(3 * i + k)] - exact(i, k)));
    return worst;
  };
  Multigrid mg(A);
  std::vector<double> x(b.size(), 0.0);
  mg.cycle(b.data(), x.data());
  const double first = error(x);
  for (int c = 1; c < cycles; ++c) mg.cycle(b.data(), x.data());
  return std::pow(error(x) / first, 1.0 / (cycles - 1));
}

// Measured 0.22-0.24 a cycle on 32, 64 and 128 squared sheets (2, 3 and 4 levels); a cycle that
// did not reach the coarse modes would slow down as the sheet grows (a smoother alone: ~1 - c/n^2).
constexpr double kFactorPerCycle = 0.3;

TEST(Multigrid, ACycleCutsTheErrorByTheSameFactorWhateverTheSheetsSize) {
  for (int n : {32, 64, 128}) {
    const double factor = factorPerCycle(n, 6);
    std::printf("[ %d x %d sheet: error x %.3f a cycle ]\n", n, n, factor);
    EXPECT_LT(factor, kFactorPerCycle) << n;
  }
}

// Its work (the matrix entries a cycle reads) grows with the particles, where the direct
// factor's fill grows faster (5.6x from 64^2 to 128^2, docs/performance.md).
constexpr double kLinearWork = 1.1;  // times the growth of the unknowns (1.067 measured)

TEST(Multigrid, ItsWorkGrowsAsTheParticles) {
  const auto small = sheetMatrix(64), large = sheetMatrix(128);
  const Multigrid a(small), b(large);
  const double unknowns = double(large.rows()) / double(small.rows());
  const double work = double(b.work()) / double(a.work());
  std::printf("[ 64^2 -> 128^2: %d -> %d levels, work x %.3f for x %.3f unknowns ]\n", a.levels(),
              b.levels(), work, unknowns);
  EXPECT_GT(b.levels(), 1);
  EXPECT_LT(work, kLinearWork * unknowns);
}

// <V a, c> = <a, V c> for the cycle V from zero: forward Gauss-Seidel before the coarse
// correction and backward after, with R = P^T, make it symmetric to rounding.
constexpr double kSymmetric = 1e-12;  // relative

TEST(Multigrid, ACycleFromZeroIsSymmetric) {
  const auto A = sheetMatrix(32);
  Multigrid mg(A);
  const std::vector<double> a = rightHandSide(A.rows());
  std::vector<double> c(a.size());
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = std::cos(0.11 * double(i));
  std::vector<double> Va(a.size(), 0.0), Vc(a.size(), 0.0);
  mg.cycle(a.data(), Va.data());
  mg.cycle(c.data(), Vc.data());
  double left = 0, right = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    left += Va[i] * c[i];
    right += a[i] * Vc[i];
  }
  EXPECT_NEAR(left, right, kSymmetric * std::abs(left));
}

// Local/global with a cycle for its global step has the direct solve's fixed point: both solved
// to an update of 1e-11 m a step on the 24 x 24 hanging sheet (552 free particles: two levels),
// plain, Chebyshev and L-BFGS.
constexpr double kConverged = 1e-11;      // m
constexpr double kSameFixedPoint = 1e-8;  // m, after 20 steps
constexpr int kCap = 5000;

Model sheet(Acc acceleration, Model::GlobalSolve solve) {
  Model m = scene::clothSheet(24);
  m.implicitSolver = Model::ImplicitSolver::LocalGlobal;
  m.localGlobalAcceleration = acceleration;
  m.localGlobalSolve = solve;
  m.localGlobalTolerance = kConverged;
  m.localGlobalIterations = kCap;
  return m;
}

TEST(Multigrid, LocalGlobalWithACycleReachesTheDirectSolvesFixedPoint) {
  for (Acc acc : {Acc::None, Acc::Chebyshev, Acc::LBFGS}) {
    auto direct = test::runSteps(sheet(acc, Model::GlobalSolve::Direct), 20);
    auto cycled = test::runSteps(sheet(acc, Model::GlobalSolve::Multigrid), 20);
    std::printf("[ acceleration %d: direct %lld, multigrid %lld iterations; %.3g m apart ]\n",
                int(acc), (long long)direct->solverIterations(),
                (long long)cycled->solverIterations(), maxDistance(*direct, *cycled));
    EXPECT_LT(maxDistance(*direct, *cycled), kSameFixedPoint) << int(acc);
    EXPECT_LT(cycled->solverIterations(), 20 * kCap) << int(acc);  // converged, not capped
  }
}

}  // namespace
}  // namespace flurry::sim
