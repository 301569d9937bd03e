#include "sim/multigrid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace flurry::sim {

namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Couplings at least this fraction of sqrt(a_ii a_jj) are strong (Vanek et al.'s epsilon; 0.08
// is their choice for 2D problems). Weaker ones (a soft bend spring against stiff structural
// ones, say) stay out of the aggregates and are left to the smoother.
constexpr double kStrong = 0.08;
// Levels at most this size are factored: the cycle's exact bottom.
constexpr Eigen::Index kCoarsest = 256;
// Coarsening that keeps more than this fraction of the unknowns has stalled (couplings all
// weak, a mass-dominated matrix the smoother alone solves): that level is the coarsest.
constexpr double kStalled = 0.7;
constexpr int kMaxLevels = 12;
// Coarse-grid corrections a level (2: a W-cycle). A V-cycle's rate worsens with each level, the
// error x 0.28 a cycle at 3 levels (64^2 sheet) to x 0.60 at 5 (512^2); the W-cycle's stays at
// 0.27-0.29 from 32^2 to 512^2 (measured), and with coarsening ~6x a level its coarse work adds
// only ~1/3 to the V-cycle's.
constexpr int kCoarseCorrections = 2;

bool strong(const std::vector<double>& diagonal, Eigen::Index i, const Sparse::InnerIterator& e) {
  const auto j = e.col();
  return j != i && std::abs(e.value()) >=
                       kStrong * std::sqrt(diagonal[std::size_t(i)] * diagonal[std::size_t(j)]);
}

// Vanek's aggregation: a node whose strong neighbours are all unassigned seeds an aggregate of
// itself and them; every other node joins the neighbouring seed aggregate it is most strongly
// coupled to (it has one, or it would have seeded its own). Returns node -> aggregate.
std::vector<int> aggregate(const Sparse& A, const std::vector<double>& diagonal, int& count) {
  const Eigen::Index n = A.rows();
  std::vector<int> of(std::size_t(n), -1);
  count = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (of[std::size_t(i)] >= 0) continue;
    bool free = true;
    for (Sparse::InnerIterator e(A, i); e && free; ++e)
      if (strong(diagonal, i, e) && of[std::size_t(e.col())] >= 0) free = false;
    if (!free) continue;
    of[std::size_t(i)] = count;
    for (Sparse::InnerIterator e(A, i); e; ++e)
      if (strong(diagonal, i, e)) of[std::size_t(e.col())] = count;
    ++count;
  }
  const std::vector<int> seeded = of;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (seeded[std::size_t(i)] >= 0) continue;
    double best = 0;
    for (Sparse::InnerIterator e(A, i); e; ++e)
      if (strong(diagonal, i, e) && seeded[std::size_t(e.col())] >= 0 &&
          std::abs(e.value()) > best) {
        best = std::abs(e.value());
        of[std::size_t(i)] = seeded[std::size_t(e.col())];
      }
    assert(of[std::size_t(i)] >= 0 && "a node left out of the seeds has a seeded neighbour");
  }
  return of;
}

// rows of 3: r = b_i - (A x)_i for row i (A compressed, row major)
inline void rowResidual(const Sparse& A, const double* b, const double* x, Eigen::Index i,
                        double* r) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* value = A.valuePtr();
  double r0 = b[3 * i], r1 = b[3 * i + 1], r2 = b[3 * i + 2];
  for (int p = outer[i]; p < outer[i + 1]; ++p) {
    const double* xj = x + 3 * std::ptrdiff_t(inner[p]);
    r0 -= value[p] * xj[0];
    r1 -= value[p] * xj[1];
    r2 -= value[p] * xj[2];
  }
  r[0] = r0;
  r[1] = r1;
  r[2] = r2;
}

// rows of 3: r = b - A x
void residual(const Sparse& A, const double* b, const double* x, double* r) {
  for (Eigen::Index i = 0; i < A.rows(); ++i) rowResidual(A, b, x, i, r + 3 * i);
}

// rows of 3: y (+)= M x, M row major
void multiply(const Sparse& M, const double* x, double* y, bool add) {
  const int* outer = M.outerIndexPtr();
  const int* inner = M.innerIndexPtr();
  const double* value = M.valuePtr();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    double y0 = 0, y1 = 0, y2 = 0;
    for (int p = outer[i]; p < outer[i + 1]; ++p) {
      const double* xj = x + 3 * std::ptrdiff_t(inner[p]);
      y0 += value[p] * xj[0];
      y1 += value[p] * xj[1];
      y2 += value[p] * xj[2];
    }
    if (!add) y[3 * i] = y[3 * i + 1] = y[3 * i + 2] = 0;
    y[3 * i] += y0;
    y[3 * i + 1] += y1;
    y[3 * i + 2] += y2;
  }
}

}  // namespace

Multigrid::Multigrid(const Eigen::SparseMatrix<double>& A) {
  Sparse fine = A;
  fine.makeCompressed();
  addLevel(std::move(fine));
  while (levels_.back().A.rows() > kCoarsest && int(levels_.size()) < kMaxLevels) {
    Sparse coarse;
    if (!coarsen(levels_.back(), coarse)) break;
    addLevel(std::move(coarse));
  }
  const Eigen::SparseMatrix<double> bottom = levels_.back().A;
  coarsest_.compute(bottom);
  coarseRhs_.resize(bottom.rows(), 3);
}

