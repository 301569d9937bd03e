#include "cli/scene_loader.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>
#include <vector>

#include "sim/random.h"

namespace flurry::scene {
namespace {

using sim::Vec3;

struct SceneError {
  int line, column;
  std::string message;
};

[[noreturn]] void fail(const toml::node& at, std::string message) {
  throw SceneError{int(at.source().begin.line), int(at.source().begin.column), std::move(message)};
}
[[noreturn]] void fail(const toml::source_region& at, std::string message) {
  throw SceneError{int(at.begin.line), int(at.begin.column), std::move(message)};
}

std::string format(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Reads one table, remembering which keys were asked for; finish() rejects all others.
class Reader {
 public:
  Reader(const toml::table& table, std::string where) : t_(table), where_(std::move(where)) {}

  const toml::node* node(std::string_view key) {
    asked_.emplace_back(key);
    return t_.get(key);
  }
  bool has(std::string_view key) const { return t_.contains(key); }

  double number(std::string_view key, std::optional<double> fallback, double lo, double hi,
                bool openLo, const char* unit) {
    const toml::node* n = node(key);
    if (!n) return required(key, fallback, "a number");
    std::optional<double> v = n->value<double>();
    if (!n->is_number() || !v) fail(*n, where("'" + std::string(key) + "' must be a number"));
    checkRange(*n, key, *v, lo, hi, openLo, unit);
    return *v;
  }

  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback, std::int64_t lo,
                       std::int64_t hi) {
    const toml::node* n = node(key);
    if (!n) return std::int64_t(required(key, fallback ? std::optional<double>(double(*fallback))
                                                       : std::nullopt, "an integer"));
    if (!n->is_integer()) fail(*n, where("'" + std::string(key) + "' must be an integer"));
    std::int64_t v = *n->value<std::int64_t>();
    if (v < lo || v > hi)
      fail(*n, where("'" + std::string(key) + "' must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + std::to_string(v)));
    return v;
  }

  bool boolean(std::string_view key, bool fallback) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(*n, where("'" + std::string(key) + "' must be true or false"));
    return *n->value<bool>();
  }

  std::string choice(std::string_view key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed) {
    const toml::node* n = node(key);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (!n) {
      if (fallback) return *fallback;
      fail(t_.source(), where("missing key '" + std::string(key) + "' (one of: " + list + ")"));
    }
    if (!n->is_string()) fail(*n, where("'" + std::string(key) + "' must be a string: " + list));
    std::string v = *n->value<std::string>();
    for (const auto& a : allowed)
      if (a == v) return v;
    fail(*n, where("unknown " + std::string(key) + " '" + v + "'; valid: " + list));
  }

  Vec3 vector(std::string_view key, std::optional<Vec3> fallback, int dim, const char* unit) {
    const toml::node* n = node(key);
    std::string expect = "an array of " + std::to_string(dim) + " numbers (" + unit + ")";
    if (!n) {
      if (fallback) return *fallback;
      fail(t_.source(), where("missing key '" + std::string(key) + "', " + expect));
    }
    const toml::array* a = n->as_array();
    if (!a || int(a->size()) != dim)
      fail(*n, where("'" + std::string(key) + "' must be " + expect + " for a " +
                     std::to_string(dim) + "D scene"));
    Vec3 out = Vec3::Zero();
    for (int k = 0; k < dim; ++k) {
      const toml::node& e = *a->get(std::size_t(k));
      if (!e.is_number()) fail(e, where("'" + std::string(key) + "' must be " + expect));
      out[k] = *e.value<double>();
      if (!std::isfinite(out[k])) fail(e, where("'" + std::string(key) + "' must be finite"));
    }
    return out;
  }

  // Rejects every key that was never asked for: a typo is never silently ignored.
  void finish() const {
    for (auto&& [key, value] : t_) {
      bool known = false;
      for (const auto& a : asked_) known = known || a == key.str();
      if (known) continue;
      std::string list;
      for (const auto& a : asked_) list += (list.empty() ? "" : ", ") + a;
      fail(key.source(), where("unknown key '" + std::string(key.str()) + "'; valid keys: " + list));
    }
  }

  std::string where(const std::string& message) const {
    return where_.empty() ? message : message + " (in " + where_ + ")";
  }
  const toml::table& table() const { return t_; }

 private:
  double required(std::string_view key, std::optional<double> fallback, const char* what) {
    if (fallback) return *fallback;
    fail(t_.source(), where("missing key '" + std::string(key) + "', " + what));
  }
  void checkRange(const toml::node& n, std::string_view key, double v, double lo, double hi,
                  bool openLo, const char* unit) {
    bool ok = std::isfinite(v) && (openLo ? v > lo : v >= lo) && v <= hi;
    if (ok) return;
    std::string range = std::string(openLo ? "> " : ">= ") + format(lo);
    if (std::isfinite(hi)) range += " and <= " + format(hi);
    fail(n, where("'" + std::string(key) + "' must be " + range + " (" + unit + "), got " +
                  format(v)));
  }

  const toml::table& t_;
  std::string where_;
  std::vector<std::string> asked_;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

// Visits an array of tables ([[name]]), giving each a Reader.
template <typename F>
void eachTable(Reader& top, std::string_view name, F&& visit) {
  const toml::node* n = top.node(name);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    fail(*n, "'" + std::string(name) + "' must be an array of tables, written [[" +
                 std::string(name) + "]]");
  int index = 0;
  for (const toml::node& e : *a) {
    Reader r(*e.as_table(), "[[" + std::string(name) + "]] #" + std::to_string(++index));
    visit(r);
    r.finish();
  }
}

sim::ForceSpec readForce(Reader& r, const sim::Model& m) {
  const int d = m.dimension;
  std::string type = r.choice("type", std::nullopt,
                              {"gravity", "constant", "wind", "drag", "quadratic_drag", "vortex",
                               "turbulence", "wall"});
  if (type == "gravity") {
    return sim::Gravity{r.vector("acceleration", Vec3(0, -9.81, 0), d, "m/s^2")};
  }
  if (type == "constant") return sim::ConstantForce{r.vector("force", std::nullopt, d, "N")};
  if (type == "wind") {
    sim::WindDrag w;
    w.velocity = r.vector("velocity", std::nullopt, d, "m/s");
    w.coupling = r.number("coupling", 1.0, 0, kInf, false, "kg/s");
    return w;
  }
  if (type == "drag") return sim::LinearDrag{r.number("coefficient", std::nullopt, 0, kInf, false, "kg/s")};
  if (type == "quadratic_drag")
    return sim::QuadraticDrag{r.number("coefficient", std::nullopt, 0, kInf, false, "kg/m")};
  if (type == "vortex") {
    sim::Vortex v;
    v.center = r.vector("center", Vec3::Zero(), d, "m");
    if (d == 3) v.axis = r.vector("axis", Vec3(0, 0, 1), d, "unit vector");
    if (v.axis.norm() == 0) fail(*r.node("axis"), r.where("'axis' must not be zero"));
    v.strength = r.number("strength", 1.0, -kInf, kInf, false, "m^2/s");
    v.core = r.number("core", 0.1, 0, kInf, true, "m");
    v.coupling = r.number("coupling", 1.0, 0, kInf, false, "kg/s");
    return v;
  }
  if (type == "turbulence") {
    sim::Turbulence t;
    t.amplitude = r.number("amplitude", 1.0, 0, kInf, false, "m/s");
    t.scale = r.number("scale", 1.0, 0, kInf, true, "m");
    t.frequency = r.number("frequency", 0.2, 0, kInf, false, "Hz");
    t.modes = int(r.integer("modes", 16, 1, 4096));
    t.coupling = r.number("coupling", 1.0, 0, kInf, false, "kg/s");
    t.seed = std::uint64_t(r.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
    return t;
  }
  sim::PenaltyWall w;  // "wall"
  w.point = r.vector("point", Vec3::Zero(), d, "m");
  w.normal = r.vector("normal", Vec3(0, 1, 0), d, "unit vector");
  if (w.normal.norm() == 0) fail(*r.node("normal"), r.where("'normal' must not be zero"));
  w.stiffness = r.number("stiffness", 1000.0, 0, kInf, false, "N/m");
  w.damping = r.number("damping", 1.0, 0, kInf, false, "N s/m");
  return w;
}

void addParticle(sim::Model& m, const Vec3& x, const Vec3& v, double mass) {
  m.positions.push_back(x);
  m.velocities.push_back(v);
  m.masses.push_back(mass);
}

void readGrid(Reader& r, sim::Model& m, std::uint64_t gridIndex) {
  const int d = m.dimension;
  Vec3 origin = r.vector("origin", Vec3::Zero(), d, "m");
  Vec3 spacing = r.vector("spacing", std::nullopt, d, "m");
  const toml::node* countsNode = r.node("counts");
  if (!countsNode) fail(r.table().source(), r.where("missing key 'counts', an array of " +
                                                    std::to_string(d) + " positive integers"));
  const toml::array* ca = countsNode->as_array();
  if (!ca || int(ca->size()) != d)
    fail(*countsNode, r.where("'counts' must be an array of " + std::to_string(d) + " integers"));
  std::int64_t counts[3] = {1, 1, 1}, total = 1;
  for (int k = 0; k < d; ++k) {
    const toml::node& e = *ca->get(std::size_t(k));
    if (!e.is_integer() || *e.value<std::int64_t>() < 1 || *e.value<std::int64_t>() > 100000000)
      fail(e, r.where("'counts' entries must be integers >= 1"));
    counts[k] = *e.value<std::int64_t>();
    total *= counts[k];
  }
  if (total > 100000000) fail(*countsNode, r.where("a grid may hold at most 1e8 particles"));
  double mass = r.number("mass", 1.0, 0, kInf, true, "kg");
  Vec3 velocity = r.vector("velocity", Vec3::Zero(), d, "m/s");
  double jitter = r.number("jitter", 0.0, 0, kInf, false, "m");
  bool pinned = r.boolean("pinned", false);
  std::uint64_t index = 0;
  for (std::int64_t c = 0; c < counts[2]; ++c)
    for (std::int64_t b = 0; b < counts[1]; ++b)
      for (std::int64_t a = 0; a < counts[0]; ++a, ++index) {
        Vec3 x = origin + Vec3(a * spacing[0], b * spacing[1], d == 3 ? c * spacing[2] : 0);
        for (int k = 0; k < d && jitter > 0; ++k)  // seeded: (seed, grid, particle, axis)
          x[k] += jitter * (2 * sim::uniform01(sim::hashCounter(m.seed, 100 + gridIndex, index, k)) - 1);
        if (pinned) m.pinned.push_back(int(m.positions.size()));
        addParticle(m, x, velocity, mass);
      }
}

sim::Model readScene(const toml::table& root) {
  Reader top(root, "");
  sim::Model m;
  m.dimension = int(top.integer("dimension", 3, 2, 3));
  m.duration = top.number("duration", 10.0, 0, kInf, true, "s");
  m.dt = top.number("dt", 0.01, 0, kInf, true, "s");
  std::vector<std::string> methods;
  for (sim::Method meth : sim::kAllMethods) methods.emplace_back(sim::methodName(meth));
  m.method = *sim::parseMethod(top.choice("method", "symplectic_euler", methods));
  m.seed = std::uint64_t(top.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  m.precision = top.choice("precision", "double", {"double", "float"}) == "float"
                    ? sim::Precision::Float
                    : sim::Precision::Double;
  const int d = m.dimension;

  eachTable(top, "particle", [&](Reader& r) {
    Vec3 x = r.vector("position", std::nullopt, d, "m");
    Vec3 v = r.vector("velocity", Vec3::Zero(), d, "m/s");
    double mass = r.number("mass", 1.0, 0, kInf, true, "kg");
    if (r.boolean("pinned", false)) m.pinned.push_back(int(m.positions.size()));
    addParticle(m, x, v, mass);
  });
  std::uint64_t grids = 0;
  eachTable(top, "grid", [&](Reader& r) { readGrid(r, m, grids++); });
  if (m.positions.empty())
    fail(root.source(), "the scene has no particles; add [[particle]] or [[grid]] tables");

  const long long n = (long long)m.positions.size();
  auto particleIndex = [&](Reader& r, std::string_view key) {
    const toml::node* node = r.node(key);
    int i = int(r.integer(key, std::nullopt, 0, std::numeric_limits<int>::max()));
    if (i >= n)
      fail(*node, r.where("'" + std::string(key) + "' = " + std::to_string(i) +
                          " names no particle; the scene has " + std::to_string(n) +
                          " (indices 0 to " + std::to_string(n - 1) + ")"));
    return i;
  };

  if (const toml::node* pins = top.node("pinned")) {
    const toml::array* a = pins->as_array();
    if (!a) fail(*pins, "'pinned' must be an array of particle indices");
    for (const toml::node& e : *a) {
      if (!e.is_integer() || *e.value<std::int64_t>() < 0 || *e.value<std::int64_t>() >= n)
        fail(e, "'pinned' entries must be particle indices from 0 to " + std::to_string(n - 1));
      m.pinned.push_back(int(*e.value<std::int64_t>()));
    }
  }

  eachTable(top, "force", [&](Reader& r) { m.forces.push_back(readForce(r, m)); });

  eachTable(top, "spring", [&](Reader& r) {
    sim::Spring s;
    s.a = particleIndex(r, "a");
    s.b = particleIndex(r, "b");
    if (s.a == s.b) fail(*r.node("b"), r.where("a spring needs two different particles"));
    s.stiffness = r.number("stiffness", std::nullopt, 0, kInf, false, "N/m");
    s.damping = r.number("damping", 0.0, 0, kInf, false, "N s/m");
    s.rest = r.number("rest", (m.positions[s.a] - m.positions[s.b]).norm(), 0, kInf, false, "m");
    m.springs.push_back(s);
  });

  eachTable(top, "collider", [&](Reader& r) {
    r.choice("type", "plane", {"plane"});
    sim::PlaneCollider c;
    c.point = r.vector("point", Vec3::Zero(), d, "m");
    c.normal = r.vector("normal", Vec3(0, 1, 0), d, "unit vector");
    if (c.normal.norm() == 0) fail(*r.node("normal"), r.where("'normal' must not be zero"));
    c.restitution = r.number("restitution", 0.5, 0, 1, false, "1");
    c.friction = r.number("friction", 0.0, 0, kInf, false, "1");
    m.colliders.push_back(c);
  });

  top.finish();
  return m;
}

LoadResult parse(const std::string& text, const std::string& name) {
  LoadResult result;
  try {
    toml::table root = toml::parse(text, std::string_view(name));
    result.model = readScene(root);
  } catch (const toml::parse_error& e) {
    result.error = name + ":" + std::to_string(e.source().begin.line) + ":" +
                   std::to_string(e.source().begin.column) + ": " + std::string(e.description());
  } catch (const SceneError& e) {
    result.error = name + ":" + std::to_string(e.line) + ":" + std::to_string(e.column) + ": " +
                   e.message;
  }
  return result;
}

}  // namespace

LoadResult loadSceneFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    LoadResult r;
    r.error = path + ": cannot open the scene file (" + std::strerror(errno) +
              "); give the path of a .toml scene, e.g. scenes/seed_projectile.toml";
    return r;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

LoadResult loadSceneString(const std::string& text, const std::string& name) {
  return parse(text, name);
}

}  // namespace flurry::scene
