// The plain frame between physics and pixels: points and line segments with sizes and colours,
// no graphics library. sim/ fills it from the state; render/ turns it into pixels.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace flurry::sim {

class Simulation;
struct Look;

// A 0..1 colour channel as the 8-bit value the draw list stores (clamped, rounded).
inline std::uint8_t colorByte(double c) {
  return std::uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255));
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
  void clear() {
    points.clear();
    lines.clear();
  }
};

// Appends the particles as points and, when the look asks for it, the springs as segments.
void appendToDrawList(const Simulation& sim, DrawList& out);

}  // namespace flurry::sim
