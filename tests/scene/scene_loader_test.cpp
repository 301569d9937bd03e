// Scene files: every key is read or rejected, and every error names file:line:col.
#include "scene/scene_loader.h"

#include <gtest/gtest.h>

namespace flurry::scene {
namespace {

const char* kMinimal = R"(dimension = 2
[[particle]]
position = [0, 0]
)";

// Loads text that must fail and returns the message.
std::string errorOf(const std::string& text) {
  LoadResult r = loadSceneString(text, "t.toml");
  EXPECT_FALSE(r) << "loaded although it should not";
  return r.error().text();
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

TEST(SceneLoader, MinimalSceneGetsTheDocumentedDefaults) {
  LoadResult r = loadSceneString(kMinimal, "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  const sim::Model& m = r->model;
  EXPECT_EQ(m.dimension, 2);
  EXPECT_EQ(m.duration, 10.0);
  EXPECT_EQ(m.dt, 0.01);
  EXPECT_EQ(m.method, sim::Method::SymplecticEuler);
  EXPECT_EQ(m.seed, 0u);
  EXPECT_EQ(m.masses.at(0), 1.0);
  EXPECT_TRUE(m.forces.empty());
}

TEST(SceneLoader, SeedScenesLoad) {
  for (const char* name : {"seed_projectile.toml", "seed_spring_pair.toml"}) {
    LoadResult r = loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/" + name);
    EXPECT_TRUE(r) << r.error().text();
  }
}

TEST(SceneLoader, GridAndEveryForceKindLoad) {
  LoadResult r = loadSceneString(R"(dimension = 3
seed = 5
pinned = [0]
[[grid]]
origin = [0, 1, 0]
spacing = [0.1, 0.1, 0.1]
counts = [4, 3, 2]
jitter = 0.01
[[force]]
type = "gravity"
[[force]]
type = "constant"
force = [1, 0, 0]
[[force]]
type = "wind"
velocity = [2, 0, 0]
[[force]]
type = "drag"
coefficient = 0.1
[[force]]
type = "quadratic_drag"
coefficient = 0.1
[[force]]
type = "vortex"
axis = [0, 1, 0]
[[force]]
type = "turbulence"
amplitude = 0.5
[[force]]
type = "wall"
normal = [1, 0, 0]
[[spring]]
a = 0
b = 1
stiffness = 10
[[collider]]
type = "plane"
restitution = 0.2
)",
                                 "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.particleCount(), 24u);
  EXPECT_EQ(r->model.forces.size(), 8u);
  EXPECT_NEAR(r->model.springs.at(0).rest, (r->model.positions[0] - r->model.positions[1]).norm(),
              1e-15);  // rest defaults to the initial distance
}

TEST(SceneLoader, AerodynamicForceSurfaceAndLightLoad) {
  LoadResult r = loadSceneString(R"(dimension = 3
[[grid]]
spacing = [1, 1, 0]
counts = [4, 3, 1]
[[force]]
type = "aerodynamic"
velocity = [0, 0, 2]
coefficient = 3
gust = 1.5
gust_scale = 0.5
gust_frequency = 0.3
gust_modes = 4
[render]
light = [1, 2, 3]
ambient = 0.5
[render.surface]
color = [0.1, 0.2, 0.3, 1]
)",
                                 "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.faces.size(), 2u * 3 * 2);  // two triangles a cell
  const auto& a = std::get<sim::Aerodynamic>(r->model.forces.at(0));
  EXPECT_EQ(a.velocity, sim::Vec3(0, 0, 2));
  EXPECT_EQ(a.coefficient, 3.0);
  EXPECT_EQ(a.gust, 1.5);
  EXPECT_EQ(a.gustScale, 0.5);
  EXPECT_EQ(a.gustFrequency, 0.3);
  EXPECT_EQ(a.gustModes, 4);
  EXPECT_TRUE(r->model.look.showSurface);
  EXPECT_EQ(r->model.look.light, sim::Vec3(1, 2, 3));
  EXPECT_EQ(r->model.look.ambient, 0.5);
  EXPECT_EQ(r->model.look.surfaceColor, Eigen::Vector4d(0.1, 0.2, 0.3, 1));
  // Sheets are 3D: a 2D scene has no faces to push on.
  LoadResult flat =
      loadSceneString(std::string(kMinimal) + "[[force]]\ntype = \"aerodynamic\"\n", "t.toml");
  ASSERT_FALSE(flat);
  EXPECT_NE(flat.error().text().find("3D"), std::string::npos) << flat.error().text();
}

// A sheet lying flat ([nx, 1, nz], as scenes/cloth_drape.toml drops one) has faces as an upright
// one does; a block has none.
TEST(SceneLoader, FlatAndUprightSheetsHaveFacesBlocksNone) {
  const auto facesOf = [](const char* counts) {
    LoadResult r = loadSceneString(
        std::string("dimension = 3\n[[grid]]\nspacing = [1, 1, 1]\ncounts = ") + counts + "\n",
        "t.toml");
    EXPECT_TRUE(r) << r.error().text();
    return r ? r->model.faces.size() : std::size_t(0);
  };
  EXPECT_EQ(facesOf("[4, 1, 3]"), 2u * 3 * 2);  // two triangles a cell
  EXPECT_EQ(facesOf("[4, 3, 1]"), 2u * 3 * 2);
  EXPECT_EQ(facesOf("[4, 3, 2]"), 0u);
  const LoadResult flat = loadSceneString(
      "dimension = 3\n[[grid]]\nspacing = [1, 1, 1]\n"
      "counts = [3, 1, 2]\n",
      "t.toml");
  ASSERT_TRUE(flat) << flat.error().text();
  const sim::Face& f = flat->model.faces.at(0);  // the cell at the origin, its diagonal corner
  EXPECT_EQ(flat->model.positions.at(std::size_t(f.c)), sim::Vec3(1, 0, 1));
}

TEST(SceneLoader, SpringsColourByStrainOrRejectTheValue) {
  LoadResult r = loadSceneString(
      std::string(kMinimal) + "[render.springs]\ncolor_by = \"strain\"\nstrain_scale = 0.1\n",
      "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.look.springColorBy, sim::Look::SpringColoring::Strain);
  EXPECT_EQ(r->model.look.strainScale, 0.1);
  const std::string e =
      errorOf(std::string(kMinimal) + "[render.springs]\ncolor_by = \"stress\"\n");
  EXPECT_TRUE(startsWith(e, "t.toml:5:12: unknown color_by 'stress'; valid: none, strain")) << e;
}

TEST(SceneLoader, SphereColliderLoadsAndKeepsItsOwnKeys) {
  LoadResult r = loadSceneString(std::string(kMinimal) +
                                     "[[collider]]\ntype = \"sphere\"\ncenter = [0, 1]\n"
                                     "radius = 0.5\nfriction = 0.2\n",
                                 "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  ASSERT_EQ(r->model.colliders.size(), 1u);
  const auto* ball = std::get_if<sim::SphereCollider>(&r->model.colliders[0]);
  ASSERT_NE(ball, nullptr);
  EXPECT_EQ(ball->radius, 0.5);
  EXPECT_EQ(ball->center, sim::Vec3(0, 1, 0));
  const std::string e =
      errorOf(std::string(kMinimal) + "[[collider]]\ntype = \"sphere\"\nnormal = [0, 1]\n");
  EXPECT_NE(e.find("unknown key 'normal'"), std::string::npos) << e;
  EXPECT_NE(errorOf(std::string(kMinimal) + "[[collider]]\ntype = \"sphere\"\nradius = 0\n")
                .find("radius"),
            std::string::npos);
}

TEST(SceneLoader, MalformedTomlNamesTheLine) {
  std::string e = errorOf("dimension = 2\nduration = = 3\n");
  EXPECT_TRUE(startsWith(e, "t.toml:2:")) << e;
}

TEST(SceneLoader, UnknownTopLevelKeyIsRejectedWithTheValidOnes) {
  std::string e = errorOf("dimnsion = 2\n[[particle]]\nposition = [0, 0, 0]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:1:1: unknown key 'dimnsion'")) << e;
  EXPECT_NE(e.find("dimension"), std::string::npos) << e;
}

TEST(SceneLoader, UnknownKeyInsideATableIsRejected) {
  std::string e =
      errorOf(std::string(kMinimal) + "[[force]]\ntype = \"gravity\"\nacceleraton = [0, -1]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:6:1: unknown key 'acceleraton'")) << e;
  EXPECT_NE(e.find("[[force]] #1"), std::string::npos) << e;
}

const char* kSpringPair = R"(dimension = 2
[[particle]]
position = [0, 0]
[[particle]]
position = [1, 0]
[[spring]]
a = 0
b = 1
)";

TEST(SceneLoader, AnUnknownKeyGetsTheNearestValidOneAndEachValidKeyOnce) {
  const std::string e = errorOf(std::string(kSpringPair) + "stiffness = 10\ndampng = 1\n");
  EXPECT_TRUE(startsWith(e, "t.toml:10:1: unknown key 'dampng' (did you mean 'damping'?)")) << e;
  EXPECT_NE(e.find("valid keys: a, b, stiffness, damping, rest"), std::string::npos) << e;
}

TEST(SceneLoader, ATypoOfARequiredKeyIsNamedOnItsLine) {
  const std::string e = errorOf(std::string(kSpringPair) + "stifness = 10\n");
  EXPECT_TRUE(startsWith(e, "t.toml:9:1: missing key 'stiffness'")) << e;
  EXPECT_NE(e.find("is 'stifness' a typo of it?"), std::string::npos) << e;
  // Nothing near it: the table's own line, as before.
  const std::string far = errorOf(std::string(kSpringPair) + "colour = 1\n");
  EXPECT_TRUE(startsWith(far, "t.toml:6:1: missing key 'stiffness'")) << far;
}

TEST(SceneLoader, AStepCountNoRunCanTakeIsRefusedAtDt) {
  // 1e301 steps overflowed the 64-bit step count: "-9223372036854775808 steps", exit 0.
  std::string e = errorOf("dt = 1e-300\n" + std::string(kMinimal));
  EXPECT_TRUE(startsWith(e, "t.toml:1:6: duration / dt = 10 s / 1e-300 s = 1e+301 steps")) << e;
  e = errorOf("prewarm = 1e300\n" + std::string(kMinimal));
  EXPECT_TRUE(startsWith(e, "t.toml:1:11: prewarm / dt")) << e;
  // The limit itself is allowed: 1e9 steps of 1e-8 s.
  LoadResult r = loadSceneString("dt = 1e-8\n" + std::string(kMinimal), "t.toml");
  EXPECT_TRUE(r) << r.error().text();
}

TEST(SceneLoader, AGridsSpringsAreCountedBeforeTheyAreMade) {
  // 1e7 particles pass the particle limit, but structural, shear and bend springs make ~12 each.
  const std::string e = errorOf(
      "[[grid]]\ncounts = [1000, 100, 100]\nspacing = [1, 1, 1]\nstructural = 1\nshear = 1\n"
      "bend = 1\n");
  EXPECT_TRUE(startsWith(e,
                         "t.toml:2:10: a grid may hold at most 5e7 springs, this one would "
                         "have about 1.2e+08"))
      << e;
}

TEST(SceneLoader, ABinaryFileIsToldItIsNoScene) {
  const std::string png = std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  const std::string e = errorOf(png);
  EXPECT_TRUE(startsWith(e, "t.toml:1:1: this is a binary file, not a scene")) << e;
}

TEST(SceneLoader, WrongTypeIsRejected) {
  std::string e = errorOf("dt = \"fast\"\n[[particle]]\nposition = [0, 0, 0]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:1:6: 'dt' must be a number")) << e;
}

TEST(SceneLoader, OutOfRangeValuesAreRejected) {
  EXPECT_TRUE(startsWith(errorOf("dt = 0\n[[particle]]\nposition = [0, 0, 0]\n"),
                         "t.toml:1:6: 'dt' must be > 0"));
  std::string e = errorOf("dimension = 2\n[[particle]]\nposition = [0, 0]\nmass = -1\n");
  EXPECT_TRUE(startsWith(e, "t.toml:4:8: 'mass' must be > 0 (kg), got -1")) << e;
  e = errorOf("dimension = 4\n[[particle]]\nposition = [0, 0]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:1:13: 'dimension' must be in [2, 3]")) << e;
  e = errorOf(
      std::string(kMinimal) +
      "[[particle]]\nposition = [1, 0]\n[[spring]]\na = 0\nb = 1\nstiffness = 1\nrest = -0.5\n");
  EXPECT_TRUE(startsWith(e, "t.toml:10:8: 'rest' must be >= 0")) << e;
}

