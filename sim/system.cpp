#include "sim/system.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <variant>

namespace flurry::sim {
namespace {

// The uniform affine kinds fold into f = m g + F - c v; every one of them is named here, and any
// other kind needs a makeForce overload: a kind with neither does not compile.
template <typename Real>
struct Fold {
  Vec3& g;
  Vec3& F;
  double& c;
  std::vector<std::unique_ptr<Force<Real>>>& forces;
  const Model& model;
  void operator()(const Gravity& s) const { g += s.acceleration; }
  void operator()(const ConstantForce& s) const { F += s.force; }
  void operator()(const WindDrag& s) const {
    F += s.coupling * s.velocity;
    c += s.coupling;
  }
  void operator()(const LinearDrag& s) const { c += s.coefficient; }
  template <typename Kind>
  void operator()(const Kind& s) const {
    forces.push_back(makeForce<Real>(s, model));
  }
};

}  // namespace

template <typename Real>
System<Real>::System(const Model& model)
    : dim_(model.dimension),
      n_(model.particleCount() + model.emittedCapacity()),
      springs_(model.springs) {
  pinnedMask_.assign(n_, 0);
  for (int p : model.pinned) {
    if (pinnedMask_[p]) continue;
    pinnedMask_[p] = 1;
    pinned_.push_back(p);
    pinPositions_.push_back(model.positions[p].cast<Real>());
  }
  // Fold the uniform affine forces; build objects for the rest.
  Vec3 g = Vec3::Zero(), F = Vec3::Zero();
  double c = 0;
  // Constraints by kind: every plane, then every ball (the order of applyConstraints). A kind
  // without its overload here does not compile.
  struct Sort {
    System& s;
    void operator()(const PlaneCollider& c) const { s.colliders_.push_back(c); }
    void operator()(const SphereCollider& c) const { s.sphereColliders_.push_back(c); }
  };
  for (const ColliderSpec& c : model.colliders) std::visit(Sort{*this}, c);
  for (const ForceSpec& spec : model.forces) std::visit(Fold<Real>{g, F, c, forces_, model}, spec);
  if (!model.springs.empty()) forces_.push_back(makeSpringNetwork<Real>(model.springs));
  for (int k = 0; k < 3; ++k) {
    affine_.g[k] = Real(k < dim_ ? g[k] : 0);
    affine_.F[k] = Real(k < dim_ ? F[k] : 0);
  }
  affine_.c = Real(c);
  for (const auto& force : forces_) allPerParticle_ = allPerParticle_ && force->perParticle();
  everySlot_ = {0, n_};
  if (model.threads > 1) pool_ = std::make_unique<ThreadPool>(model.threads);
}

// Every non-affine force into f; per-particle ones split over the pool's threads by index.
// The spring network, when there is one, is the last force.
template <typename Real>
void System<Real>::accumulateAll(double t, const PhaseView<Real>& s, const State<Real>& state,
                                 Real* f, bool withSprings) const {
  std::vector<std::size_t> bounds;
  const std::size_t count = forces_.size() - (withSprings || springs_.empty() ? 0 : 1);
  for (std::size_t k = 0; k < count;) {
    if (!pool_ || !forces_[k]->perParticle()) {
      forces_[k++]->accumulate(t, s, f);
      continue;
    }
    // A run of per-particle forces in one parallel pass: each thread applies them in turn to
    // its own particles, so a particle still gets them in the scene's order (the same sums, bit
    // for bit) and the threads meet once per run, not once per force (snow's drag and
    // turbulence: one hand-over instead of two, each costing tens of microseconds).
    std::size_t runEnd = k;
    while (runEnd < count && forces_[runEnd]->perParticle()) ++runEnd;
    if (bounds.empty()) bounds = balancedBounds(state);
    pool_->parallelFor(bounds, [&](std::size_t begin, std::size_t end) {
      for (std::size_t j = k; j < runEnd; ++j) forces_[j]->accumulateRange(t, s, f, begin, end);
    });
    k = runEnd;
  }
}

// Split points, on block boundaries, holding about equal numbers of particles that forces act
// on (1/m > 0), since the forces skip the others: in an emitter's ring the flakes in the air
// are one contiguous run of slots and the settled ones another, so equal index ranges would
// leave one thread idle. Which thread evaluates a particle never changes its result.
template <typename Real>
std::vector<std::size_t> System<Real>::balancedBounds(const State<Real>& state) const {
  const std::vector<std::uint32_t>& movingInBlock = state.moving.perBlock();
  const std::size_t chunks = std::size_t(pool_->threads());
  std::size_t total = 0;
  for (std::uint32_t m : movingInBlock) total += m;
  std::vector<std::size_t> bounds(chunks + 1, n_);
  bounds[0] = 0;
  std::size_t c = 1, seen = 0;
  for (std::size_t b = 0; b < movingInBlock.size() && c < chunks; ++b) {
    while (c < chunks && seen * chunks >= total * c) bounds[c++] = b * MovingBlocks::kBlock;
    seen += movingInBlock[b];
  }
  return bounds;
}

template <typename Real>
std::span<const MovingBlocks::Run> System<Real>::stepRuns(const State<Real>& s) const {
  if (allPerParticle_) return s.moving.runs();
  return {&everySlot_, 1};
}

template <typename Real>
State<Real> System<Real>::initialState(const Model& model) const {
  State<Real> s;
  s.dim = dim_;
  s.count = n_;
  s.phase.assign(2 * s.dofs(), Real(0));
  // Emitter slots start empty: unit mass, 1/m = 0 (no force moves them) until a birth; pinned
  // particles have infinite mass.
  s.mass.assign(n_, Real(1));
  s.invMass.assign(n_, Real(0));
  for (std::size_t i = 0; i < model.particleCount(); ++i) {
    s.mass[i] = Real(model.masses[i]);
    s.invMass[i] = isPinned(i) ? Real(0) : Real(1.0 / model.masses[i]);
  }
  for (std::size_t i = 0; i < model.particleCount(); ++i)
    for (int k = 0; k < dim_; ++k) {
      s.x(i, k) = Real(model.positions[i][k]);
      s.v(i, k) = isPinned(i) ? Real(0) : Real(model.velocities[i][k]);
    }
  // Empty emitter slots wait at rest at their emitter's box corner, not drawn.
  std::size_t slot = model.particleCount();
  for (const Emitter& e : model.emitters)
    for (std::size_t j = 0; j < e.capacity(); ++j, ++slot)
      for (int k = 0; k < dim_; ++k) s.x(slot, k) = Real(e.boxMin[k]);
  s.moving.rebuild(s.invMass);
  return s;
}

template <typename Real>
void System<Real>::accelerations(const State<Real>& s, double t, const Real* x, const Real* v,
                                 Real* a, bool movingOnly) const {
  ++evaluations_;
  const std::size_t n = n_;
  const std::span<const MovingBlocks::Run> runs =
      movingOnly ? stepRuns(s) : std::span(&everySlot_, 1);
  // Non-affine forces accumulate into a, which then holds f_other until the fold below. They
  // skip particles with 1/m = 0 (allPerParticle_), so with movingOnly only the runs need zeros.
  if (!forces_.empty()) {
    for (int k = 0; k < dim_; ++k)
      for (const auto& [begin, end] : runs) std::fill(a + k * n + begin, a + k * n + end, Real(0));
    accumulateAll(t, view(s, x, v), s, a);
  }
  const Real* invm = s.invMass.data();
  const Real c = affine_.c;
  for (int k = 0; k < dim_; ++k) {
    const Real g = affine_.g[k], F = affine_.F[k];
    const Real* vk = v + k * n;
    Real* ak = a + k * n;
    // Gravity is an acceleration: it acts only where 1/m > 0, so pinned particles and empty or
    // settled slots (1/m = 0) get a = 0 with no mask array to stream.
    for (const auto& [begin, end] : runs) {
      if (forces_.empty()) {
        for (std::size_t i = begin; i < end; ++i)
          ak[i] = (invm[i] > 0 ? g : Real(0)) + invm[i] * (F - c * vk[i]);
      } else {
        for (std::size_t i = begin; i < end; ++i)
          ak[i] = (invm[i] > 0 ? g : Real(0)) + invm[i] * (F - c * vk[i] + ak[i]);
      }
    }
  }
}

template <typename Real>
void System<Real>::forces(const State<Real>& s, double t, const Real* x, const Real* v, Real* f,
                          bool withSprings) const {
  ++evaluations_;
  const std::size_t n = n_;
  std::fill(f, f + dim_ * n, Real(0));
  accumulateAll(t, view(s, x, v), s, f, withSprings);
  for (int k = 0; k < dim_; ++k)
    for (std::size_t i = 0; i < n; ++i)
      f[k * n + i] += s.mass[i] * affine_.g[k] + affine_.F[k] - affine_.c * v[k * n + i];
}

template <typename Real>
void System<Real>::jacobians(const State<Real>& s, double t, const Real* x, const Real* v,
                             JacobianTriplets<Real>& out) const {
  out.dfdx.clear();
  out.dfdv.clear();
  const PhaseView<Real> phase = view(s, x, v);
  for (const auto& force : forces_) force->addJacobians(t, phase, out);
  if (affine_.c != Real(0))
    for (std::size_t d = 0; d < dim_ * n_; ++d) out.dfdv.emplace_back(int(d), int(d), -affine_.c);
}

template <typename Real>
void System<Real>::applyConstraints(State<Real>& s) const {
  for (std::size_t j = 0; j < pinned_.size(); ++j)
    for (int k = 0; k < dim_; ++k) {
      s.x(pinned_[j], k) = pinPositions_[j][k];
      s.v(pinned_[j], k) = 0;
    }
  for (const PlaneCollider& plane : colliders_) collide(s, plane);
  for (const SphereCollider& sphere : sphereColliders_) collide(s, sphere);
}

// Contact with a plane as an impulse: project the particle onto the plane, reverse its normal
// velocity scaled by the restitution e, and remove tangential velocity up to mu times the
// normal impulse (Coulomb), never reversing it.
template <typename Real>
void System<Real>::collide(State<Real>& s, const PlaneCollider& plane) const {
  const Vec3T<Real> p = plane.point.cast<Real>();
  const Vec3T<Real> nrm = plane.normal.normalized().cast<Real>();
  const Real e = Real(plane.restitution), mu = Real(plane.friction);
  const Real* x = s.x();
  const Real* invm = s.invMass.data();
  // Only the moving runs can hold a moving particle. Their blocks are first tested without
  // branches (which vectorises) for any moving particle below the plane, with the same
  // expression for d as the response below; most have none (snow: flakes in the air) and are
  // passed over. (freeze marks the runs stale; they are rebuilt on the next runs() call, not
  // under this loop.)
  for (const auto& [begin, end] : s.moving.runs())
    for (std::size_t first = begin; first < end; first += MovingBlocks::kBlock) {
      const std::size_t last = std::min(end, first + MovingBlocks::kBlock);
      int any = 0;
      for (std::size_t i = first; i < last; ++i)
        any |= (invm[i] != 0) & ((loadVec(x, n_, dim_, i) - p).dot(nrm) < 0);
      if (!any) continue;
      for (std::size_t i = first; i < last; ++i) {
        if (invm[i] == 0) continue;  // pinned, empty or settled
        Vec3T<Real> xi = loadVec(s.x(), n_, dim_, i);
        Real d = (xi - p).dot(nrm);
        if (d >= 0) continue;
        if (plane.sticky) {  // lands and stays
          for (int k = 0; k < dim_; ++k) s.x(i, k) = xi[k] - d * nrm[k];
          s.freeze(i);
          continue;
        }
        respond(s, i, xi, d, nrm, e, mu);
      }
    }
}

// The same response about the ball's outward normal at the particle (skipped at the exact
// centre, where it is undefined).
template <typename Real>
void System<Real>::collide(State<Real>& s, const SphereCollider& sphere) const {
  const Vec3T<Real> c = sphere.center.cast<Real>();
  const Real r = Real(sphere.radius), e = Real(sphere.restitution), mu = Real(sphere.friction);
  for (std::size_t i = 0; i < n_; ++i) {
    if (s.invMass[i] == 0) continue;
    const Vec3T<Real> x = loadVec(s.x(), n_, dim_, i);
    const Vec3T<Real> offset = x - c;
    const Real distance = offset.norm();
    if (distance >= r || distance == Real(0)) continue;
    respond(s, i, x, distance - r, Vec3T<Real>(offset / distance), e, mu);
  }
}

template <typename Real>
void System<Real>::respond(State<Real>& s, std::size_t i, Vec3T<Real> x, Real d,
                           const Vec3T<Real>& nrm, Real e, Real mu) const {
  Vec3T<Real> v = loadVec(s.v(), n_, dim_, i);
  x -= d * nrm;
  Real vn = v.dot(nrm);
  if (vn < 0) {
    Vec3T<Real> vt = v - vn * nrm;
    Real vtNorm = vt.norm();
    Real normalImpulse = (1 + e) * -vn;  // per unit mass
    Real scale = vtNorm > 0 ? std::max(Real(0), 1 - mu * normalImpulse / vtNorm) : Real(0);
    v = vt * scale - e * vn * nrm;
  }
  for (int k = 0; k < dim_; ++k) {
    s.x(i, k) = x[k];
    s.v(i, k) = v[k];
  }
}

template <typename Real>
double System<Real>::energy(const State<Real>& s) const {
  double e = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    if (s.invMass[i] == 0) continue;  // pinned, empty or settled: no kinetic or potential part
    for (int k = 0; k < dim_; ++k) {
      double v = s.v(i, k), x = s.x(i, k);
      e += 0.5 * double(s.mass[i]) * v * v - double(s.mass[i]) * double(affine_.g[k]) * x;
    }
  }
  const PhaseView<Real> view_ = view(s, s.x(), s.v());
  for (const auto& force : forces_) e += force->potential(view_);
  return e;
}

template <typename Real>
double System<Real>::kineticEnergy(const State<Real>& s) const {
  double e = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    if (s.invMass[i] == 0) continue;  // as energy(): pinned, empty and settled slots hold none
    for (int k = 0; k < dim_; ++k)
      e += 0.5 * double(s.mass[i]) * double(s.v(i, k)) * double(s.v(i, k));
  }
  return e;
}

template class System<float>;
template class System<double>;

}  // namespace flurry::sim