void Multigrid::addLevel(Sparse A) {
  Level level;
  const auto n = std::size_t(A.rows());
  level.invDiagonal.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    level.invDiagonal[i] = 1 / A.coeff(Eigen::Index(i), Eigen::Index(i));
  level.A = std::move(A);
  level.r.assign(3 * n, 0.0);
  if (!levels_.empty()) level.b = level.x = level.r;
  levels_.push_back(std::move(level));
}

namespace {

// P0: 1 / sqrt(its size) on each node's aggregate (orthonormal columns).
Sparse tentative(const std::vector<int>& of, int count) {
  std::vector<int> size(std::size_t(count), 0);
  for (int a : of) ++size[std::size_t(a)];
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t i = 0; i < of.size(); ++i)
    t.emplace_back(Eigen::Index(i), of[i], 1 / std::sqrt(double(size[std::size_t(of[i])])));
  Sparse P0(Eigen::Index(of.size()), count);
  P0.setFromTriplets(t.begin(), t.end());
  return P0;
}

// A with its weak couplings moved onto the diagonal (Vanek et al.'s filtered matrix): smoothing
// P0 with it spreads an aggregate's basis function along strong couplings only, which keeps P
// and the coarse operators sparse. Returns I - omega D^-1 A_F, omega = 4 / (3 rho(D^-1 A_F)),
// rho bounded by Gershgorin (at most 2 for M + a Laplacian).
Sparse prolongationSmoother(const Sparse& A, const std::vector<double>& diagonal) {
  const Eigen::Index n = A.rows();
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> d(std::size_t(n), 0.0);
  double rho = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double& di = d[std::size_t(i)];
    double off = 0;
    for (Sparse::InnerIterator e(A, i); e; ++e) {
      if (e.col() == i || !strong(diagonal, i, e)) {
        di += e.value();
        continue;
      }
      t.emplace_back(i, e.col(), e.value());
      off += std::abs(e.value());
    }
    rho = std::max(rho, (std::abs(di) + off) / di);
  }
  const double omega = 4 / (3 * rho);
  for (auto& e : t) e = {e.row(), e.col(), -omega * e.value() / d[std::size_t(e.row())]};
  for (Eigen::Index i = 0; i < n; ++i) t.emplace_back(i, i, 1 - omega);
  Sparse S(n, n);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

}  // namespace

// The next level's operator from `fine`, with fine's prolongation to it; false where the
// aggregation keeps too many unknowns to pay.
bool Multigrid::coarsen(Level& fine, Sparse& coarse) const {
  const Sparse& A = fine.A;
  const Eigen::Index n = A.rows();
  std::vector<double> diagonal(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) diagonal[std::size_t(i)] = A.coeff(i, i);
  int count = 0;
  const std::vector<int> of = aggregate(A, diagonal, count);
  if (double(count) > kStalled * double(n)) return false;
  fine.P = prolongationSmoother(A, diagonal) * tentative(of, count);
  fine.P.makeCompressed();
  fine.R = fine.P.transpose();
  fine.R.makeCompressed();
  coarse = Sparse(fine.R * Sparse(A * fine.P));
  coarse.makeCompressed();
  return true;
}

void Multigrid::smooth(const Level& level, const double* b, double* x, bool forward) const {
  const Eigen::Index n = level.A.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index i = forward ? k : n - 1 - k;
    double r[3];
    rowResidual(level.A, b, x, i, r);
    const double d = level.invDiagonal[std::size_t(i)];
    x[3 * i] += r[0] * d;
    x[3 * i + 1] += r[1] * d;
    x[3 * i + 2] += r[2] * d;
  }
}

void Multigrid::cycleAt(std::size_t l, const double* b, double* x) {
  Level& level = levels_[l];
  if (l + 1 == levels_.size()) {
    const Eigen::Index n = level.A.rows();
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) coarseRhs_(i, k) = b[3 * i + k];
    const Eigen::Matrix<double, Eigen::Dynamic, 3> z = coarsest_.solve(coarseRhs_);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) x[3 * i + k] = z(i, k);
    return;
  }
  smooth(level, b, x, true);
  residual(level.A, b, x, level.r.data());
  Level& next = levels_[l + 1];
  multiply(level.R, level.r.data(), next.b.data(), false);
  std::fill(next.x.begin(), next.x.end(), 0.0);
  // A W-cycle: the coarse level corrected twice unless it is the exact bottom.
  const int corrections = l + 2 < levels_.size() ? kCoarseCorrections : 1;
  for (int c = 0; c < corrections; ++c) cycleAt(l + 1, next.b.data(), next.x.data());
  multiply(level.P, next.x.data(), x, true);
  smooth(level, b, x, false);
}

void Multigrid::cycle(const double* b, double* x) {
  cycleAt(0, b, x);
}

std::size_t Multigrid::work() const {
  std::size_t entries = 0, visits = 1;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const Level& level = levels_[l];
    entries +=
        visits * std::size_t(3 * level.A.nonZeros() + level.P.nonZeros() + level.R.nonZeros());
    if (l + 2 < levels_.size()) visits *= kCoarseCorrections;
  }
  return entries;
}

}  // namespace flurry::sim
