// Force laws, Jacobians, constraints and flow fields.
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "scene/scene_loader.h"
#include "sim/cosine.h"
#include "sim/random.h"
#include "sim/system.h"
#include "support.h"

namespace flurry::sim {
namespace {

// A random 3D spring network: 40 particles, 120 springs with damping, random velocities.
Model randomNetwork(std::uint64_t seed) {
  Model m;
  m.dimension = 3;
  auto u = [&](std::uint64_t i, std::uint64_t c) { return uniform01(hashCounter(seed, 7, i, c)); };
  for (int i = 0; i < 40; ++i) {
    m.positions.emplace_back(u(i, 0) * 4 - 2, u(i, 1) * 4 - 2, u(i, 2) * 4 - 2);
    m.velocities.emplace_back(u(i, 3) - 0.5, u(i, 4) - 0.5, u(i, 5) - 0.5);
    m.masses.push_back(0.5 + u(i, 6));
  }
  for (int j = 0; j < 120; ++j) {
    int a = int(u(100 + j, 0) * 40), b = (a + 1 + int(u(100 + j, 1) * 39)) % 40;
    m.springs.push_back(Spring{a, b, 10 + 50 * u(100 + j, 2), u(100 + j, 3), 2 * u(100 + j, 4)});
  }
  return m;
}

TEST(Springs, ConserveLinearMomentum) {
  Model m = randomNetwork(3);
  System<double> sys(m);
  State<double> s = sys.initialState(m);
  std::vector<double> f(s.dofs());
  sys.forces(s, 0, s.x(), s.v(), f.data());
  double largest = 0;
  for (double fi : f) largest = std::max(largest, std::abs(fi));
  for (int k = 0; k < 3; ++k) {
    double sum = 0;
    for (std::size_t i = 0; i < s.count; ++i) sum += f[k * s.count + i];
    // Each spring adds +f and -f exactly; only the order of the additions rounds.
    EXPECT_LT(std::abs(sum), 1e-12 * largest * s.count) << "component " << k;
  }
}

// Largest difference between an analytic Jacobian (of x or of v) and central differences of the
// forces, and the analytic matrix's asymmetry.
struct JacobianCheck {
  double worst, asymmetry;
};
JacobianCheck checkJacobian(const Model& m, bool wrtVelocity) {
  System<double> sys(m);
  State<double> s = sys.initialState(m);
  const int N = int(s.dofs());
  JacobianTriplets<double> jac;
  sys.jacobians(s, 0, s.x(), s.v(), jac);
  const auto& triplets = wrtVelocity ? jac.dfdv : jac.dfdx;
  Eigen::SparseMatrix<double> sparse(N, N);
  sparse.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::MatrixXd J(sparse);
  const double h = 1e-6;
  double worst = 0;
  for (int d = 0; d < N; ++d) {
    State<double> plus = s, minus = s;
    (wrtVelocity ? plus.v() : plus.x())[d] += h;
    (wrtVelocity ? minus.v() : minus.x())[d] -= h;
    Eigen::VectorXd fp(N), fm(N);
    sys.forces(plus, 0, plus.x(), plus.v(), fp.data());
    sys.forces(minus, 0, minus.x(), minus.v(), fm.data());
    worst = std::max(worst, ((fp - fm) / (2 * h) - J.col(d)).cwiseAbs().maxCoeff());
  }
  return {worst, (J - J.transpose()).cwiseAbs().maxCoeff()};
}

// The velocity Jacobians the implicit solver uses (spring damping, quadratic drag), against
// central differences (h = 1e-6) of the forces: both are exact and symmetric. Truncation
// ~h^2 times the third derivative ~ 1e-11, rounding ~1e-16 |f| / h ~ 1e-9.
TEST(Springs, VelocityJacobiansMatchFiniteDifferences) {
  Model m = randomNetwork(5);
  m.forces = {QuadraticDrag{0.3}};
  JacobianCheck c = checkJacobian(m, true);
  EXPECT_LT(c.worst, 1e-6);
  EXPECT_LT(c.asymmetry, 1e-15);
}

// Springs under tension: the position Jacobian is exact (the clamp acts on compressed springs
// only) and symmetric. Damping is off, because its dx part is deliberately left out.
// k up to 60 N/m: truncation ~ k h^2 / L^2, rounding ~ 1e-16 |f| / h, both far below 1e-5.
TEST(Springs, UndampedJacobianInXIsExact) {
  Model m = randomNetwork(9);
  for (Spring& s : m.springs) {
    s.damping = 0;
    s.rest = 0.5 * (m.positions[s.a] - m.positions[s.b]).norm();
  }
  JacobianCheck c = checkJacobian(m, false);
  EXPECT_LT(c.worst, 1e-5);
  EXPECT_LT(c.asymmetry, 1e-15);
}

TEST(Constraints, PinnedParticlesNeverMove) {
  for (Method method : kAllMethods) {
    Model m = randomNetwork(11);
    m.forces = {Gravity{Vec3(0, -9.81, 0)}, LinearDrag{0.1}};
    m.pinned = {0, 7};
    m.dt = 0.002;
    m.method = method;
    auto s = test::runSteps(m, 200);
    for (int p : m.pinned) {
      EXPECT_EQ(s->position(p), m.positions[p]) << methodName(method);  // bit for bit
      EXPECT_EQ(s->velocity(p), Vec3::Zero()) << methodName(method);
    }
    EXPECT_NE(s->position(1), m.positions[1]);  // the others do move
  }
}

TEST(Constraints, GroundPlaneBouncesWithRestitutionAndNothingGoesBelow) {
  Model m;
  m.dimension = 2;
  m.dt = 1e-3;
  m.method = Method::SymplecticEuler;
  m.positions = {Vec3(0, 1, 0)};
  m.velocities = {Vec3(0, 0, 0)};
  m.masses = {1};
  m.forces = {Gravity{Vec3(0, -10, 0)}};
  m.colliders = {PlaneCollider{Vec3::Zero(), Vec3(0, 1, 0), 0.5, 0.0}};
  auto s = Simulation::create(m);
  double before = 0, after = 0;
  for (int i = 0; i < 3000; ++i) {
    double vy = s->velocity(0).y();
    s->step();
    ASSERT_GE(s->position(0).y(), 0.0) << "step " << i;
    if (vy < -1 && s->velocity(0).y() > 0 && before == 0) {
      before = vy + m.dt * -10;  // the velocity that hit the ground this step
      after = s->velocity(0).y();
    }
  }
  ASSERT_LT(before, 0);
  EXPECT_NEAR(after, -0.5 * before, 1e-9);  // v_n' = -e v_n, e = 0.5
}

// A sphere collider: a particle falling onto its top, off-centre, is never found inside after a
// step (projection is exact up to rounding of |x - c|) and, frictionless, slides off the side.
TEST(Constraints, NothingStaysInsideASphereAndItSlidesOffFrictionless) {
  Model m;
  m.dimension = 3;
  m.dt = 1.0 / 60;  // the frame step: a projection holds at any dt
  m.method = Method::SymplecticEuler;
  m.positions = {Vec3(0.1, 2, 0.05)};
  m.velocities = {Vec3::Zero()};
  m.masses = {0.001};
  m.forces = {Gravity{Vec3(0, -9.81, 0)}};
  m.colliders = {SphereCollider{Vec3(0, 1, 0), 0.5, 0.0, 0.0}};
  auto s = Simulation::create(m);
  double closest = 1e9;
  for (int i = 0; i < 240; ++i) {
    s->step();
    const double r = (s->position(0) - Vec3(0, 1, 0)).norm();
    ASSERT_GE(r, 0.5 - 1e-12) << "step " << i;
    closest = std::min(closest, r);
  }
  EXPECT_LT(closest, 0.5 + 1e-9);      // it did touch
  EXPECT_LT(s->position(0).y(), 0.0);  // and fell past the sphere
  EXPECT_GT(std::hypot(s->position(0).x(), s->position(0).z()), 0.5);
}

// scenes/cloth_drape.toml: implicit cloth at the frame step over a ball and the ground. After
// 3 s every particle is outside the ball and above the ground (to rounding), and the sheet
// rests on the ball: its highest particle is within 5 cm of the ball's top.
TEST(Constraints, ClothDrapeSceneStaysOutsideTheBallAndAboveTheGround) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/cloth_drape.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  const SphereCollider ball = std::get<SphereCollider>(loaded->model.colliders.at(0));
  auto s = Simulation::create(loaded->model);
  for (int step = 0; step < 180; ++step) s->step();
  double top = -1e9;
  for (std::size_t i = 0; i < s->particleCount(); ++i) {
    const Vec3 x = s->position(i);
    EXPECT_GE((x - ball.center).norm(), ball.radius - 1e-9) << i;
    EXPECT_GE(x.y(), -1e-12) << i;
    top = std::max(top, x.y());
  }
  EXPECT_NEAR(top, ball.center.y() + ball.radius, 0.05);
}

TEST(Constraints, SphereReflectsTheNormalVelocityWithRestitution) {
  Model m;
  m.dimension = 2;
  m.dt = 0.01;
  m.method = Method::SymplecticEuler;
  m.positions = {Vec3(1.005, 0, 0)};  // reaches 0.985 from the centre in one step: inside
  m.velocities = {Vec3(-2, 0, 0)};
  m.masses = {1};
  m.colliders = {SphereCollider{Vec3::Zero(), 1.0, 0.5, 0.0}};
  auto s = test::runSteps(m, 1);
  EXPECT_NEAR(s->position(0).x(), 1.0, 1e-12);  // projected to the surface
  EXPECT_NEAR(s->velocity(0).x(), 1.0, 1e-12);  // v_n' = -e v_n
}

TEST(Constraints, GroundFrictionRemovesTangentialVelocityAsCoulomb) {
  Model m;
  m.dimension = 2;
  m.dt = 0.01;
  m.method = Method::SymplecticEuler;
  m.positions = {Vec3(0, 0.001, 0)};
  m.velocities = {Vec3(2, -1, 0)};
  m.masses = {1};
  m.colliders = {PlaneCollider{Vec3::Zero(), Vec3(0, 1, 0), 0.0, 0.5}};
  auto s = test::runSteps(m, 1);
  // Normal impulse (1 + e) |v_n| = 1 m/s; friction removes mu * 1 = 0.5 m/s of the 2 m/s.
  EXPECT_NEAR(s->velocity(0).x(), 1.5, 1e-12);
  EXPECT_NEAR(s->velocity(0).y(), 0.0, 1e-12);
  EXPECT_NEAR(s->position(0).y(), 0.0, 1e-12);
}

TEST(Forces, PenaltyWallPushesOutAlongItsNormal) {
  Model m;
  m.dimension = 3;
  m.positions = {Vec3(0, -0.01, 0), Vec3(0, 0.5, 0)};
  m.velocities = {Vec3(0, -1, 0), Vec3::Zero()};
  m.masses = {1, 1};
  m.forces = {PenaltyWall{Vec3::Zero(), Vec3(0, 2, 0), 1000, 3}};  // normal need not be unit
  System<double> sys(m);
  State<double> s = sys.initialState(m);
  std::vector<double> f(s.dofs());
  sys.forces(s, 0, s.x(), s.v(), f.data());
  EXPECT_NEAR(f[1 * 2 + 0], 1000 * 0.01 + 3 * 1, 1e-12);  // -(k d + c v.n) n
  EXPECT_EQ(f[1 * 2 + 1], 0.0);                           // outside: no force
}

// m v' = m g - c |v| v has terminal speed sqrt(m g / c).
TEST(Forces, QuadraticDragReachesTerminalSpeed) {
  Model m;
  m.dimension = 3;
  m.dt = 1e-3;
  m.method = Method::RK4;
  m.positions = {Vec3::Zero()};
  m.velocities = {Vec3::Zero()};
  m.masses = {0.002};
  m.forces = {Gravity{Vec3(0, -9.81, 0)}, QuadraticDrag{0.02}};
  auto s = test::runSteps(m, 5000);
  EXPECT_NEAR(-s->velocity(0).y(), std::sqrt(0.002 * 9.81 / 0.02), 1e-9);
}

// Divergence by central differences: truncation ~h^2 times the third derivative, rounding
// ~1e-16 |u| / h. With h = 1e-5 and fields of ~1 m/s varying over >= 0.1 m (the vortex core)
// both stay below 1e-8, while the velocity gradients are ~1 to 100 /s: 1e-6 is zero.
template <typename Flow>
double divergence(const Flow& spec, const Model& m, const Vec3& x, double t) {
  const double h = 1e-5;
  double div = 0;
  for (int k = 0; k < m.dimension; ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = h;
    div += (flowVelocity(spec, m, x + e, t)[k] - flowVelocity(spec, m, x - e, t)[k]) / (2 * h);
  }
  return div;
}

TEST(Flow, VortexAndTurbulenceAreDivergenceFree) {
  for (int dim : {2, 3}) {
    Model m;
    m.dimension = dim;
    m.seed = 42;
    Turbulence turb;
    turb.amplitude = 1.0;
    Vortex vortex;
    vortex.axis = Vec3(1, 1, 1);
    auto check = [&](const auto& spec) {
      double speed = 0;
      for (int j = 0; j < 50; ++j) {
        auto u = [&](int c) { return uniform01(hashCounter(1, dim, j, c)) * 4 - 2; };
        Vec3 x(u(0), u(1), dim == 3 ? u(2) : 0);
        EXPECT_LT(std::abs(divergence(spec, m, x, 0.7 * j)), 1e-6);
        speed += flowVelocity(spec, m, x, 0.7 * j).norm();
      }
      EXPECT_GT(speed / 50, 0.1);  // the field is not trivially zero
    };
    check(turb);
    check(vortex);
  }
}

// cosTurns(t) = cos(2 pi t) in float. sim/cosine.h states 1.43e-7 as the largest error over every
// float in [0, 1/2], which covers every reduced argument; here every 613th of them, their
// negatives and shifts by whole turns (up to 2^20, where a float still has 3 fractional bits).
// The reference is cos in double of the exactly reduced argument (error ~1e-16). 1.5e-7 is the
// stated bound rounded up.
TEST(Cosine, CosTurnsIsWithinItsStatedBound) {
  const double twoPi = 2 * 3.14159265358979323846;
  double worst = 0;
  for (std::uint32_t bits = 0;; bits += 613) {
    float r;
    std::memcpy(&r, &bits, sizeof r);
    if (r > 0.5f) break;
    for (float turns : {0.0f, 3.0f, -17.0f, 1024.0f, -1048576.0f}) {
      for (float t : {r + turns, -r + turns}) {
        const double reduced = double(t) - std::nearbyint(double(t));  // exact
        worst = std::max(worst, std::abs(double(cosTurns(t)) - std::cos(twoPi * reduced)));
      }
    }
  }
  EXPECT_LT(worst, 1.5e-7);
  EXPECT_EQ(cosTurns(0.0f), 1.0f);
  EXPECT_EQ(cosTurns(0.5f), -1.0f);
}

// Float storage evaluates the turbulence in float, in turns, with cosTurns; it must agree with
// the double field of flowVelocity at the same (float) positions. Each mode's phase rounds at
// about ulp(16) = 2e-6 turns (|k.x| / 2 pi < 16 here: k < 1.5 * 2 pi / m, |x| < 5 * sqrt(3) m),
// 1.2e-5 rad, and its cosine by 1.5e-7, on |dir| < 1 m/s for 16 modes of unit RMS amplitude:
// 16 * 1.3e-5 = 2e-4 m/s in the worst case, times coupling 1. Particles with 1/m = 0 are skipped.
TEST(Flow, FloatTurbulenceMatchesTheDoubleField) {
  for (int dim : {2, 3}) {
    Model m;
    m.dimension = dim;
    m.seed = 9;
    m.precision = Precision::Float;
    for (int i = 0; i < 600; ++i) {
      auto u = [&](int c) { return uniform01(hashCounter(5, dim, i, c)) * 10 - 5; };
      m.positions.emplace_back(u(0), u(1), dim == 3 ? u(2) : 0);
      m.velocities.emplace_back(0.1 * u(3), 0.1 * u(4), dim == 3 ? 0.1 * u(5) : 0);
      m.masses.push_back(1);
    }
    m.pinned = {7};
    Turbulence turb;
    turb.coupling = 1;
    m.forces = {turb};
    System<float> sys(m);
    State<float> s = sys.initialState(m);
    std::vector<float> f(s.dofs());
    const double t = 123.4;  // far from 0: the time part must not cost phase resolution
    sys.forces(s, t, s.x(), s.v(), f.data());
    double worst = 0;
    for (std::size_t i = 0; i < s.count; ++i) {
      Vec3 x = Vec3::Zero(), v = Vec3::Zero();
      for (int k = 0; k < dim; ++k) {
        x[k] = s.x(i, k);
        v[k] = s.v(i, k);
      }
      const Vec3 expected = turb.coupling * (flowVelocity(turb, m, x, t) - v);
      for (int k = 0; k < dim; ++k) {
        const double got = f[k * s.count + i];
        if (i == 7)
          EXPECT_EQ(got, 0.0) << "a pinned particle is skipped";
        else
          worst = std::max(worst, std::abs(got - expected[k]));
      }
    }
    EXPECT_LT(worst, 2e-4) << "dimension " << dim;
  }
}

TEST(Model, OnlyWhatTheSceneNamesIsBuilt) {
  Model m;
  m.dimension = 2;
  m.positions = {Vec3::Zero()};
  m.velocities = {Vec3::Zero()};
  m.masses = {1};
  m.forces = {Gravity{}, LinearDrag{0.1}, WindDrag{Vec3(1, 0, 0), 0.2}};
  EXPECT_TRUE(System<double>(m).affineOnly());  // no force array, no spring pass
  m.springs = {};
  m.forces.push_back(QuadraticDrag{0.1});
  EXPECT_FALSE(System<double>(m).affineOnly());
}

}  // namespace
}  // namespace flurry::sim

