// Contact inside the local/global iterations. Projected after the step, as the other
// integrators' contact is, a sheet resting on a ball sinks by ~g h^2 each step and is pushed back
// out, and the springs from the pushed particles to the free ones beside them carry that
// difference as strain: g h^2 / spacing, whatever the iterations or the stiffness (on
// scenes/cloth_drape.toml 8.5% at 1/60 s, 8.7% measured; 34% at 1/30 s by the same estimate). Here
// the particles the step's first iteration would push into a collider are held for the step: each
// iteration places a held particle i at a target p_i with a weight far above the rest of its row of
// A (a soft pin), and the springs and the particles around solve against it. p_i is where i's own
// row puts it with its neighbours where the iterate has them, x_f = x_k + (R - A x_k)_i / A_ii,
// pushed out to the collider's surface, and its motion along the surface over the step (p - x_n,
// less the normal part) cut by Coulomb friction, mu times the push (the row's units make the push
// its normal force and the motion its tangential one, so a particle stuck by friction stays where
// it was). Held particles thus relax as Jacobi iterations do while the rest is solved exactly; a
// held particle that x_f takes away from the surface follows x_f (it lifts off). Holding changes
// A's diagonal, so the factor is computed again (numerically, the pattern and its ordering stay)
// whenever the held set changes: at rest, never. Sticky planes and colliders with restitution
// are left to the step's constraints (one freezes, the other bounces: velocity responses), and
// so is L-BFGS, whose line search needs an energy.
#include <algorithm>
#include <cmath>

#include "sim/local_global.h"

