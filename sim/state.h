// sim::State: everything a step reads and changes, and nothing else; the model and the system
// built from it stay const. Structure of arrays, "planar": component k of particle i is at index
// k * count + i, so each component is one contiguous stream the hot loops vectorise over.
// Positions and velocities share one buffer, the phase vector X = [x; v] of the lecture, so the
// generic integrators treat the whole state as one vector. A checkpoint (sim/checkpoint.h) is
// these arrays, and the determinism hash covers all of them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/moving_blocks.h"

namespace flurry::sim {

template <typename Real>
struct State {
  int dim = 3;
  std::size_t count = 0;
  std::int64_t step = 0;    // steps taken; time = step * dt
  std::vector<Real> phase;  // 2 * dim * count

  // Per slot, kg and 1/kg. 1/m = 0 where no force moves the particle: pinned, or an emitter slot
  // that is empty, dead or settled. Births draw a mass; sticky contact and death freeze a slot.
  std::vector<Real> mass, invMass;

  // Lifecycle, only for scenes with emitters (empty otherwise): per slot the birth and death
  // times (s), when its particle came to rest for good (frozen by a sticky collider; +inf while
  // it moves), the look drawn at birth (size, brightness, rgb colour), whether it lives; per
  // emitter the particles born so far; trail samples of the emitters that draw trails.
  std::vector<double> birth, death, settled;
  std::vector<float> size, brightness, colour;
  std::vector<std::uint8_t> alive;
  std::vector<std::int64_t> emitted;
  std::vector<float> trail;

  // Samples of the [[trail]] particles' paths (sim/trails.h), xyz floats, only for scenes with
  // trails (empty otherwise, which leaves the hash of a scene without them as it was).
  std::vector<float> paths;

  // Derived from invMass (not stored, not hashed): kept up to date by setMass and freeze.
  MovingBlocks moving;

  std::size_t dofs() const { return static_cast<std::size_t>(dim) * count; }
  Real* x() { return phase.data(); }
  Real* v() { return phase.data() + dofs(); }
  const Real* x() const { return phase.data(); }
  const Real* v() const { return phase.data() + dofs(); }
  Real& x(std::size_t i, int k) { return phase[k * count + i]; }
  Real& v(std::size_t i, int k) { return phase[dofs() + k * count + i]; }
  Real x(std::size_t i, int k) const { return phase[k * count + i]; }
  Real v(std::size_t i, int k) const { return phase[dofs() + k * count + i]; }

  // Slot i gets a particle of this mass (1/m > 0: forces act on it again), or, with mass 0,
  // none.
  void setMass(std::size_t i, Real m) {
    const bool before = invMass[i] != Real(0);
    mass[i] = m;
    invMass[i] = m > 0 ? Real(1) / m : Real(0);
    moving.change(i, before, invMass[i] != Real(0));
  }
  // Slot i stops for good (1/m = 0, at rest): dead, or settled on a sticky collider. Its mass
  // is kept (the settled layer and energy read it).
  void freeze(std::size_t i) {
    moving.change(i, invMass[i] != Real(0), false);
    invMass[i] = 0;
    for (int k = 0; k < dim; ++k) v(i, k) = 0;
  }
};

}  // namespace flurry::sim
