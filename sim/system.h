// sim::System: the model compiled for one storage precision, immutable once built. It evaluates
// forces and accelerations for any (t, x, v) with a state's masses, which is all the integrators
// need, and applies the constraints (pins, ground planes) to a state after a step. Only what the
// scene names is built: a scene without springs has no spring pass, one with only gravity and drag
// has no force array at all.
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
  // The state gives the masses (x and v may be an integrator's stage values). movingOnly: a is
  // computed in stepRuns(s) only and left as it was elsewhere (when every force skips particles
  // with 1/m = 0; with any other force, a is computed everywhere).
  void accelerations(const State<Real>& s, double t, const Real* x, const Real* v, Real* a,
                     bool movingOnly = false) const;
  // The slot ranges an explicit step must write: s.moving.runs() when every force object skips
  // particles with 1/m = 0 (no springs), so that nothing written outside them (a, a predicted
  // velocity) is ever read; else every slot.
  std::span<const MovingBlocks::Run> stepRuns(const State<Real>& s) const;
  // f(t, x, v) in N (the implicit solver works with forces). Particles with 1/m = 0 get the
  // uniform terms only: the per-particle forces skip them (see PhaseView::invMass).
  // withSprings = false leaves out the spring network (the local/global solver takes it).
  void forces(const State<Real>& s, double t, const Real* x, const Real* v, Real* f,
              bool withSprings = true) const;
  // Symmetric Jacobian parts of every force, the affine damping -c I included.
  void jacobians(const State<Real>& s, double t, const Real* x, const Real* v,
                 JacobianTriplets<Real>& out) const;

  // Constraints after a step: pinned particles back to their pins at rest, then ground planes
  // (a sticky one freezes what it catches).
  void applyConstraints(State<Real>& s) const;

  // Kinetic + gravitational + elastic energy in J (drag and flows are not conservative).
  double energy(const State<Real>& s) const;
  // Its kinetic part alone, J.
  double kineticEnergy(const State<Real>& s) const;

  // Force evaluations since construction (for work-precision accounting).
  std::int64_t forceEvaluations() const { return evaluations_; }
  // For fused kernels that evaluate the forces inline.
  void countEvaluation() const { ++evaluations_; }

 private:
  PhaseView<Real> view(const State<Real>& s, const Real* x, const Real* v) const {
    return {x, v, n_, dim_, s.invMass.data()};
  }
  std::vector<std::size_t> balancedBounds(const State<Real>& s) const;
  void collide(State<Real>& s, const PlaneCollider& plane) const;
  void collide(State<Real>& s, const SphereCollider& sphere) const;
  // Particle i at x, penetrating by -d along the unit normal nrm: projected out, then the
  // restitution/friction impulse.
  void respond(State<Real>& s, std::size_t i, Vec3T<Real> x, Real d, const Vec3T<Real>& nrm, Real e,
               Real mu) const;
  void accumulateAll(double t, const PhaseView<Real>& s, const State<Real>& state, Real* f,
                     bool withSprings = true) const;

  int dim_;
  std::size_t n_;
  bool allPerParticle_ = true;         // every force object skips particles with 1/m = 0
  MovingBlocks::Run everySlot_{0, 0};  // {0, n}: stepRuns() with springs
  std::vector<int> pinned_;
  std::vector<unsigned char> pinnedMask_;
  std::vector<Vec3T<Real>> pinPositions_;
  Affine affine_;
  std::vector<std::unique_ptr<Force<Real>>> forces_;
  std::vector<PlaneCollider> colliders_;
  std::vector<SphereCollider> sphereColliders_;
  std::vector<Spring> springs_;
  // Work done, not state: counted for work-precision accounting.
  mutable std::int64_t evaluations_ = 0;
  std::unique_ptr<ThreadPool> pool_;  // only with model.threads > 1
};

}  // namespace flurry::sim
