// sim::System: the model compiled for one storage precision. It evaluates forces and
// accelerations for any (t, x, v), which is all the integrators need, and applies the
// constraints (pins, ground planes) after a step. Only what the scene names is built: a scene
// without springs has no spring pass, one with only gravity and drag has no force array at all.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sim/forces.h"
#include "sim/model.h"
#include "sim/parallel.h"
#include "sim/planar.h"
#include "sim/state.h"

namespace flurry::sim {

template <typename Real>
class System {
 public:
  explicit System(const Model& model);

  int dim() const { return dim_; }
  std::size_t count() const { return n_; }
  const std::vector<Real>& mass() const { return mass_; }
  const std::vector<Real>& invMass() const { return invMass_; }  // 0 for pinned particles
  const std::vector<int>& pinned() const { return pinned_; }
  const std::vector<Spring>& springs() const { return springs_; }
  bool isPinned(std::size_t i) const { return pinnedMask_[i] != 0; }

  // Uniform forces affine in v, folded: f = m g + F - c v.
  struct Affine {
    std::array<Real, 3> g{}, F{};
    Real c = 0;
  };
  const Affine& affine() const { return affine_; }
  // True when every force is in the affine fold (no per-particle force objects).
  bool affineOnly() const { return forces_.empty(); }

  State<Real> initialState(const Model& model) const;

  // a = f(t, x, v) / m for free particles and 0 for pinned ones; planar arrays of dim * count.
  // movingOnly: a is computed in movingRuns() only and left as it was elsewhere (when every
  // force skips particles with 1/m = 0; with any other force, a is computed everywhere).
  void accelerations(double t, const Real* x, const Real* v, Real* a,
                     bool movingOnly = false) const;
  // Slot ranges [begin, end) of whole 64-slot blocks, in order, that hold every particle forces
  // move (1/m > 0). A slot outside them is at rest (v = 0, a = 0: pinned, empty, dead or
  // settled), so an explicit step leaves it as it is and may pass it over: snow's emitter ring
  // is mostly settled and empty slots.
  static constexpr std::size_t kMovingBlock = 64;
  const std::vector<std::array<std::size_t, 2>>& movingRuns() const;
  // The slot ranges an explicit step must write: movingRuns() when every force object skips
  // particles with 1/m = 0 (no springs), so that nothing written outside them (a, a predicted
  // velocity) is ever read; else every slot.
  std::span<const std::array<std::size_t, 2>> stepRuns() const;
  // f(t, x, v) in N (the implicit solver works with forces). Particles with 1/m = 0 get the
  // uniform terms only: the per-particle forces skip them (see PhaseView::invMass).
  // withSprings = false leaves out the spring network (the local/global solver takes it).
  void forces(double t, const Real* x, const Real* v, Real* f, bool withSprings = true) const;
  // Symmetric Jacobian parts of every force, the affine damping -c I included.
  void jacobians(double t, const Real* x, const Real* v, JacobianTriplets<Real>& out) const;

  // Constraints after a step: pinned particles back to their pins at rest, then ground planes
  // (a sticky one freezes what it catches, hence non-const).
  void applyConstraints(State<Real>& s);

  // Emission stage: a slot gets a particle of this mass (1/m > 0: forces act on it again), or is
  // frozen (1/m = 0, at rest: empty, dead or settled).
  void setSlot(std::size_t i, Real mass);
  void freeze(State<Real>& s, std::size_t i);

  // Kinetic + gravitational + elastic energy in J (drag and flows are not conservative).
  double energy(const State<Real>& s) const;

  // Force evaluations since construction (for work-precision accounting).
  std::int64_t forceEvaluations() const { return evaluations_; }
  // For fused kernels that evaluate the forces inline.
  void countEvaluation() const { ++evaluations_; }

 private:
  PhaseView<Real> view(const Real* x, const Real* v) const {
    return {x, v, n_, dim_, invMass_.data()};
  }
  std::vector<std::size_t> balancedBounds() const;
  void countMoving(std::size_t i, bool before, bool after);
  void collide(State<Real>& s, const PlaneCollider& plane);
  void collide(State<Real>& s, const SphereCollider& sphere);
  // Particle i at x, penetrating by -d along the unit normal nrm: projected out, then the
  // restitution/friction impulse.
  void respond(State<Real>& s, std::size_t i, Vec3T<Real> x, Real d, const Vec3T<Real>& nrm, Real e,
               Real mu);

  int dim_;
  std::size_t n_;
  std::vector<Real> mass_, invMass_;
  std::vector<std::uint32_t> movingInBlock_;  // particles with 1/m > 0 in each 64-slot block
  mutable std::vector<std::array<std::size_t, 2>> movingRuns_;
  mutable bool runsStale_ = true;
  bool allPerParticle_ = true;                  // every force object skips particles with 1/m = 0
  std::array<std::size_t, 2> everySlot_{0, 0};  // {0, n}: stepRuns() with springs
  std::vector<int> pinned_;
  std::vector<unsigned char> pinnedMask_;
  std::vector<Vec3T<Real>> pinPositions_;
  Affine affine_;
  std::vector<std::unique_ptr<Force<Real>>> forces_;
  std::vector<PlaneCollider> colliders_;
  std::vector<SphereCollider> sphereColliders_;
  std::vector<Spring> springs_;
  mutable std::int64_t evaluations_ = 0;
  std::unique_ptr<ThreadPool> pool_;  // only with model.threads > 1
  void accumulateAll(double t, const PhaseView<Real>& s, Real* f, bool withSprings = true) const;
};

}  // namespace flurry::sim