TEST(SceneLoader, SpringNamingAMissingParticleIsRejected) {
  std::string e = errorOf(std::string(kMinimal) + "[[spring]]\na = 0\nb = 5\nstiffness = 1\n");
  EXPECT_TRUE(startsWith(e, "t.toml:6:5: 'b' = 5 names no particle; the scene has 1")) << e;
}

TEST(SceneLoader, WrongVectorLengthIsRejected) {
  std::string e = errorOf("dimension = 2\n[[particle]]\nposition = [0, 0, 0]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:3:12: 'position' must be an array of 2 numbers")) << e;
}

TEST(SceneLoader, UnknownMethodListsTheValidOnes) {
  std::string e = errorOf("method = \"rk5\"\n[[particle]]\nposition = [0, 0, 0]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:1:10: unknown method 'rk5'; valid: euler, symplectic_euler"))
      << e;
}

TEST(SceneLoader, LocalGlobalAccelerationAndToleranceLoad) {
  LoadResult r = loadSceneString(
      std::string("implicit_solver = \"local_global\"\nlocal_global_iterations = 50\n"
                  "local_global_acceleration = \"chebyshev\"\nlocal_global_rho = 0.99\n"
                  "local_global_tolerance = 1e-6\n") +
          kMinimal,
      "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.localGlobalAcceleration, sim::Model::Acceleration::Chebyshev);
  EXPECT_EQ(r->model.localGlobalRho, 0.99);
  EXPECT_EQ(r->model.localGlobalTolerance, 1e-6);
}

TEST(SceneLoader, LocalGlobalKeysAreRefusedWhereTheyMeanNothing) {
  std::string e = errorOf(std::string("local_global_tolerance = 1e-6\n") + kMinimal);
  EXPECT_TRUE(startsWith(e,
                         "t.toml:1:26: 'local_global_tolerance' only applies with "
                         "implicit_solver = \"local_global\""))
      << e;
  const std::string lg = "implicit_solver = \"local_global\"\n";
  e = errorOf(lg + "local_global_acceleration = \"anderson\"\n" + kMinimal);
  EXPECT_TRUE(startsWith(e, "t.toml:2:29:")) << e;
  EXPECT_NE(e.find("none, chebyshev, lbfgs"), std::string::npos) << e;
  e = errorOf(lg + "local_global_rho = 0.9\n" + kMinimal);
  EXPECT_TRUE(startsWith(e,
                         "t.toml:2:20: 'local_global_rho' only applies with "
                         "local_global_acceleration = \"chebyshev\""))
      << e;
  e = errorOf(lg + "local_global_acceleration = \"chebyshev\"\nlocal_global_rho = 1\n" + kMinimal);
  EXPECT_TRUE(startsWith(e, "t.toml:3:20: 'local_global_rho' must be > 0 and <= 0.9999")) << e;
  e = errorOf(lg + "local_global_tolerance = 0\n" + kMinimal);
  EXPECT_TRUE(startsWith(e, "t.toml:2:26: 'local_global_tolerance' must be > 0 (m)")) << e;
}

TEST(SceneLoader, LbfgsAndNewtonLoad) {
  LoadResult r = loadSceneString(
      std::string("implicit_solver = \"local_global\"\nlocal_global_acceleration = \"lbfgs\"\n"
                  "local_global_history = 8\n") +
          kMinimal,
      "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.localGlobalAcceleration, sim::Model::Acceleration::LBFGS);
  EXPECT_EQ(r->model.localGlobalHistory, 8);
  r = loadSceneString(std::string("implicit_solver = \"newton\"\nnewton_iterations = 30\n"
                                  "newton_tolerance = 1e-10\n") +
                          kMinimal,
                      "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.implicitSolver, sim::Model::ImplicitSolver::Newton);
  EXPECT_EQ(r->model.newtonIterations, 30);
  EXPECT_EQ(r->model.newtonTolerance, 1e-10);
}

TEST(SceneLoader, TheGlobalSolveIsDirectUnlessMultigridIsAskedForByAKnownName) {
  const std::string lg = "implicit_solver = \"local_global\"\n";
  LoadResult r = loadSceneString(lg + kMinimal, "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.localGlobalSolve, sim::Model::GlobalSolve::Direct);
  r = loadSceneString(lg + "local_global_solve = \"multigrid\"\n" + kMinimal, "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  EXPECT_EQ(r->model.localGlobalSolve, sim::Model::GlobalSolve::Multigrid);
  std::string e = errorOf(lg + "local_global_solve = \"amg\"\n" + kMinimal);
  EXPECT_TRUE(startsWith(e, "t.toml:2:22:")) << e;
  EXPECT_NE(e.find("direct, multigrid"), std::string::npos) << e;
  e = errorOf("local_global_solve = \"multigrid\"\n" + std::string(kMinimal));
  EXPECT_TRUE(startsWith(e,
                         "t.toml:1:22: 'local_global_solve' only applies with "
                         "implicit_solver = \"local_global\""))
      << e;
}

TEST(SceneLoader, LbfgsAndNewtonKeysAreRefusedWhereTheyMeanNothing) {
  const std::string lg = "implicit_solver = \"local_global\"\n";
  std::string e = errorOf(lg + "local_global_history = 5\n" + kMinimal);
  EXPECT_TRUE(startsWith(e,
                         "t.toml:2:24: 'local_global_history' only applies with "
                         "local_global_acceleration = \"lbfgs\""))
      << e;
  e = errorOf(lg + "local_global_acceleration = \"lbfgs\"\nlocal_global_history = 65\n" + kMinimal);
  EXPECT_TRUE(startsWith(e, "t.toml:3:24: 'local_global_history' must be")) << e;
  e = errorOf(lg + "newton_tolerance = 1e-9\n" + kMinimal);
  EXPECT_TRUE(startsWith(e,
                         "t.toml:2:20: 'newton_tolerance' only applies with "
                         "implicit_solver = \"newton\""))
      << e;
  e = errorOf(
      "dimension = 2\nimplicit_solver = \"newton\"\n[[emitter]]\nrate = 10\nlifetime = 1\n"
      "box_min = [0, 0]\n");
  EXPECT_NE(e.find("implicit_solver = \"newton\" factors a fixed set"), std::string::npos) << e;
}

// Contact inside the local/global solve needs plain or Chebyshev iterations; a bouncing
// collider (restitution) is a response after the step, which L-BFGS may have.
TEST(SceneLoader, LbfgsWithAColliderItCannotHoldIsRefused) {
  const std::string lbfgs =
      "implicit_solver = \"local_global\"\nlocal_global_acceleration = \"lbfgs\"\n";
  std::string e = errorOf(lbfgs + kMinimal + "[[collider]]\ntype = \"sphere\"\n");
  EXPECT_TRUE(startsWith(e,
                         "t.toml:2:29: local_global_acceleration = \"lbfgs\" takes no contact "
                         "inside its solve"))
      << e;
  LoadResult r = loadSceneString(
      lbfgs + kMinimal + "[[collider]]\ntype = \"plane\"\nrestitution = 0.5\n", "t.toml");
  EXPECT_TRUE(r) << r.error().text();
}

TEST(SceneLoader, MissingFileSaysSo) {
  LoadResult r = loadSceneFile("/nonexistent/scene.toml");
  EXPECT_FALSE(r);
  EXPECT_TRUE(startsWith(r.error().text(), "/nonexistent/scene.toml: cannot read the scene file"))
      << r.error().text();
}

TEST(SceneLoader, EmitterAndGridSizesAreCheckedBeforeAnyAllocation) {
  std::string e = errorOf("[[emitter]]\nrate = 1e8\nlifetime = 10\nbox_min = [0, 0, 0]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:2:8: rate x lifetime = 1e+09 particles alive at once")) << e;
  e = errorOf("[[emitter]]\nrate = 10\nlifetime = -1\nbox_min = [0, 0, 0]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:3:12: 'lifetime' must be > 0 (s)")) << e;
  e = errorOf("[[grid]]\nspacing = [1, 1, 1]\ncounts = [0, 4, 4]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:3:11: 'counts' entries must be integers >= 1")) << e;
  e = errorOf("[[grid]]\nspacing = [1, 1, 1]\ncounts = [100000, 100000, 1]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:3:10: a grid may hold at most 1e7 particles")) << e;
  e = errorOf("[[emitter]]\nrate = 10\nlifetime = 1\nbox_min = [0, 0, 0]\nbox_max = [1, -1, 1]\n");
  EXPECT_NE(e.find("'box_max' must be >= 'box_min'"), std::string::npos) << e;
}

// Sizes that used to slip through (issue 18, findings 2 and 4): three grid counts whose product
// overflows an int64 (it wrapped to 0 and passed), and a pool whose capacity, a double of 1e20,
// became a 1-slot pool as an integer; a pool too big names its own table, not the file's 1:1.
TEST(SceneLoader, HugeGridsAndPoolsAreRefusedNotWrapped) {
  std::string e =
      errorOf("[[grid]]\nspacing = [1, 1, 1]\ncounts = [67108864, 67108864, 67108864]\n");
  EXPECT_TRUE(startsWith(e, "t.toml:3:10: a grid may hold at most 1e7 particles, this one has 3"))
      << e;
  const std::string pool = R"([[emitter]]
rate = 10
lifetime = 1
box_min = [0, 0, 0]
burst = "sparks"
burst_count = 100000

[[emitter]]
name = "sparks"
lifetime = LIFETIME
box_min = [0, 0, 0]
)";
  for (const char* lifetime : {"1e14", "1e4"}) {
    std::string text = pool;
    text.replace(text.find("LIFETIME"), 8, lifetime);
    e = errorOf(text);
    EXPECT_TRUE(startsWith(e, "t.toml:8:1: pool 'sparks' would hold ")) << lifetime << ": " << e;
    EXPECT_NE(e.find("at most 2e7 in all"), std::string::npos) << e;
  }
}

