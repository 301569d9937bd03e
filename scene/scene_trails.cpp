// The [[trail]] tables: which initial particles draw their paths, for how long, in what colour.
// Keys: docs/scene-format.md.
#include "scene/scene_trails.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "sim/trails.h"

namespace flurry::scene::detail {
namespace {

// `particles = [i, j, ...]`: existing initial particles, each once.
std::vector<int> readIds(TableReader& r, const toml::node& list, long long n) {
  const toml::array* a = list.as_array();
  if (!a || a->empty())
    fail(list, r.where("'particles' must be a non-empty array of particle indices"));
  std::vector<int> ids;
  for (const toml::node& e : *a) {
    if (!e.is_integer()) fail(e, r.where("'particles' entries must be particle indices"));
    const std::int64_t i = *e.value<std::int64_t>();
    if (i < 0 || i >= n)
      fail(e, r.where("particle " + std::to_string(i) + " does not exist; the scene has " +
                      std::to_string(n) + " (indices 0 to " + std::to_string(n - 1) + ")"));
    if (std::find(ids.begin(), ids.end(), int(i)) != ids.end())
      fail(e, r.where("particle " + std::to_string(i) + " is listed twice"));
    ids.push_back(int(i));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

// Which particles: `particles` (indices) or `every` (0, n, 2n, ...), exactly one of the two.
std::vector<int> readSelection(TableReader& r, const sim::Model& m) {
  const long long n = (long long)m.particleCount();
  const toml::node* ids = r.node("particles");
  const toml::node* every = r.node("every");
  if (ids && every) fail(*every, r.where("give 'particles' or 'every', not both"));
  if (!ids && !every) r.missing("particles", "(particle indices) or 'every' (every n-th particle)");
  if (n == 0)
    fail(ids ? *ids : *every,
         r.where("a trail follows [[particle]] and [[grid]] particles, and the scene has none "
                 "(an [[emitter]] draws its own with 'trail')"));
  if (ids) return readIds(r, *ids, n);
  const std::int64_t step = r.integer("every", std::nullopt, 1, std::numeric_limits<int>::max());
  std::vector<int> out;
  for (long long i = 0; i < n; i += step) out.push_back(int(i));
  return out;
}

// `length`: seconds of history (> 0), or "all" for the whole path.
double readLength(TableReader& r) {
  const toml::node* n = r.node("length");
  const std::string expect =
      "'length' must be the seconds of history drawn (a number > 0) or \"all\" (the whole path)";
  if (!n) r.missing("length", ", " + expect.substr(std::string("'length' must be ").size()));
  if (n->is_string()) {
    if (*n->value<std::string>() == "all") return sim::Trail::kWholePath;
    fail(*n, r.where(expect + ", got \"" + *n->value<std::string>() + "\""));
  }
  const std::optional<double> v = n->value<double>();
  if (!n->is_number() || !v) fail(*n, r.where(expect));
  if (!(*v > 0) || !std::isfinite(*v)) fail(*n, r.where(expect + ", got " + format(*v)));
  return *v;
}

sim::Trail readTrail(TableReader& r, const sim::Model& m) {
  sim::Trail t;
  t.particles = readSelection(r, m);
  t.length = readLength(r);
  if (r.node("color")) t.color = color(r, "color", Eigen::Vector4d::Ones());
  return t;
}

}  // namespace

void readTrails(TableReader& top, sim::Model& m) {
  eachTable(top, "trail", [&](TableReader& r) {
    m.trails.push_back(readTrail(r, m));
    // Checked as each is added, so the error names the trail that passes the limit.
    const double samples = sim::trailSampleCount(m);
    if (samples > sim::kMaxTrailSamples)
      fail(r.table().source(),
           r.where("the trails would keep " + format(samples) +
                   " samples (particles x samples each, one each " +
                   format(double(sim::trailSampleSteps(m.dt)) * m.dt) +
                   " s); at most 1e7 in all: choose fewer particles, a shorter 'length', or "
                   "length = \"all\" (at most 4096 a particle)"));
  });
}

}  // namespace flurry::scene::detail
