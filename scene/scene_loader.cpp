#include "scene/scene_loader.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "base/fnv.h"
#include "io/output_file.h"
#include "scene/scene_emitters.h"
#include "scene/scene_trails.h"
#include "scene/scene_view.h"
#include "scene/toml_reader.h"
#include "sim/random.h"
#include "sim/simulation.h"
#include "sim/validate.h"

namespace flurry::scene {
namespace {

// A scene is text a person wrote: the largest in scenes/ is a few kB. 16 MiB leaves room for
// generated ones and keeps /dev/zero-like inputs from being read until memory runs out.
constexpr std::uintmax_t kMaxSceneBytes = std::uintmax_t(16) << 20;

using namespace detail;

// One reader per force kind, picked by overload: a ForceSpec alternative without one does not
// compile, and the valid `type` names are the alternatives' kType.
sim::ForceSpec readKind(TableReader& r, int d, std::type_identity<sim::Gravity>) {
  return sim::Gravity{r.vector("acceleration", Vec3(0, -9.81, 0), d, "m/s^2")};
}
sim::ForceSpec readKind(TableReader& r, int d, std::type_identity<sim::ConstantForce>) {
  return sim::ConstantForce{r.vector("force", std::nullopt, d, "N")};
}
sim::ForceSpec readKind(TableReader& r, int d, std::type_identity<sim::WindDrag>) {
  sim::WindDrag w;
  w.velocity = r.vector("velocity", std::nullopt, d, "m/s");
  w.coupling = r.number("coupling", 1.0, 0, kInf, false, "kg/s");
  return w;
}
sim::ForceSpec readKind(TableReader& r, int, std::type_identity<sim::LinearDrag>) {
  return sim::LinearDrag{r.number("coefficient", std::nullopt, 0, kInf, false, "kg/s")};
}
sim::ForceSpec readKind(TableReader& r, int, std::type_identity<sim::QuadraticDrag>) {
  return sim::QuadraticDrag{r.number("coefficient", std::nullopt, 0, kInf, false, "kg/m")};
}
sim::ForceSpec readKind(TableReader& r, int d, std::type_identity<sim::Vortex>) {
  sim::Vortex v;
  v.center = r.vector("center", Vec3::Zero(), d, "m");
  if (d == 3) v.axis = r.vector("axis", Vec3(0, 0, 1), d, "unit vector");
  if (v.axis.norm() == 0) fail(*r.node("axis"), r.where("'axis' must not be zero"));
  v.strength = r.number("strength", 1.0, -kInf, kInf, false, "m^2/s");
  v.core = r.number("core", 0.1, 0, kInf, true, "m");
  v.coupling = r.number("coupling", 1.0, 0, kInf, false, "kg/s");
  return v;
}
sim::ForceSpec readKind(TableReader& r, int, std::type_identity<sim::Turbulence>) {
  sim::Turbulence t;
  t.amplitude = r.number("amplitude", 1.0, 0, kInf, false, "m/s");
  t.scale = r.number("scale", 1.0, 0, kInf, true, "m");
  t.frequency = r.number("frequency", 0.2, 0, kInf, false, "Hz");
  t.modes = int(r.integer("modes", 16, 1, 4096));
  t.coupling = r.number("coupling", 1.0, 0, kInf, false, "kg/s");
  t.seed = std::uint64_t(r.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  return t;
}
sim::ForceSpec readKind(TableReader& r, int d, std::type_identity<sim::PenaltyWall>) {
  sim::PenaltyWall w;
  w.point = r.vector("point", Vec3::Zero(), d, "m");
  w.normal = r.vector("normal", Vec3(0, 1, 0), d, "unit vector");
  if (w.normal.norm() == 0) fail(*r.node("normal"), r.where("'normal' must not be zero"));
  w.stiffness = r.number("stiffness", 1000.0, 0, kInf, false, "N/m");
  w.damping = r.number("damping", 1.0, 0, kInf, false, "N s/m");
  return w;
}
sim::ForceSpec readKind(TableReader& r, int d, std::type_identity<sim::PenaltySphere>) {
  sim::PenaltySphere sp;
  sp.center = r.vector("center", Vec3::Zero(), d, "m");
  sp.radius = r.number("radius", 0.5, 0, kInf, true, "m");
  sp.stiffness = r.number("stiffness", 1000.0, 0, kInf, false, "N/m");
  sp.damping = r.number("damping", 1.0, 0, kInf, false, "N s/m");
  return sp;
}

sim::ForceSpec readKind(TableReader& r, int d, std::type_identity<sim::Aerodynamic>) {
  if (d != 3) fail(r.table().source(), r.where("'aerodynamic' pushes on sheets, which need 3D"));
  sim::Aerodynamic a;
  a.velocity = r.vector("velocity", Vec3::Zero(), d, "m/s");
  a.coefficient = r.number("coefficient", 1.0, 0, kInf, false, "kg/(m^2 s)");
  a.gust = r.number("gust", 0.0, 0, kInf, false, "m/s");
  a.gustScale = r.number("gust_scale", 1.0, 0, kInf, true, "m");
  a.gustFrequency = r.number("gust_frequency", 0.2, 0, kInf, false, "Hz");
  a.gustModes = int(r.integer("gust_modes", 8, 1, 4096));
  a.seed = std::uint64_t(r.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  return a;
}

// The collider kinds' readers, defined with the colliders below.
sim::ColliderSpec readKind(TableReader& r, int d, std::type_identity<sim::PlaneCollider>);
sim::ColliderSpec readKind(TableReader& r, int d, std::type_identity<sim::SphereCollider>);

// A table of one of Spec's kinds, chosen by its `type` (the alternatives' kType; `fallback` when
// absent, none: required), read by that kind's readKind overload.
template <typename Spec, std::size_t... I>
Spec readVariant(TableReader& r, int d, std::optional<std::string> fallback,
                 std::index_sequence<I...>) {
  const std::string type = r.choice("type", std::move(fallback),
                                    {std::string(std::variant_alternative_t<I, Spec>::kType)...});
  Spec out;
  // choice() accepted only these names, so exactly one matches. (void): clang warns that the
  // fold's value is unused.
  (void)((type == std::variant_alternative_t<I, Spec>::kType
              ? (out = readKind(r, d, std::type_identity<std::variant_alternative_t<I, Spec>>{}),
                 true)
              : false) ||
         ...);
  return out;
}

template <typename Spec>
Spec readVariant(TableReader& r, int d, std::optional<std::string> fallback = std::nullopt) {
  return readVariant<Spec>(r, d, std::move(fallback),
                           std::make_index_sequence<std::variant_size_v<Spec>>{});
}

sim::ForceSpec readForce(TableReader& r, const sim::Model& m) {
  return readVariant<sim::ForceSpec>(r, m.dimension);
}

void addParticle(sim::Model& m, const Vec3& x, const Vec3& v, double mass) {
  m.positions.push_back(x);
  m.velocities.push_back(v);
  m.masses.push_back(mass);
}

struct GridSprings {
  double structural = 0, shear = 0, bend = 0, damping = 0;  // stiffness 0: none of that kind
};

// Cloth-like springs between grid neighbours, rest length the initial distance: structural to
// the next particle along each axis, shear across each face diagonal, bend to the one after next.
void addGridSprings(sim::Model& m, int first, const std::int64_t counts[3], const GridSprings& g) {
  auto id = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
    return first + int((c * counts[1] + b) * counts[0] + a);
  };
  auto add = [&](int i, int j, double k) {
    if (k > 0) m.springs.push_back({i, j, k, g.damping, (m.positions[i] - m.positions[j]).norm()});
  };
  for (std::int64_t c = 0; c < counts[2]; ++c)
    for (std::int64_t b = 0; b < counts[1]; ++b)
      for (std::int64_t a = 0; a < counts[0]; ++a) {
        const int i = id(a, b, c);
        const std::int64_t n[3] = {a, b, c};
        for (int axis = 0; axis < 3; ++axis) {
          std::int64_t step1[3] = {a, b, c}, step2[3] = {a, b, c};
          step1[axis] += 1;
          step2[axis] += 2;
          if (step1[axis] < counts[axis]) add(i, id(step1[0], step1[1], step1[2]), g.structural);
          if (step2[axis] < counts[axis]) add(i, id(step2[0], step2[1], step2[2]), g.bend);
          for (int other = axis + 1; other < 3; ++other) {  // both diagonals of the face
            if (n[axis] + 1 >= counts[axis] || n[other] + 1 >= counts[other]) continue;
            std::int64_t p[3] = {a, b, c}, q[3] = {a, b, c};
            p[axis] += 1, p[other] += 1;
            q[axis] += 1;
            std::int64_t r[3] = {a, b, c};
            r[other] += 1;
            add(i, id(p[0], p[1], p[2]), g.shear);
            add(id(q[0], q[1], q[2]), id(r[0], r[1], r[2]), g.shear);
          }
        }
      }
}

// A sheet's triangles (a grid one particle thick in 3D: upright, [nx, ny, 1], or lying flat,
// [nx, 1, nz], as a sheet dropped onto something is): two a cell, split along the diagonal from
// (a, b) to (a + 1, b + 1). Both lay a row of nx particles after the other, so one loop serves.
void addGridFaces(sim::Model& m, int first, const std::int64_t counts[3]) {
  if (m.dimension != 3) return;
  const bool upright = counts[2] == 1, flat = counts[1] == 1;
  if (!upright && !flat) return;
  const int nx = int(counts[0]), rows = int(upright ? counts[1] : counts[2]);
  for (int b = 0; b + 1 < rows; ++b)
    for (int a = 0; a + 1 < nx; ++a) {
      const int i = first + b * nx + a;
      m.faces.push_back({i, i + 1, i + nx + 1});
      m.faces.push_back({i, i + nx + 1, i + nx});
    }
}

// The springs a grid makes, bounded above before any is made: per particle one a kind and axis
// (structural, bend), two a face (shear). 5e7 springs are 3.2 GB in the scene's two copies.
void requireSpringCount(const toml::node& at, const TableReader& r, double particles,
                        const GridSprings& s, int d) {
  const double perParticle =
      (s.structural > 0 ? d : 0) + (s.bend > 0 ? d : 0) + (s.shear > 0 ? (d == 3 ? 6 : 2) : 0);
  if (particles * perParticle <= 5e7) return;
  fail(at, r.where("a grid may hold at most 5e7 springs, this one would have about " +
                   format(particles * perParticle) + "; use fewer particles or spring kinds"));
}

void readGrid(TableReader& r, sim::Model& m, std::uint64_t gridIndex) {
  const int d = m.dimension;
  Vec3 origin = r.vector("origin", Vec3::Zero(), d, "m");
  Vec3 spacing = r.vector("spacing", std::nullopt, d, "m");
  const toml::node* countsNode = r.node("counts");
  if (!countsNode) r.missing("counts", ", an array of " + std::to_string(d) + " positive integers");
  const toml::array* ca = countsNode->as_array();
  if (!ca || int(ca->size()) != d)
    fail(*countsNode, r.where("'counts' must be an array of " + std::to_string(d) + " integers"));
  std::int64_t counts[3] = {1, 1, 1};
  double total = 1;  // the product in double: three counts of up to 1e8 overflow an int64
  for (int k = 0; k < d; ++k) {
    const toml::node& e = *ca->get(std::size_t(k));
    if (!e.is_integer() || *e.value<std::int64_t>() < 1 || *e.value<std::int64_t>() > 100000000)
      fail(e, r.where("'counts' entries must be integers >= 1"));
    counts[k] = *e.value<std::int64_t>();
    total *= double(counts[k]);
  }
  if (total > 1e7)  // checked before anything is allocated
    fail(*countsNode,
         r.where("a grid may hold at most 1e7 particles, this one has " + format(total)));
  double mass = r.number("mass", 1.0, 0, kInf, true, "kg");
  Vec3 velocity = r.vector("velocity", Vec3::Zero(), d, "m/s");
  double jitter = r.number("jitter", 0.0, 0, kInf, false, "m");
  bool pinned = r.boolean("pinned", false);
  GridSprings springs;
  springs.structural = r.number("structural", 0.0, 0, kInf, false, "N/m");
  springs.shear = r.number("shear", 0.0, 0, kInf, false, "N/m");
  springs.bend = r.number("bend", 0.0, 0, kInf, false, "N/m");
  springs.damping = r.number("spring_damping", 0.0, 0, kInf, false, "N s/m");
  const std::string pin = r.choice("pin", "none", {"none", "top", "top_corners"});
  requireSpringCount(*countsNode, r, total, springs, d);
  const int first = int(m.positions.size());
  std::uint64_t index = 0;
  for (std::int64_t c = 0; c < counts[2]; ++c)
    for (std::int64_t b = 0; b < counts[1]; ++b)
      for (std::int64_t a = 0; a < counts[0]; ++a, ++index) {
        Vec3 x = origin + Vec3(a * spacing[0], b * spacing[1], d == 3 ? c * spacing[2] : 0);
        for (int k = 0; k < d && jitter > 0; ++k)  // seeded: (seed, grid, particle, axis)
          x[k] += jitter *
                  (2 * sim::uniform01(sim::hashCounter(m.seed, 100 + gridIndex, index, k)) - 1);
        const bool topRow = b == counts[1] - 1;  // the highest row (largest y)
        const bool corner = topRow && (a == 0 || a == counts[0] - 1);
        if (pinned || (pin == "top" && topRow) || (pin == "top_corners" && corner))
          m.pinned.push_back(int(m.positions.size()));
        addParticle(m, x, velocity, mass);
      }
  addGridSprings(m, first, counts, springs);
  addGridFaces(m, first, counts);
}

// local_global_acceleration and the keys of each acceleration.
void readLocalGlobalAcceleration(TableReader& top, sim::Model& m) {
  const std::string acceleration =
      top.choice("local_global_acceleration", "none", {"none", "chebyshev", "lbfgs"});
  if (acceleration == "chebyshev") m.localGlobalAcceleration = sim::Model::Acceleration::Chebyshev;
  if (acceleration == "lbfgs") m.localGlobalAcceleration = sim::Model::Acceleration::LBFGS;
  if (top.has("local_global_history") && acceleration != "lbfgs")
    fail(*top.node("local_global_history"),
         "'local_global_history' only applies with local_global_acceleration = \"lbfgs\"");
  m.localGlobalHistory = int(top.integer("local_global_history", 5, 1, 64));
  if (top.has("local_global_rho")) {
    // rho >= 1 is a plain iteration that does not converge; below 1e-4 from 1 Chebyshev's
    // weights are 2 to rounding.
    m.localGlobalRho = top.number("local_global_rho", std::nullopt, 0, 0.9999, true, "1");
    if (m.localGlobalAcceleration != sim::Model::Acceleration::Chebyshev)
      fail(*top.node("local_global_rho"),
           "'local_global_rho' only applies with local_global_acceleration = \"chebyshev\"");
  }
}

// The integrator: a method or "auto" (which alone takes a tolerance), and the implicit solver.
// implicit_solver and the local/global keys. Acceleration, rho and tolerance only mean something
// to the local/global solver: given with CG they are refused rather than silently ignored.
void readLocalGlobal(TableReader& top, sim::Model& m) {
  const std::string solver = top.choice("implicit_solver", "cg", {"cg", "local_global", "newton"});
  const bool localGlobal = solver == "local_global";
  if (localGlobal) m.implicitSolver = sim::Model::ImplicitSolver::LocalGlobal;
  if (solver == "newton") m.implicitSolver = sim::Model::ImplicitSolver::Newton;
  for (const char* key : {"newton_iterations", "newton_tolerance"})
    if (top.has(key) && solver != "newton")
      fail(*top.node(key),
           "'" + std::string(key) + "' only applies with implicit_solver = \"newton\"");
  m.newtonIterations = int(top.integer("newton_iterations", 20, 1, 1000));
  m.newtonTolerance = top.number("newton_tolerance", 1e-9, 0, kInf, true, "m");
  m.localGlobalIterations = int(top.integer("local_global_iterations", 2, 1, 1000));
  for (const char* key : {"local_global_acceleration", "local_global_rho", "local_global_tolerance",
                          "local_global_history", "local_global_solve"})
    if (top.has(key) && !localGlobal)
      fail(*top.node(key),
           "'" + std::string(key) + "' only applies with implicit_solver = " + "\"local_global\"");
  readLocalGlobalAcceleration(top, m);
  if (top.has("local_global_tolerance"))
    m.localGlobalTolerance = top.number("local_global_tolerance", std::nullopt, 0, kInf, true, "m");
  if (top.choice("local_global_solve", "direct", {"direct", "multigrid"}) == "multigrid")
    m.localGlobalSolve = sim::Model::GlobalSolve::Multigrid;
}

void readIntegrator(TableReader& top, sim::Model& m) {
  std::vector<std::string> methods;
  for (sim::Method meth : sim::kAllMethods) methods.emplace_back(sim::methodName(meth));
  methods.emplace_back("auto");
  const std::string method = top.choice("method", "symplectic_euler", methods);
  m.autoMethod = method == "auto";
  if (!m.autoMethod) m.method = *sim::parseMethod(method);
  readLocalGlobal(top, m);
  if (m.autoMethod || top.has("tolerance")) {
    m.tolerance = top.number("tolerance", std::nullopt, 0, kInf, true, "m");
    if (!m.autoMethod)
      fail(*top.node("tolerance"), "'tolerance' only applies with method = \"auto\"");
  }
}

// A span the step count cannot reach (sim::kMaxSteps) is reported at dt when the scene gives dt,
// else at the span: the smaller dt is usually the mistake.
void requireStepCount(TableReader& top, const char* span, double t, double dt) {
  const Status ok = sim::checkStepCount(span, t, dt);
  if (ok) return;
  const toml::node* at = top.has("dt") ? top.node("dt") : top.node(span);
  if (at) fail(*at, ok.error().message);
  fail(top.table().source(), ok.error().message);
}

// The top-level settings: time span, step, threads, integrator, seed and precision.
sim::Model readSettings(TableReader& top, const LoadOptions& options) {
  sim::Model m;
  m.dimension = int(top.integer("dimension", 3, 2, 3));
  m.duration = top.number("duration", 10.0, 0, kInf, true, "s");
  m.dt = top.number("dt", 0.01, 0, kInf, true, "s");
  m.prewarm = top.number("prewarm", 0.0, 0, kInf, false, "s");
  requireStepCount(top, "duration", m.duration, m.dt);
  requireStepCount(top, "prewarm", m.prewarm, m.dt);
  m.threads = int(top.integer("threads", 1, 1, 256));
  readIntegrator(top, m);
  m.seed = std::uint64_t(top.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  if (options.seed) m.seed = *options.seed;
  m.precision = top.choice("precision", "double", {"double", "float"}) == "float"
                    ? sim::Precision::Float
                    : sim::Precision::Double;
  return m;
}

// [[particle]] one by one, then [[grid]] blocks of them.
void readParticles(TableReader& top, sim::Model& m) {
  eachTable(top, "particle", [&](TableReader& r) {
    Vec3 x = r.vector("position", std::nullopt, m.dimension, "m");
    Vec3 v = r.vector("velocity", Vec3::Zero(), m.dimension, "m/s");
    double mass = r.number("mass", 1.0, 0, kInf, true, "kg");
    if (r.boolean("pinned", false)) m.pinned.push_back(int(m.positions.size()));
    addParticle(m, x, v, mass);
  });
  std::uint64_t grids = 0;
  eachTable(top, "grid", [&](TableReader& r) { readGrid(r, m, grids++); });
}

void requireParticles(const TableReader& top, const sim::Model& m) {
  if (m.positions.empty() && m.emitters.empty())
    fail(top.table().source(),
         "the scene has no particles; add [[particle]], [[grid]] or [[emitter]] tables");
}

// The index of an existing particle under `key`; the particles are all in by now.
int particleIndex(TableReader& r, std::string_view key, const sim::Model& m) {
  const long long n = (long long)m.positions.size();
  const toml::node* node = r.node(key);
  int i = int(r.integer(key, std::nullopt, 0, std::numeric_limits<int>::max()));
  if (i >= n)
    fail(*node,
         r.where(quoted(key) + " = " + std::to_string(i) + " names no particle; the scene has " +
                 std::to_string(n) + " (indices 0 to " + std::to_string(n - 1) + ")"));
  return i;
}

// The top-level `pinned` array: particles held in place, by index.
void readPinned(TableReader& top, sim::Model& m) {
  const toml::node* pins = top.node("pinned");
  if (!pins) return;
  const long long n = (long long)m.positions.size();
  const toml::array* a = pins->as_array();
  if (!a) fail(*pins, "'pinned' must be an array of particle indices");
  for (const toml::node& e : *a) {
    if (!e.is_integer() || *e.value<std::int64_t>() < 0 || *e.value<std::int64_t>() >= n)
      fail(e, "'pinned' entries must be particle indices from 0 to " + std::to_string(n - 1));
    m.pinned.push_back(int(*e.value<std::int64_t>()));
  }
}

void readForces(TableReader& top, sim::Model& m) {
  eachTable(top, "force", [&](TableReader& r) { m.forces.push_back(readForce(r, m)); });
}

void readSprings(TableReader& top, sim::Model& m) {
  eachTable(top, "spring", [&](TableReader& r) {
    sim::Spring s;
    s.a = particleIndex(r, "a", m);
    s.b = particleIndex(r, "b", m);
    if (s.a == s.b) fail(*r.node("b"), r.where("a spring needs two different particles"));
    s.stiffness = r.number("stiffness", std::nullopt, 0, kInf, false, "N/m");
    s.damping = r.number("damping", 0.0, 0, kInf, false, "N s/m");
    s.rest = r.number("rest", (m.positions[s.a] - m.positions[s.b]).norm(), 0, kInf, false, "m");
    m.springs.push_back(s);
  });
}

sim::ColliderSpec readKind(TableReader& r, int d, std::type_identity<sim::SphereCollider>) {
  sim::SphereCollider c;
  c.center = r.vector("center", Vec3::Zero(), d, "m");
  c.radius = r.number("radius", 1.0, 0, kInf, true, "m");
  c.restitution = r.number("restitution", 0.0, 0, 1, false, "1");
  c.friction = r.number("friction", 0.0, 0, kInf, false, "1");
  return c;
}

sim::ColliderSpec readKind(TableReader& r, int d, std::type_identity<sim::PlaneCollider>) {
  sim::PlaneCollider c;
  c.point = r.vector("point", Vec3::Zero(), d, "m");
  c.normal = r.vector("normal", Vec3(0, 1, 0), d, "unit vector");
  if (c.normal.norm() == 0) fail(*r.node("normal"), r.where("'normal' must not be zero"));
  c.restitution = r.number("restitution", 0.5, 0, 1, false, "1");
  c.friction = r.number("friction", 0.0, 0, kInf, false, "1");
  c.sticky = r.boolean("sticky", false);
  return c;
}

void readColliders(TableReader& top, sim::Model& m) {
  eachTable(top, "collider", [&](TableReader& r) {
    m.colliders.push_back(readVariant<sim::ColliderSpec>(r, m.dimension, "plane"));
  });
}

// Local-global factors its matrix once for one set of particles; emitters change the set.
void checkSolverFits(TableReader& top, const sim::Model& m) {
  if (m.implicitSolver != sim::Model::ImplicitSolver::ConjugateGradient && !m.emitters.empty())
    fail(*top.node("implicit_solver"),
         std::string("implicit_solver = \"") +
             (m.implicitSolver == sim::Model::ImplicitSolver::Newton ? "newton" : "local_global") +
             "\" factors a fixed set of particles once: it cannot be used with [[emitter]]s");
  // L-BFGS's line search needs an energy, which contact inside the solve has not: its colliders
  // would be projections after the step, through which a sheet falls at the frame step.
  if (m.localGlobalAcceleration == sim::Model::Acceleration::LBFGS)
    for (const sim::ColliderSpec& c : m.colliders)
      if (sim::contactInSolve(c))
        fail(*top.node("local_global_acceleration"),
             "local_global_acceleration = \"lbfgs\" takes no contact inside its solve: with a "
             "[[collider]] of restitution 0 use \"none\" or \"chebyshev\"");
}

// A top-level key that is one of a table's: `fps = 60` above every table was "unknown key
// 'fps'" with the top's keys listed, none near it. The table is named, with the line to add.
std::string tableOfKey(std::string_view key) {
  static const struct {
    const char* table;
    std::vector<std::string_view> keys;
  } tables[] = {
      {"render",
       {"width", "height", "fps", "msaa", "settled_layer", "blend", "background", "background_top",
        "background_bottom"}},
      {"render.camera", {"camera", "look_at", "fov", "near", "far", "up", "orbit", "rect"}},
      {"render.points", {"points"}},
      {"render.springs", {"springs"}},
      {"render.bloom", {"bloom"}},
      {"render.surface", {"surface"}},
      {"render.planes", {"planes"}},
      {"render.spheres", {"spheres"}},
  };
  for (const auto& t : tables)
    if (std::find(t.keys.begin(), t.keys.end(), key) != t.keys.end())
      return std::string(" at the top level; it belongs in the [") + t.table +
             "] table: put it on a line under [" + t.table + "] (docs/scene-format.md)";
  return {};
}

// One stage a table, in the order the keys are asked for: that order decides which error a
// scene with several gets first, and the list of valid keys an unknown one is told.
sim::Model readScene(const toml::table& root, const LoadOptions& options, render::View& view,
                     KeyLog& keys) {
  TableReader top(root, "", &keys);
  sim::Model m = readSettings(top, options);
  readParticles(top, m);
  readEmitters(top, m);
  requireParticles(top, m);
  readPinned(top, m);
  readForces(top, m);
  readSprings(top, m);
  readColliders(top, m);
  readTrails(top, m);
  checkSolverFits(top, m);
  view = readView(top, m);
  top.finish(tableOfKey);
  return m;
}

// A NUL byte in the first KB: an image, a video or a checkpoint given where a scene belongs,
// which toml++ would call an "invalid utf-8 sequence".
bool looksBinary(const std::string& text) {
  return text.find('\0') < 1024 || text.rfind("\x89PNG", 0) == 0;
}

LoadResult parse(const std::string& text, const std::string& name, const LoadOptions& options) {
  if (looksBinary(text))
    return badInput(
        "this is a binary file, not a scene; give a TOML text file (.toml), e.g. "
        "scenes/snow.toml",
        SourceLocation{name, 1, 1});
  // toml++ and the checked reader report by throwing; here, once, that becomes the Result.
  try {
    toml::table root = toml::parse(text, std::string_view(name));
    Scene scene;
    scene.file = name;
    scene.model = readScene(root, options, scene.view, scene.keys);
    scene.model.sourceHash = fnv1a(text.data(), text.size());
    // The keys' checks should leave nothing for this to find; it is what the step relies on.
    if (Status valid = sim::validate(scene.model); !valid)
      return badInput(valid.error().message +
                          " (a model the scene's keys make but the "
                          "simulation cannot step; please report it)",
                      SourceLocation{name});
    return scene;
  } catch (const toml::parse_error& e) {
    return badInput(std::string(e.description()),
                    SourceLocation{name, int(e.source().begin.line), int(e.source().begin.column)});
  } catch (const SceneError& e) {
    return badInput(e.message, SourceLocation{name, e.line, e.column});
  }
}

// " in it: a.toml, b.toml" for the first few scenes in a folder; nothing when it holds none.
std::string scenesIn(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec))
    if (e.path().extension() == ".toml") names.push_back(e.path().string());
  if (names.empty()) return {};
  std::sort(names.begin(), names.end());
  std::string list;
  for (std::size_t k = 0; k < std::min<std::size_t>(names.size(), 3); ++k)
    list += (k ? ", " : "") + names[k];
  return " from it (" + list + (names.size() > 3 ? ", ..." : "") + ")";
}

}  // namespace

LoadResult loadSceneFile(const std::string& path, const LoadOptions& options) {
  // A folder: the scenes in it are the likely meaning (io::readTextFile would say "give the
  // path of a regular file" and this function "give the path of a .toml scene", both).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return badInput(path + ": is a folder, not a scene file; give a .toml scene" + scenesIn(path) +
                    ", e.g. scenes/seed_projectile.toml");
  Result<std::string> text = io::readTextFile(path, kMaxSceneBytes, "scene file");
  if (!text) {  // one remedy, the scene's, in place of the reader's general one
    std::string why = text.error().message;
    const std::string general = "; give the path of a regular file";
    if (why.size() >= general.size() &&
        why.compare(why.size() - general.size(), general.size(), general) == 0)
      why.resize(why.size() - general.size());
    return badInput(why + "; give the path of a .toml scene, e.g. scenes/seed_projectile.toml");
  }
  return parse(*text, path, options);
}

LoadResult loadSceneString(const std::string& text, const std::string& name,
                           const LoadOptions& options) {
  return parse(text, name, options);
}

}  // namespace flurry::scene