TEST(SceneLoader, EmitterNameMustBeAString) {
  std::string e = errorOf("[[emitter]]\nname = 3\nrate = 1\nlifetime = 1\n");
  EXPECT_TRUE(startsWith(e, "t.toml:2:8: 'name' must be a string")) << e;
}

TEST(SceneLoader, SceneWithoutParticlesIsRejected) {
  EXPECT_NE(errorOf("dimension = 2\n").find("no particles"), std::string::npos);
}

// Three particles in a row (lines 1 to 7); a [[trail]] table follows from line 8.
const std::string kThree =
    std::string(kMinimal) + "[[particle]]\nposition = [1, 0]\n[[particle]]\nposition = [2, 0]\n";

// [[trail]] chooses particles by index (kept sorted) or every n-th, for seconds or the whole path.
TEST(SceneLoader, TrailsChooseParticlesByIndexOrEveryNth) {
  auto r = loadSceneString(kThree +
                               "[[grid]]\ncounts = [7, 1]\nspacing = [1, 1]\n"
                               "[[trail]]\nevery = 3\nlength = \"all\"\n"
                               "[[trail]]\nparticles = [7, 2]\nlength = 0.5\n"
                               "color = [1, 0.8, 0.2]\n",
                           "t.toml");
  ASSERT_TRUE(r) << r.error().text();
  const std::vector<sim::Trail>& t = r->model.trails;
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].particles, (std::vector<int>{0, 3, 6, 9}));
  EXPECT_EQ(t[0].length, sim::Trail::kWholePath);
  EXPECT_FALSE(t[0].color);
  EXPECT_EQ(t[1].particles, (std::vector<int>{2, 7}));
  EXPECT_EQ(t[1].length, 0.5);
  ASSERT_TRUE(t[1].color);
  EXPECT_EQ(*t[1].color, Eigen::Vector4d(1, 0.8, 0.2, 1));
}

