// The settled-layer policy: which settled points a frame draws from a cached layer instead of
// one by one. Plain CPU code (no GL); the Renderer draws and keeps the layer.
//
// Every `epoch` seconds of simulated time (View::settledLayer), the settled points that keep their
// look through the whole epoch go into the layer, drawn once under everything else while it
// stays the same. So do those fading through all of it (their fade begun by the epoch's start
// and their death not before its end): their alpha is linear in t over the epoch, so the layer
// is drawn at both ends and mixed by the frame's place in the epoch; over a background, a lone
// point's colour is linear in its alpha, so the mix is the point at that alpha. The set depends
// on the epoch only, never on which frames were drawn before, so a --frame-range render draws
// what the whole clip draws.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/draw_list.h"

namespace flurry::render {

struct SettledLayer {
  std::int64_t key = -1;  // the epoch; -1: no layer
  // The layer's points with their alpha at the epoch's start, in the list's order, and their
  // alpha at its end (empty when none changes).
  std::vector<sim::PointVertex> points;
  std::vector<std::uint8_t> endAlpha;
  float mix = 0;  // the frame's place in the epoch: 0 at its start, towards 1 at its end
  // Per point of the list: 1 where the point is in the layer (not drawn live). Empty: none.
  std::vector<std::uint8_t> inLayer;
  void clear() {
    key = -1;
    points.clear();
    endAlpha.clear();
    mix = 0;
    inLayer.clear();
  }
};

// The layer of `list` (at list.time) for epochs of `epoch` seconds (> 0).
void splitSettled(const sim::DrawList& list, double epoch, SettledLayer& out);

}  // namespace flurry::render
