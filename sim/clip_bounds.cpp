#include "sim/clip_bounds.h"

#include "sim/draw.h"
#include "sim/simulation.h"

namespace flurry::sim {

Box drawnBox(const Simulation& simulation, DrawList& scratch) {
  scratch.clear();
  appendToDrawList(simulation, scratch);
  Box box;
  for (const PointVertex& p : scratch.points) box.add(Vec3(p.x, p.y, p.z));
  for (const LineVertex& v : scratch.lines) box.add(Vec3(v.x, v.y, v.z));
  return box;
}

}  // namespace flurry::sim
