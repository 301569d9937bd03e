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

// A filled triangle's corner: a position and the colour there (shaded already; render/ only
// interpolates it across the face).
using TriangleVertex = LineVertex;

// A point whose particle has come to rest for good (settled on a sticky collider), and what its
// look will do from now on: facts for the renderer, which may cache such points in a layer
// (render/settled_layer.h). Its colour stays what points[point] holds once it is past its
// white-hot start (birth + hot * (death - birth)); its alpha is fades[fade].alpha until
// `fade` seconds before its death, then falls linearly to 0 at its death.
struct SettledPoint {
  std::uint32_t point;           // index into DrawList::points
  std::uint32_t fade;            // index into DrawList::fades
  double settled, birth, death;  // s
};
struct Fade {
  double hot = 0;    // fraction of the life spent white-hot
  double fade = 0;   // s of fading before death; 0: none
  double alpha = 1;  // alpha before fading
};

struct DrawList {
  double time = 0;  // s, the simulated time of the state drawn
  std::vector<PointVertex> points;
  std::vector<LineVertex> lines;          // two vertices per segment
  std::vector<TriangleVertex> triangles;  // three per triangle, drawn under the lines
  std::vector<SettledPoint> settled;      // the points of settled particles without trails
  std::vector<Fade> fades;                // one per emitter, for `settled`
  void clear() {
    time = 0;
    points.clear();
    lines.clear();
    triangles.clear();
    settled.clear();
    fades.clear();
  }
};

}  // namespace flurry::sim