TEST(SceneLoader, TrailErrorsNameTheirPlace) {
  const std::string trail = kThree + "[[trail]]\n";
  const std::pair<std::string, std::string> cases[] = {
      {"particles = [1, 70]\nlength = 1\n",
       "t.toml:9:17: particle 70 does not exist; the scene has 3 (indices 0 to 2) (in [[trail]] "
       "#1)"},
      {"particles = [1, 1]\nlength = 1\n", "t.toml:9:17: particle 1 is listed twice"},
      {"particles = []\nlength = 1\n", "t.toml:9:13: 'particles' must be a non-empty array"},
      {"particles = [1]\nevery = 2\nlength = 1\n",
       "t.toml:10:9: give 'particles' or 'every', not both"},
      {"length = 1\n", "t.toml:8:1: missing key 'particles' (particle indices) or 'every'"},
      {"every = 0\nlength = 1\n", "t.toml:9:9: 'every' must be in [1, "},
      {"every = 1\n", "t.toml:8:1: missing key 'length', the seconds of history drawn"},
      {"every = 1\nlength = -1\n",
       "t.toml:10:10: 'length' must be the seconds of history drawn (a number > 0) or \"all\" "
       "(the whole path), got -1"},
      {"every = 1\nlength = \"forever\"\n", "t.toml:10:10: 'length' must be the seconds"},
      {"every = 1\nlength = 1\ncolor = [2, 0, 0]\n", "t.toml:11:10: 'color' must be [r, g, b]"},
      {"every = 1\nlength = 1e6\n", "t.toml:8:1: the trails would keep 3e+08 samples"},
      // The real figures, 3 particles x 1e8 or 1e11 samples (it said 3e+07, capped, for both).
      {"every = 1\nlength = 1e9\n", "t.toml:8:1: the trails would keep 3e+11 samples"},
      {"every = 1\nlength = 1\nwidth = 2\n", "t.toml:11:1: unknown key 'width'"},
  };
  for (const auto& [keys, says] : cases) {
    const std::string e = errorOf(trail + keys);
    EXPECT_TRUE(startsWith(e, says)) << keys << "gave: " << e;
  }
  // Emitted particles have trails of their own ('trail' in [[emitter]]), not [[trail]]s.
  const std::string e =
      errorOf("[[emitter]]\nrate = 1\nlifetime = 1\n[[trail]]\nevery = 1\nlength = 1\n");
  EXPECT_TRUE(startsWith(e, "t.toml:5:9: a trail follows [[particle]] and [[grid]] particles"))
      << e;
}

}  // namespace
}  // namespace flurry::scene

