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

ClipBounds clipBounds(const Model& model, double start, double fps, std::int64_t frames,
                      const std::function<bool()>& stop) {
  ClipBounds out;
  auto simulation = Simulation::create(model);
  DrawList list;
  for (std::int64_t f = 0; f < frames; ++f) {
    if (stop && stop()) {
      out.stopped = true;
      return out;
    }
    const std::int64_t target = stepAtOrBefore(start + double(f) / fps, model.dt);
    if (Status reached = simulation->advanceTo(target, stop); !reached) {
      out.stopped = reached.error().kind == ErrorKind::Interrupted;
      return out;  // a blow-up: the bounds so far (the feed reports it)
    }
    const Box box = drawnBox(*simulation, list);
    out.frame.push_back(box);
    out.all.add(box);
  }
  return out;
}

}  // namespace flurry::sim