namespace flurry::sim {
namespace {

TEST(Forces, PenaltySpherePushesOutAlongTheNormal) {
  Model m;
  m.dimension = 3;
  m.positions = {Vec3(0, 0.45, 0), Vec3(0, 2, 0)};
  m.velocities = {Vec3(0, -1, 0), Vec3::Zero()};
  m.masses = {1, 1};
  m.forces = {PenaltySphere{Vec3::Zero(), 0.5, 1000, 3}};
  System<double> sys(m);
  State<double> s = sys.initialState(m);
  std::vector<double> f(s.dofs());
  sys.forces(s, 0, s.x(), s.v(), f.data());
  EXPECT_NEAR(f[1 * 2 + 0], 1000 * 0.05 + 3 * 1, 1e-9);  // -(k d + c v.n) n, d = -0.05, v.n = -1
  EXPECT_EQ(f[0 * 2 + 0], 0.0);
  EXPECT_EQ(f[1 * 2 + 1], 0.0);  // outside: nothing
}

}  // namespace
}  // namespace flurry::sim

namespace flurry::sim {
namespace {

// One right triangle (legs 2 m and 1 m in the z = 0 plane: area 1 m^2, normal z) in air
// moving at u = (3, 0, 4) m/s, its corners at v = (0, 0, 1): by hand, f = c A (n.(u - v)) n
// = 2 * 1 * (4 - 1) * z = 6 N along z, 2 N on each corner; the in-plane air (3 m/s along x)
// pushes nothing. Tilting the triangle leaves |f| = c A |n.(u - v)|.
TEST(Aerodynamic, PushesEachFaceAlongItsNormalByHand) {
  Model m;
  m.dimension = 3;
  m.positions = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0)};
  m.velocities.assign(3, Vec3(0, 0, 1));
  m.masses.assign(3, 1.0);
  m.faces.push_back({0, 1, 2});
  Aerodynamic air;
  air.velocity = Vec3(3, 0, 4);
  air.coefficient = 2.0;
  m.forces.push_back(air);
  System<double> sys(m);
  State<double> s = sys.initialState(m);
  std::vector<double> f(s.dofs(), 0.0);
  sys.forces(s, 0, s.x(), s.v(), f.data());
  constexpr double kRoundOff = 1e-12;  // N: a few operations on numbers of order 1
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(f[i], 0.0, kRoundOff);      // x
    EXPECT_NEAR(f[3 + i], 0.0, kRoundOff);  // y
    EXPECT_NEAR(f[6 + i], 2.0, kRoundOff);  // z
  }
}

}  // namespace
}  // namespace flurry::sim
