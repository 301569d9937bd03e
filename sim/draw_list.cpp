#include "sim/draw_list.h"

#include <algorithm>
#include <cmath>

#include "sim/simulation.h"

namespace flurry::sim {

void appendToDrawList(const Simulation& sim, DrawList& out) {
  const Look& look = sim.model().look;
  if (look.showParticles) sim.appendPoints(out);
  if (look.showSprings && !sim.model().springs.empty()) {
    const std::size_t n = sim.particleCount();
    thread_local std::vector<float> xyz;
    xyz.resize(3 * n);
    sim.positionsXyz(xyz.data());
    const std::uint8_t r = colorByte(look.springColor[0]), g = colorByte(look.springColor[1]),
                       b = colorByte(look.springColor[2]), a = colorByte(look.springColor[3]);
    for (const Spring& s : sim.model().springs) {
      out.lines.push_back({xyz[3 * s.a], xyz[3 * s.a + 1], xyz[3 * s.a + 2], r, g, b, a});
      out.lines.push_back({xyz[3 * s.b], xyz[3 * s.b + 1], xyz[3 * s.b + 2], r, g, b, a});
    }
  }
}

}  // namespace flurry::sim
