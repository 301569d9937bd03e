// sim::State: everything a step changes. Structure of arrays, "planar": component k of particle i
// is at index k * count + i, so each component is one contiguous stream the hot loops vectorise
// over. Positions and velocities share one buffer, the phase vector X = [x; v] of the lecture,
// so the generic integrators treat the whole state as one vector.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace flurry::sim {

template <typename Real>
struct State {
  int dim = 3;
  std::size_t count = 0;
  std::int64_t step = 0;    // steps taken; time = step * dt
  std::vector<Real> phase;  // 2 * dim * count

  // Lifecycle, only for scenes with emitters (empty otherwise): per slot the birth and death
  // times (s), the look drawn at birth (size, brightness, rgb colour), whether it lives; per
  // emitter the particles born so far; trail samples of the emitters that draw trails.
  std::vector<double> birth, death;
  // When the slot's particle came to rest for good (frozen by a sticky collider), +inf while
  // it moves. Derived from the rest of the state, so not part of the determinism hash.
  std::vector<double> settled;
  std::vector<float> size, brightness, colour;
  std::vector<std::uint8_t> alive;
  std::vector<std::int64_t> emitted;
  std::vector<float> trail;

  std::size_t dofs() const { return static_cast<std::size_t>(dim) * count; }
  Real* x() { return phase.data(); }
  Real* v() { return phase.data() + dofs(); }
  const Real* x() const { return phase.data(); }
  const Real* v() const { return phase.data() + dofs(); }
  Real& x(std::size_t i, int k) { return phase[k * count + i]; }
  Real& v(std::size_t i, int k) { return phase[dofs() + k * count + i]; }
  Real x(std::size_t i, int k) const { return phase[k * count + i]; }
  Real v(std::size_t i, int k) const { return phase[dofs() + k * count + i]; }
};

}  // namespace flurry::sim
