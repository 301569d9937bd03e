// Forces that act per particle or per particle pair. Each adds its contribution to a planar force
// array f (component k of particle i at f[k * n + i]) and, for the implicit solver, the
// symmetric parts of its Jacobians df/dx and df/dv.
//
// Uniform forces that are affine in v (gravity, constant wind, wind drag, linear drag) are not
// here: System folds them into one term, a = g + (F - c v) / m, evaluated in the same pass that
// divides by mass. Most scenes have only those, and the fold makes their step a single stream
// over memory.
#pragma once

#include <Eigen/Sparse>
#include <cstddef>
#include <memory>
#include <vector>

#include "sim/model.h"

namespace flurry::sim {

template <typename Real>
struct PhaseView {
  const Real* x;  // planar positions
  const Real* v;  // planar velocities
  std::size_t n;  // particles
  int dim;
  // Inverse masses, or null. Where given, per-particle forces skip the particles with 1/m = 0
  // (pinned, and emitter slots that are empty or settled) and leave their entries of f as they
  // are: no force moves such a particle (System gives it a = 0 whatever f holds) and the implicit
  // solvers fix its degrees of freedom. In the snow scene that is about 2/3 of the slots.
  const Real* invMass = nullptr;
  bool skips(std::size_t i) const { return invMass && invMass[i] == Real(0); }
};

// Jacobian entries by degree of freedom (k * n + i); duplicates are summed on assembly.
template <typename Real>
struct JacobianTriplets {
  std::vector<Eigen::Triplet<Real>> dfdx, dfdv;
};

template <typename Real>
class Force {
 public:
  virtual ~Force() = default;
  virtual void accumulate(double t, const PhaseView<Real>& s, Real* f) const = 0;
  // Forces where each particle's force depends on that particle alone can be evaluated over
  // index ranges on several threads (System splits them); the others run whole, on one.
  virtual bool perParticle() const { return false; }
  virtual void accumulateRange(double t, const PhaseView<Real>& s, Real* f, std::size_t,
                               std::size_t) const {
    accumulate(t, s, f);
  }
  // Symmetric parts only, so the implicit system stays symmetric for conjugate gradients.
  // A force whose Jacobian is not symmetric (flow fields) adds nothing and is treated explicitly.
  virtual void addJacobians(double /*t*/, const PhaseView<Real>& /*s*/,
                            JacobianTriplets<Real>& /*out*/) const {}
  // Potential energy in J, for conservative forces; 0 for the others.
  virtual double potential(const PhaseView<Real>& /*s*/) const { return 0.0; }
};

// A force where each particle's force depends on that particle alone: it only evaluates index
// ranges, which System may spread over threads.
template <typename Real>
class PerParticleForce : public Force<Real> {
 public:
  void accumulate(double t, const PhaseView<Real>& s, Real* f) const final {
    this->accumulateRange(t, s, f, 0, s.n);
  }
  bool perParticle() const final { return true; }
};

// The Force object of each kind that is not folded into System's affine term. One overload per
// kind: System's visit over ForceSpec names every affine kind and sends the rest here, so a new
// kind with neither a fold nor an overload does not compile.
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const QuadraticDrag& spec, const Model& model);
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const Vortex& spec, const Model& model);
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const Turbulence& spec, const Model& model);
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const PenaltyWall& spec, const Model& model);
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const PenaltySphere& spec, const Model& model);
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const Aerodynamic& spec, const Model& model);

// All springs of the scene as one force, so the pass over them is one loop.
template <typename Real>
std::unique_ptr<Force<Real>> makeSpringNetwork(const std::vector<Spring>& springs);

// The air velocity u(x, t) of a flow-field force; for tests and tools.
Vec3 flowVelocity(const Vortex& spec, const Model& model, const Vec3& x, double t);
Vec3 flowVelocity(const Turbulence& spec, const Model& model, const Vec3& x, double t);

}  // namespace flurry::sim
