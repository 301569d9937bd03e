// The [[emitter]] tables: steady and scheduled emitters, the pools their bursts fill, and the
// sizing of every emitter's slots before anything is allocated. Keys: docs/scene-format.md.
#include "scene/scene_emitters.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace flurry::scene::detail {
namespace {

// The pool an emitter bursts into, by name, and where that was written; resolved once all the
// emitters are read (a burst may name a later one). A null `at`: the emitter does not burst.
struct BurstRequest {
  std::string pool;
  const toml::node* at = nullptr;
};

// Gathered while the emitters are read: the slots of the steady and scheduled ones so far, and
// one burst request per emitter, in order.
struct EmitterTally {
  std::size_t slots = 0;
  std::vector<BurstRequest> bursts;
  std::vector<toml::source_region> tables;  // each emitter's [[emitter]] table, for errors
};

// The most slots all emitters together may hold (about 2 GB of state).
constexpr double kMaxSlots = 2e7;

void readTimes(TableReader& r, sim::Emitter& e) {
  const toml::node* times = r.node("times");
  if (!times) return;
  const toml::array* a = times->as_array();
  if (!a || a->empty()) fail(*times, r.where("'times' must be a non-empty array of times in s"));
  for (const toml::node& t : *a) {
    std::optional<double> v = t.value<double>();
    if (!t.is_number() || !v || *v < 0 || (!e.times.empty() && *v < e.times.back()))
      fail(t, r.where("'times' must be ascending numbers >= 0 (s)"));
    e.times.push_back(*v);
  }
  if (e.rate > 0) fail(*times, r.where("give 'rate' or 'times', not both"));
}

// Capacity is rate x lifetime slots: refuse what would not fit before allocating anything.
double checkedCapacity(TableReader& r, const sim::Emitter& e, const toml::node* rateNode,
                       std::size_t slots) {
  const double capacity =
      e.times.empty() ? std::ceil(e.rate * e.lifetime) + 1 : double(e.times.size());
  if (capacity + double(slots) > kMaxSlots)
    fail(rateNode ? *rateNode : *r.node("lifetime"),
         r.where("rate x lifetime = " + format(capacity) +
                 " particles alive at once; at most 2e7 in all (about 2 GB); "
                 "lower the rate or the lifetime"));
  return capacity;
}

// Where and how particles are born: the box, the velocity and the mass.
void readBirth(TableReader& r, sim::Emitter& e, int d) {
  e.start = r.number("start", 0.0, 0, kInf, false, "s");
  e.boxMin = r.vector("box_min", Vec3::Zero(), d, "m");
  e.boxMax = r.vector("box_max", e.boxMin, d, "m");
  for (int k = 0; k < d; ++k)
    if (e.boxMax[k] < e.boxMin[k])
      fail(*r.node("box_max"), r.where("'box_max' must be >= 'box_min'"));
  e.velocity = r.vector("velocity", Vec3::Zero(), d, "m/s");
  e.velocityJitter = r.number("velocity_jitter", 0.0, 0, kInf, false, "m/s");
  e.massMin = r.number("mass_min", 1e-3, 0, kInf, true, "kg");
  e.massMax = r.number("mass_max", e.massMin, e.massMin, kInf, false, "kg");
}

void readColors(TableReader& r, sim::Emitter& e) {
  const toml::node* colors = r.node("colors");
  if (!colors) return;
  const toml::array* a = colors->as_array();
  const std::string expect = "'colors' must be an array of [r, g, b] colours, each 0 to 1";
  if (!a || a->empty()) fail(*colors, r.where(expect));
  for (const toml::node& c : *a) {
    const toml::array* rgb = c.as_array();
    if (!rgb || rgb->size() != 3) fail(c, r.where(expect));
    Eigen::Vector3d col;
    for (int k = 0; k < 3; ++k) {
      std::optional<double> v = rgb->get(std::size_t(k))->value<double>();
      if (!v || *v < 0 || *v > 1) fail(c, r.where(expect));
      col[k] = *v;
    }
    e.colors.push_back(col);
  }
}

// How particles are drawn: size, brightness, palette, the white-hot start and the trail.
void readLook(TableReader& r, sim::Emitter& e, const sim::Look& look) {
  e.sizeMin = r.number("size_min", look.pointSize, 0, kInf, true, "m");
  e.sizeMax = r.number("size_max", e.sizeMin, e.sizeMin, kInf, false, "m");
  e.brightnessMin = r.number("brightness_min", 1.0, 0, 1, false, "1");
  e.brightnessMax = r.number("brightness_max", e.brightnessMin, e.brightnessMin, 1, false, "1");
  readColors(r, e);
  e.hot = r.number("hot", 0.0, 0, 1, false, "fraction of life");
  e.trail = int(r.integer("trail", 0, 0, 64));
}

// A dying particle's burst into a pool: the pool's name is resolved once all emitters are read.
BurstRequest readBurst(TableReader& r, sim::Emitter& e) {
  const toml::node* b = r.node("burst");
  if (!b) return {};
  if (!b->is_string())
    fail(*b, r.where("'burst' must be the name of another [[emitter]] (a pool)"));
  e.burstCount = int(r.integer("burst_count", std::nullopt, 1, 100000));
  e.burstSpeedMin = r.number("burst_speed_min", 0.0, 0, kInf, false, "m/s");
  e.burstSpeedMax =
      r.number("burst_speed_max", e.burstSpeedMin, e.burstSpeedMin, kInf, false, "m/s");
  e.burstProbability = r.number("burst_probability", 1.0, 0, 1, false, "1");
  return {*b->value<std::string>(), b};
}

sim::Emitter readEmitter(TableReader& r, const sim::Model& m, EmitterTally& tally) {
  tally.tables.push_back(r.table().source());
  sim::Emitter e;
  e.name = "emitter " + std::to_string(m.emitters.size() + 1);
  if (const toml::node* name = r.node("name")) {
    if (!name->is_string()) fail(*name, r.where("'name' must be a string"));
    e.name = *name->value<std::string>();
  }
  const toml::node* rateNode = r.node("rate");
  e.rate = r.number("rate", 0.0, 0, 1e9, false, "particles/s");
  readTimes(r, e);
  e.lifetime = r.number("lifetime", std::nullopt, 0, kInf, true, "s");
  e.lifetimeMin = r.number("lifetime_min", e.lifetime, 0, e.lifetime, true, "s");
  const double capacity = checkedCapacity(r, e, rateNode, tally.slots);
  e.fade = r.number("fade", std::min(1.0, e.lifetimeMin), 0, e.lifetimeMin, false, "s");
  readBirth(r, e, m.dimension);
  readLook(r, e, m.look);
  tally.bursts.push_back(readBurst(r, e));
  if (!e.isPool()) tally.slots += std::size_t(capacity);
  return e;
}

// Each burst names another emitter, and that one is a pool: it has neither rate nor times.
void resolveBursts(sim::Model& m, const std::vector<BurstRequest>& bursts) {
  for (std::size_t i = 0; i < m.emitters.size(); ++i) {
    const auto& [name, node] = bursts[i];
    if (!node) continue;
    int target = -1;
    for (std::size_t j = 0; j < m.emitters.size(); ++j)
      if (m.emitters[j].name == name) target = int(j);
    if (target < 0 || !m.emitters[std::size_t(target)].isPool() || target == int(i))
      fail(*node, "'burst' = \"" + name +
                      "\" must name another [[emitter]] with neither rate "
                      "nor times (a pool only bursts fill)");
    m.emitters[i].burstInto = target;
  }
}

// The most particles of pool `j` alive at once: from each source, the most bursts within one
// pool lifetime (scheduled bursts overlapping, or bursts per second plus one of margin) x
// particles per burst.
double poolAlive(const sim::Model& m, std::size_t j) {
  const sim::Emitter& pool = m.emitters[j];
  double alive = 0;
  for (const sim::Emitter& src : m.emitters) {
    if (src.burstInto != int(j)) continue;
    double bursts = 0;  // most bursts within one pool lifetime
    if (!src.times.empty()) {
      // Scheduled shells die within [t + lifetime_min, t + lifetime]: count the schedule's
      // densest window of pool lifetime + fuse spread.
      const double window = pool.lifetime + (src.lifetime - src.lifetimeMin);
      for (std::size_t k = 0; k < src.times.size(); ++k)
        bursts = std::max(bursts, double(std::upper_bound(src.times.begin(), src.times.end(),
                                                          src.times[k] + window) -
                                         src.times.begin() - std::ptrdiff_t(k)));
    } else {
      const double deathsPerSecond =
          src.isPool() ? double(src.poolCapacity) / src.lifetimeMin : src.rate;
      bursts = std::ceil(deathsPerSecond * src.burstProbability * pool.lifetime) + 1;
    }
    alive += bursts * src.burstCount;
  }
  return alive;
}

// Pools may feed pools (crackle): each pass carries the capacities one link further down a chain,
// and no chain has more links than there are emitters.
// A pool's capacity is computed in double and may be astronomical (lifetime = 1e14): it is
// capped just past the limit before it becomes an integer (a double past 2^64 has no size_t),
// so the check below refuses it instead of wrapping to a tiny pool.
void sizePools(sim::Model& m) {
  for (std::size_t pass = 0; pass < m.emitters.size(); ++pass)
    for (std::size_t j = 0; j < m.emitters.size(); ++j)
      if (m.emitters[j].isPool()) {
        const double alive = poolAlive(m, j);  // NaN or beyond the limit: capped
        m.emitters[j].poolCapacity = std::size_t(alive < kMaxSlots ? alive : kMaxSlots) + 1;
      }
}

}  // namespace

void readEmitters(TableReader& top, sim::Model& m) {
  EmitterTally tally;
  eachTable(top, "emitter",
            [&](TableReader& r) { m.emitters.push_back(readEmitter(r, m, tally)); });
  resolveBursts(m, tally.bursts);
  sizePools(m);
  std::size_t largest = 0;  // the pool to name in the error
  for (std::size_t j = 0; j < m.emitters.size(); ++j) {
    if (!m.emitters[j].isPool()) continue;
    tally.slots += m.emitters[j].poolCapacity;
    if (m.emitters[j].poolCapacity > m.emitters[largest].poolCapacity ||
        !m.emitters[largest].isPool())
      largest = j;
  }
  if (double(tally.slots) > kMaxSlots) {
    const sim::Emitter& pool = m.emitters[largest];
    const bool capped = double(pool.poolCapacity) > kMaxSlots;
    fail(tally.tables[largest],
         "pool '" + pool.name + "' would hold " + format(double(pool.poolCapacity)) +
             (capped ? " or more" : "") + " particles at once (all emitters together " +
             format(double(tally.slots)) + (capped ? " or more" : "") +
             "); at most 2e7 in all: lower the burst counts or lifetimes that feed it");
  }
}

}  // namespace flurry::scene::detail
