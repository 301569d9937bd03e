// The plain frame between physics and pixels: points and line segments with sizes and colours,
// no graphics library. sim/ fills it from the state; render/ turns it into pixels.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace flurry::sim {

// A 0..1 colour channel as the 8-bit value the draw list stores (clamped, rounded half up).
// Adding 0.5 and truncating, not std::lround: that is a libm call, four per particle per frame
// (~1% of a snow render's CPU). NaN maps to 0.
inline std::uint8_t colorByte(double c) {
  const double v = c > 0 ? (c < 1 ? c : 1.0) * 255 : 0.0;
  return std::uint8_t(int(v + 0.5));
}

struct PointVertex {
  float x, y, z;
  float size;  // diameter in world units (m)
  std::uint8_t r, g, b, a;
};
static_assert(sizeof(PointVertex) == 20);

struct LineVertex {
  float x, y, z;
  std::uint8_t r, g, b, a;
};
static_assert(sizeof(LineVertex) == 16);

struct DrawList {
  std::vector<PointVertex> points;
  std::vector<LineVertex> lines;  // two vertices per segment
  // Particles that do not change during the current epoch (Look::settledLayer): drawn first,
  // under everything else, into a layer the renderer keeps while they and the camera stay the
  // same. settledKey: the epoch they belong to; -1: no layer.
  std::vector<PointVertex> settledPoints;
  std::int64_t settledKey = -1;
  // Settled particles may also fade through the whole epoch, their alpha falling linearly from
  // the epoch's start to its end: settledPoints then holds their alpha at the start, and
  // settledEndAlpha (one per settled point; empty when none fades) the alpha at the end. The
  // renderer draws the layer at both ends and mixes them by settledMix, the frame's place in
  // the epoch (0 at its start): over a background, a lone particle's colour is linear in its
  // alpha, so the mix is the particle at that alpha.
  std::vector<std::uint8_t> settledEndAlpha;
  float settledMix = 0;
  void clear() {
    points.clear();
    lines.clear();
    settledPoints.clear();
    settledKey = -1;
    settledEndAlpha.clear();
    settledMix = 0;
  }
};

}  // namespace flurry::sim