namespace flurry {
namespace {

// The colliders become the scenery the renderer draws under the particles; [render.planes] and
// [render.spheres] style them or turn them off.
TEST(SceneLoader, CollidersAreCopiedIntoTheSceneryUnlessTurnedOff) {
  const std::string base =
      "dimension = 3\n[[particle]]\nposition = [0, 2, 0]\n"
      "[[collider]]\ntype = \"plane\"\npoint = [0, -1, 0]\nnormal = [0, 2, 0]\n"
      "[[collider]]\ntype = \"sphere\"\ncenter = [1, 0, 0]\nradius = 0.5\n";
  auto shown = scene::loadSceneString(base + "[render.planes]\ngrid = 0.25\nfade = 9\n", "a.toml");
  ASSERT_TRUE(shown) << shown.error().text();
  const render::Scenery& s = shown->view.scenery;
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_EQ(s.planes[0].normal, Eigen::Vector3f(0, 1, 0));  // made unit
  EXPECT_EQ(s.planes[0].point, Eigen::Vector3f(0, -1, 0));
  ASSERT_EQ(s.balls.size(), 1u);
  EXPECT_EQ(s.balls[0].center, Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(s.balls[0].radius, 0.5f);
  EXPECT_EQ(s.gridSpacing, 0.25f);
  EXPECT_EQ(s.fade, 9.0f);
  auto hidden = scene::loadSceneString(
      base + "[render.planes]\nshow = false\n[render.spheres]\nshow = false\n", "b.toml");
  ASSERT_TRUE(hidden) << hidden.error().text();
  EXPECT_TRUE(hidden->view.scenery.empty());
  auto typo = scene::loadSceneString(base + "[render.planes]\ngird = 1\n", "c.toml");
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().text().find("grid"), std::string::npos) << typo.error().text();
}

// [render.planes] fog fades the planes and the points on them; it replaces the planes' fade, so
// a scene giving both is refused at the fade, which would otherwise be silently ignored.
TEST(SceneLoader, FogIsReadAndRefusedBesideThePlanesFade) {
  const std::string base =
      "dimension = 3\n[[particle]]\nposition = [0, 2, 0]\n[[collider]]\ntype = \"plane\"\n";
  auto fog = scene::loadSceneString(base + "[render.planes]\nfog = 32\n", "a.toml");
  ASSERT_TRUE(fog) << fog.error().text();
  EXPECT_EQ(fog->view.scenery.fog, 32.0f);
  auto none = scene::loadSceneString(base, "b.toml");
  ASSERT_TRUE(none) << none.error().text();
  EXPECT_EQ(none->view.scenery.fog, 0.0f);  // off by default: the planes' own fade
  auto both = scene::loadSceneString(base + "[render.planes]\nfog = 32\nfade = 9\n", "c.toml");
  ASSERT_FALSE(both);
  EXPECT_NE(both.error().text().find("c.toml:8:"), std::string::npos) << both.error().text();
  EXPECT_NE(both.error().text().find("give one"), std::string::npos) << both.error().text();
}

// [[plot]] reads a series against time; an unknown series is refused at its place.
TEST(SceneLoader, PlotsNameTheirSeries) {
  const std::string base = "dimension = 2\n[[particle]]\nposition = [0, 0]\n";
  auto ok = scene::loadSceneString(
      base + "[[plot]]\nseries = \"kinetic\"\nanchor = \"bottom_right\"\nsize = [300, 150]\n",
      "p.toml");
  ASSERT_TRUE(ok) << ok.error().text();
  ASSERT_EQ(ok->view.plots.size(), 1u);
  EXPECT_EQ(ok->view.plots[0].series, "kinetic");
  EXPECT_EQ(ok->view.plots[0].size, Eigen::Vector2f(300, 150));
  auto bad = scene::loadSceneString(base + "[[plot]]\nseries = \"enrgy\"\n", "q.toml");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().text().rfind("q.toml:5:10: unknown series 'enrgy'", 0), 0u)
      << bad.error().text();
  auto distance = scene::loadSceneString(
      "dt = 0.01\n" + base + "[[plot]]\nseries = \"distance\"\nreference_method = \"midpoint\"\n",
      "d.toml");
  ASSERT_TRUE(distance) << distance.error().text();
  EXPECT_EQ(distance->view.plots[0].referenceMethod, "midpoint");
  EXPECT_EQ(distance->view.plots[0].referenceDt, 0.0);  // a tenth of the run's, when drawn
  auto misplaced = scene::loadSceneString(
      base + "[[plot]]\nseries = \"energy\"\nreference_dt = 0.01\n", "e.toml");
  ASSERT_FALSE(misplaced);
  EXPECT_EQ(misplaced.error().text().rfind(
                "e.toml:6:16: 'reference_dt' only applies with series = \"distance\"", 0),
            0u)
      << misplaced.error().text();
  auto emitted = scene::loadSceneString(
      "dimension = 2\n[[emitter]]\nrate = 10\nlifetime = 1\n[[plot]]\nseries = \"distance\"\n",
      "m.toml");
  ASSERT_FALSE(emitted);
  EXPECT_NE(
      emitted.error().text().find("m.toml:6:10: series = \"distance\" compares each particle"),
      std::string::npos)
      << emitted.error().text();
  auto method = scene::loadSceneString(
      base + "[[plot]]\nseries = \"distance\"\nreference_method = \"rk5\"\n", "r.toml");
  ASSERT_FALSE(method);
  EXPECT_NE(method.error().text().find("r.toml:6:20: unknown reference_method 'rk5'"),
            std::string::npos)
      << method.error().text();
}

}  // namespace
}  // namespace flurry
