#include "sim/draw.h"

#include <algorithm>
#include <cmath>

#include "sim/simulation.h"

namespace flurry::sim {

Eigen::Vector4d strainColor(const Look& look, double strain) {
  const double t = std::clamp(strain / look.strainScale, -1.0, 1.0);
  const Eigen::Vector4d& towards = t > 0 ? kStretchColor : kCompressColor;
  Eigen::Vector4d c = look.springColor + std::abs(t) * (towards - look.springColor);
  c[3] = look.springColor[3];  // strain changes the hue, not the opacity
  return c;
}

void appendToDrawList(const Simulation& sim, DrawList& out) {
  const Look& look = sim.model().look;
  out.time = sim.time();
  if (look.showParticles) sim.appendPoints(out);
  if (look.showSprings && !sim.model().springs.empty()) {
    const std::size_t n = sim.particleCount();
    thread_local std::vector<float> xyz;
    xyz.resize(3 * n);
    sim.positionsXyz(xyz.data());
    for (const Spring& s : sim.model().springs) {
      const float* pa = &xyz[3 * s.a];
      const float* pb = &xyz[3 * s.b];
      Eigen::Vector4d c = look.springColor;
      if (look.springStrainColors && s.rest > 0) {
        const double length = std::sqrt(double(pa[0] - pb[0]) * (pa[0] - pb[0]) +
                                        double(pa[1] - pb[1]) * (pa[1] - pb[1]) +
                                        double(pa[2] - pb[2]) * (pa[2] - pb[2]));
        c = strainColor(look, (length - s.rest) / s.rest);
      }
      const std::uint8_t r = colorByte(c[0]), g = colorByte(c[1]), b = colorByte(c[2]),
                         a = colorByte(c[3]);
      out.lines.push_back({pa[0], pa[1], pa[2], r, g, b, a});
      out.lines.push_back({pb[0], pb[1], pb[2], r, g, b, a});
    }
  }
}

}  // namespace flurry::sim
