#include "render/settled_layer.h"

#include <algorithm>
#include <cmath>

namespace flurry::render {

void splitSettled(const sim::DrawList& list, double epoch, SettledLayer& out) {
  out.clear();
  const double t = list.time;
  const double index = std::floor(t / epoch + 1e-9);
  const double begin = index * epoch, end = begin + epoch;
  out.key = std::int64_t(index);
  out.mix = float(std::clamp((t - begin) / epoch, 0.0, 1.0));
  if (list.settled.empty()) return;
  out.inLayer.assign(list.points.size(), 0);
  bool changes = false;
  for (const sim::SettledPoint& s : list.settled) {
    const sim::Fade& f = list.fades[s.fade];
    // Settled by the epoch's start and past its white-hot start by then.
    const double life = std::max(1e-9, s.death - s.birth);
    const bool layerable = s.settled <= begin && (f.hot <= 0 || (begin - s.birth) / life >= f.hot);
    if (!layerable) continue;
    const bool unchanging = f.fade <= 0 || s.death - f.fade >= end;
    const bool linear = !unchanging && s.death - f.fade <= begin && s.death >= end;
    if (!unchanging && !linear) continue;
    sim::PointVertex p = list.points[s.point];
    std::uint8_t a1 = p.a;
    if (linear) {
      p.a = sim::colorByte(f.alpha * ((s.death - begin) / f.fade));
      a1 = sim::colorByte(f.alpha * ((s.death - end) / f.fade));
    }
    changes = changes || a1 != p.a;
    out.points.push_back(p);
    out.endAlpha.push_back(a1);
    out.inLayer[s.point] = 1;
  }
  if (!changes) out.endAlpha.clear();  // no settled point changes this epoch: one layer
}

}  // namespace flurry::render
