#include "sim/memory.h"

#include <sstream>
#include <utility>

#include "sim/draw_list.h"
#include "sim/method.h"
#include "sim/trails.h"

namespace flurry::sim {
namespace {

constexpr double kImplicitBytesPerSpring = 300;

// Per slot: the phase vector (x, v), mass and 1/m in the state; the model's initial position,
// velocity and mass (held by the caller's Model and the simulation's copy); the emitters'
// bookkeeping (birth, death, settled, size, brightness, colour, alive, emitted, owner).
double perSlot(const Model& m, double real) {
  const double dim = m.dimension;
  const double state = 2 * dim * real + 2 * real;
  const double scratch = methodTraits(m.method).scratchVectors * 2 * dim * real;
  const double bookkeeping = 3 * 8 + 3 * 4 + 1 + 8 + 4;
  return state + scratch + bookkeeping;
}

double perInitialParticle() {
  return 2 * double(2 * sizeof(Vec3) + sizeof(double));  // two Models' x, v and mass
}

// A spring in two Models, and with implicit_euler its share of the Jacobian's triplets and the
// CG system: 300 B a spring measured (peak RSS of `flurry sim` on a 100^3 grid with 2.97e6
// structural springs, implicit_euler against symplectic_euler: 1548 MB against 654 MB).
double perSpring(const Model& m) {
  double bytes = 2 * double(sizeof(Spring));
  if (m.method == Method::ImplicitEuler) bytes += kImplicitBytesPerSpring;
  return bytes;
}

}  // namespace

MemoryEstimate estimateMemory(const Model& m, int drawLists) {
  const double real = m.precision == Precision::Float ? 4 : 8;
  double slots = double(m.particleCount()), trailSamples = 0;
  for (const Emitter& e : m.emitters) {
    slots += double(e.capacity());
    trailSamples += double(e.capacity()) * double(e.trail);
  }
  trailSamples += trailSampleCount(m);  // the [[trail]]s' paths
  const double springs = double(m.springs.size());
  MemoryEstimate out;
  out.particles = slots * perSlot(m, real) + double(m.particleCount()) * perInitialParticle();
  out.springs = springs * perSpring(m);
  out.trails = trailSamples * 3 * sizeof(float);
  // A draw list: a point per slot (and its settled entry), a line per spring, and a segment
  // (two vertices) per trail sample.
  const double list = slots * double(sizeof(PointVertex) + sizeof(SettledPoint)) +
                      springs * 2 * double(sizeof(LineVertex)) +
                      trailSamples * 2 * double(sizeof(LineVertex));
  out.drawLists = drawLists * list;
  return out;
}

std::string MemoryEstimate::largest() const {
  const std::pair<double, const char*> parts[] = {{particles, "the particles"},
                                                  {springs, "the springs"},
                                                  {trails, "the trails"},
                                                  {drawLists, "the draw lists"}};
  const auto* best = &parts[0];
  for (const auto& p : parts)
    if (p.first > best->first) best = &p;
  std::ostringstream out;
  out.precision(best->first >= 1e11 ? 3 : 2);  // "167 GB", not "1.7e+02 GB"
  out << "most of it " << best->second << ", " << best->first / 1e9 << " GB";
  return out.str();
}

}  // namespace flurry::sim
