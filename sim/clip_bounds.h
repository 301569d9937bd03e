// Where a clip's drawn points go: the box around them at every frame time, found by simulating
// the clip once (a pre-pass). A camera fitted to it holds the subject through the whole clip,
// where a fit to the starting positions loses a thrown particle within half a second.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "sim/draw_list.h"
#include "sim/model.h"

namespace flurry::sim {

class Simulation;

struct Box {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  bool empty() const { return (lo.array() > hi.array()).any(); }
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    if (!b.empty()) add(b.lo), add(b.hi);
  }
};

struct ClipBounds {
  Box all;                 // every point of every frame
  std::vector<Box> frame;  // per frame (empty: nothing drawn)
  bool stopped = false;    // `stop` said so before the last frame
};

// The box around the points and line vertices `simulation` draws now (`scratch` is reused for
// its draw list): the render's preparation pass (pipeline/clip_preparation.h) and `flurry bake`
// box their frames with it.
Box drawnBox(const Simulation& simulation, DrawList& scratch);

}  // namespace flurry::sim
