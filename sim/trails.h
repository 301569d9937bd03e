// The paths of chosen particles (Model::trails, [[trail]] in a scene): samples of their positions
// kept in State::paths, so checkpoints and the determinism hash carry them, and drawn as line
// segments from the particle back through its samples.
//
// A sample is taken every trailSampleSteps(dt) steps. Which samples a trail holds is a function
// of the step count alone, so nothing but the samples themselves is stored:
//  - a trail of `length` seconds is a ring of trailSamples() samples; base sample n (taken at
//    step n * every) sits at n mod K;
//  - a whole-path trail holds the samples at steps j * every * 2^h, j = 0, 1, ..., in order,
//    where h is the smallest number of halvings that keeps them within kWholePathSamples: each
//    time it fills, every other sample is dropped and the spacing doubles. Memory stays bounded
//    for any run length, the path stays whole, only coarser.
// Holds only tables derived from the model, so it is const once built. Scenes without trails
// never build one.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/draw_list.h"
#include "sim/model.h"
#include "sim/state.h"

namespace flurry::sim {

// 120 Hz: four samples a 30 fps frame, so the polyline's corners stay under a pixel on a lecture
// still (the pendulum chain's tip, at up to 6 m/s, moves 5 cm between samples, the arc's chord
// then strays 0.3 mm from it); sampling every step would cost the stiff chain's 1 ms steps 8x the
// memory and segments for no visible change.
inline constexpr double kTrailSampleInterval = 1.0 / 120;  // s
// The most samples a particle's whole path keeps (48 KB); even, so halving keeps step 0.
inline constexpr std::int64_t kWholePathSamples = 4096;
static_assert(kWholePathSamples % 2 == 0);
// The most samples all trails together may keep: 120 MB in the state, 320 MB in each draw list.
inline constexpr double kMaxTrailSamples = 1e7;

// Steps between samples: the whole number nearest kTrailSampleInterval / dt, at least 1.
std::int64_t trailSampleSteps(double dt);
// Samples each particle of `trail` keeps at step dt: for a length L, enough that the oldest is
// at least L old (ceil(L / (every dt)) + 1); for a whole path, kWholePathSamples.
std::int64_t trailSamples(const Trail& trail, double dt);
// Samples all the model's trails keep, in double so that no count overflows.
double trailSampleCount(const Model& model);

template <typename Real>
class Trails {
 public:
  explicit Trails(const Model& model);
  // Sizes State::paths and takes the sample of the state's current step.
  void start(State<Real>& state) const;
  // After each step: the sample of this step, when one is due.
  void sample(State<Real>& state) const;
  // Per trail particle, the segment from it to its newest sample and on through the older ones;
  // a trail of length L fades linearly from its colour's alpha at the particle to 0 at age L
  // (the last segment cut there), a whole path keeps its alpha.
  void appendLines(const State<Real>& state, DrawList& out) const;

 private:
  // The samples trail t holds at a step, newest first, as (slot in the particle's block, step
  // taken).
  struct Sample {
    std::int64_t slot, step;
  };
  void samplesHeld(std::size_t t, std::int64_t step, std::vector<Sample>& out) const;
  void store(State<Real>& s, std::size_t t, std::int64_t slot) const;
  void halve(State<Real>& s, std::size_t t) const;

  const Model& model_;
  std::int64_t every_ = 1;             // steps between samples
  std::vector<std::int64_t> samples_;  // per trail, samples a particle keeps
  std::vector<std::size_t> offset_;    // per trail, its first float in State::paths
  std::size_t floats_ = 0;             // in State::paths
  std::vector<unsigned char> pinned_;  // per initial particle: drawn in the pinned colour
};

}  // namespace flurry::sim
