// Which 64-slot blocks hold a particle that forces move (1/m > 0): the bookkeeping that lets an
// explicit step pass over the rest (snow's emitter ring is mostly settled and empty slots).
// Derived from the inverse masses, so never stored or hashed: rebuilt from them after a
// checkpoint is loaded, and kept up to date as they change.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace flurry::sim {

class MovingBlocks {
 public:
  static constexpr std::size_t kBlock = 64;
  using Run = std::array<std::size_t, 2>;  // slots [begin, end)

  template <typename Real>
  void rebuild(const std::vector<Real>& invMass) {
    n_ = invMass.size();
    perBlock_.assign((n_ + kBlock - 1) / kBlock, 0);
    for (std::size_t i = 0; i < n_; ++i) perBlock_[i / kBlock] += invMass[i] != Real(0);
    stale_ = true;
  }
  // Slot i went from moving (1/m > 0) or not to moving or not.
  void change(std::size_t i, bool before, bool after) {
    if (before == after) return;
    perBlock_[i / kBlock] += after ? 1u : std::uint32_t(-1);
    stale_ = true;
  }
  // Moving particles in each block.
  const std::vector<std::uint32_t>& perBlock() const { return perBlock_; }
  // Ranges of whole blocks, in order, that hold every moving particle. A slot outside them is
  // at rest (v = 0, a = 0: pinned, empty, dead or settled).
  const std::vector<Run>& runs() const;

 private:
  std::size_t n_ = 0;
  std::vector<std::uint32_t> perBlock_;
  mutable std::vector<Run> runs_;  // built on demand from perBlock_
  mutable bool stale_ = true;
};

}  // namespace flurry::sim
