// Births, deaths and bursts of emitted particles, and how they look over their life (snow's
// fade, a spark's white-hot start and trail). Acts on State after the constraints: the "age and
// emit" stage of the step. Holds only tables derived from the model (which slots belong to which
// emitter), so it is const once built. Scenes without emitters never build one.
#pragma once

#include <vector>

#include "base/error.h"
#include "sim/draw_list.h"
#include "sim/model.h"
#include "sim/state.h"

namespace flurry::sim {

template <typename Real>
class Lifecycle {
 public:
  explicit Lifecycle(const Model& model);
  // Sizes the state's lifecycle arrays and makes the births due at t = 0.
  void start(State<Real>& state) const;

  // At time t: particles past their lifetime die (bursting into their pool first), particles
  // due are born, trails take a sample.
  void ageAndEmit(State<Real>& state, double t) const;

  // What a state read from outside (a checkpoint) must hold for this model at time t, beyond
  // checkStateValues: each emitter's birth count is the one due by t (a pool's is any count:
  // its births follow bursts), and the scene's own particles are alive. BadInput saying which.
  Status checkState(const State<Real>& state, double t) const;

  // Points for the living (emitted ones with their own size, colour, heat and fade) and trail
  // segments, fading towards their tails; for the settled ones without trails, the facts of
  // their look over the rest of their life (DrawList::settled), whatever the renderer caches.
  void appendPoints(const State<Real>& state, double t, DrawList& out) const;

 private:
  void spawn(State<Real>& state, std::size_t e, std::int64_t k, double t, const Vec3* at = nullptr,
             const Vec3* atVelocity = nullptr, const float* colour = nullptr,
             const std::size_t* parentSlot = nullptr) const;
  void burst(State<Real>& state, std::size_t slot, double t) const;
  // The births of emitter e due by time t, given `emitted` so far (a pool's: `emitted`).
  std::int64_t dueBy(std::size_t e, std::int64_t emitted, double t) const;
  std::size_t slotOf(std::size_t e, std::int64_t k) const {
    return base_[e] + std::size_t(k % std::int64_t(model_.emitters[e].capacity()));
  }

  const Model& model_;
  std::vector<int> emitterOf_;            // per slot, -1 for the initial particles
  std::vector<std::size_t> base_;         // first slot of each emitter
  std::vector<std::size_t> trailOffset_;  // per emitter, into state.trail (dim floats a sample)
  std::size_t trailSize_ = 0;             // floats in state.trail
};

}  // namespace flurry::sim