namespace flurry::sim {

// A held particle's pin weight, as a multiple of the rest of its row: it sits within ~1e-6 of
// its target's offset from where its row alone would put it.
constexpr double kHold = 1e6;

LocalGlobalSolver::~LocalGlobalSolver() = default;

void LocalGlobalSolver::prepareContact(Eigen::SparseMatrix<double>& A,
                                       std::unique_ptr<Factor>& factor) {
  for (const ColliderSpec& spec : settings_.colliders) {
    if (!contactInSolve(spec)) continue;
    if (const auto* plane = std::get_if<PlaneCollider>(&spec)) planes_.push_back(*plane);
    if (const auto* sphere = std::get_if<SphereCollider>(&spec)) spheres_.push_back(*sphere);
  }
  if ((planes_.empty() && spheres_.empty()) || free_ == 0) return;
  for (PlaneCollider& p : planes_) {
    p.normal.normalize();
    if (dim_ < 3) p.point.z() = p.normal.z() = 0;
  }
  for (SphereCollider& s : spheres_)
    if (dim_ < 3) s.center.z() = 0;
  contact_ = std::make_unique<ContactMatrix>();
  contact_->A = std::move(A);
  contact_->factor = std::move(factor);  // analysed once: a refactor keeps its ordering
  contact_->diagonal.assign(free_, nullptr);
  diag_.assign(free_, 0.0);
  for (std::size_t j = 0; j < free_; ++j) {
    // Multigrid keeps the particles' order: slot j is unknown j.
    const Eigen::Index u = contact_->factor
                               ? contact_->factor->permutationPinv().indices()[Eigen::Index(j)]
                               : Eigen::Index(j);
    contact_->diagonal[j] = &contact_->A.coeffRef(u, u);
    diag_[j] = *contact_->diagonal[j];
  }
  xnSlots_.assign(3 * free_, 0.0);
  AX_.assign(3 * free_, 0.0);
  held_.assign(free_, 0);
  factoredHeld_ = held_;
}

// The factor of A with kHold more on the diagonal of each held slot, into L and 1/D; or the
// multigrid hierarchy of it, built again (the held rows' couplings turn weak, so each is an
// aggregate of its own that the smoother solves).
void LocalGlobalSolver::refactor() {
  for (std::size_t j = 0; j < free_; ++j)
    *contact_->diagonal[j] = diag_[j] * (held_[j] ? 1 + kHold : 1);
  if (multigrid_) {
    multigrid_ = std::make_unique<Multigrid>(contact_->A);
  } else {
    contact_->factor->factorize(contact_->A);
    copyFactor(*contact_->factor);
  }
  factoredHeld_ = held_;
}

namespace {

// Coulomb friction on p, pushed `depth` out along the unit normal n: its motion over the step
// along the surface (p - x_n, less the normal part) shrinks by mu * depth, to zero at most.
void friction(double* p, const double* xn, const double* n, double depth, double mu) {
  const double m[3] = {p[0] - xn[0], p[1] - xn[1], p[2] - xn[2]};
  const double along = m[0] * n[0] + m[1] * n[1] + m[2] * n[2];
  const double t[3] = {m[0] - along * n[0], m[1] - along * n[1], m[2] - along * n[2]};
  const double length = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  if (length == 0) return;
  const double cut = std::min(1.0, mu * depth / length);
  for (int k = 0; k < 3; ++k) p[k] -= cut * t[k];
}

// p below the plane: onto it. Returns whether it was below.
bool pushOut(const double* xn, double* p, const PlaneCollider& plane) {
  const Vec3& n = plane.normal;
  const double d = (p[0] - plane.point.x()) * n.x() + (p[1] - plane.point.y()) * n.y() +
                   (p[2] - plane.point.z()) * n.z();
  if (d >= 0) return false;
  for (int k = 0; k < 3; ++k) p[k] -= d * n[k];
  friction(p, xn, n.data(), -d, plane.friction);
  return true;
}

// p inside the ball: out to its surface along the radius (not at the exact centre).
bool pushOut(const double* xn, double* p, const SphereCollider& sphere) {
  double n[3] = {p[0] - sphere.center.x(), p[1] - sphere.center.y(), p[2] - sphere.center.z()};
  const double distance = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (distance >= sphere.radius || distance == 0) return false;
  for (double& c : n) c /= distance;
  const double depth = sphere.radius - distance;
  for (int k = 0; k < 3; ++k) p[k] += depth * n[k];
  friction(p, xn, n, depth, sphere.friction);
  return true;
}

}  // namespace

// Free slot j's target in p: x_f, pushed out of every collider in turn. Returns whether any
// pushed it.
bool LocalGlobalSolver::contactTarget(std::size_t j, double* p) const {
  const double* X = &X_[3 * j];
  const double* R = &R_[3 * j];
  const double* AX = &AX_[3 * j];
  for (int k = 0; k < 3; ++k) p[k] = X[k] + (R[k] - AX[k]) / diag_[j];
  const double* xn = &xnSlots_[3 * j];
  bool touched = false;
  for (const PlaneCollider& plane : planes_) touched |= pushOut(xn, p, plane);
  for (const SphereCollider& sphere : spheres_) touched |= pushOut(xn, p, sphere);
  return touched;
}

// After the local step, before the solve: A x_k over the rows that need it (the diagonal, less
// each spring's pull from a free neighbour; a fixed neighbour's is in rhs0), then the targets.
// The step's first iteration looks at every free slot and holds those its targets push (and
// factors again if they changed); later ones only at the held slots. A held slot's right-hand
// side gets kHold A_ii p_i (its own row is read for x_f before that).
void LocalGlobalSolver::addContactTargets(bool first) {
  const double* X = X_.data();
  double* AX = AX_.data();
  for (std::size_t j = 0; j < 3 * free_; ++j)
    if (first || held_[j / 3]) AX[j] = diag_[j / 3] * X[j];
  for (std::size_t s = 0; s < a_.size(); ++s) {
    const std::size_t a = std::size_t(a_[s]), b = std::size_t(b_[s]);
    if (a >= free_ || b >= free_ || (!first && !held_[a] && !held_[b])) continue;
    const double w = wk_[s] + wc_[s];
    for (std::size_t k = 0; k < 3; ++k) {
      AX[3 * a + k] -= w * X[3 * b + k];
      AX[3 * b + k] -= w * X[3 * a + k];
    }
  }
  for (std::size_t j = 0; j < free_; ++j) {
    if (!first && !held_[j]) continue;
    double p[3];  // a held slot whose x_f is clear of every collider follows x_f
    const bool touched = contactTarget(j, p);
    if (first) held_[j] = touched;
    if (held_[j])
      for (std::size_t k = 0; k < 3; ++k) R_[3 * j + k] += kHold * diag_[j] * p[k];
  }
  if (first && held_ != factoredHeld_) refactor();
}

}  // namespace flurry::sim
