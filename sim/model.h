// sim::Model: everything a scene *is* (sizes, constants, topology). Built once by the scene loader,
// never mutated by a step. Everything that changes lives in sim::State (state.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "sim/method.h"

namespace flurry::sim {

// Parameters are kept in double whatever the state's storage precision: the model is small.
using Vec3 = Eigen::Vector3d;

// --- Forces. Units are SI: m, s, kg, N. In 2D scenes the z components are zero and unused. ---

// Constant acceleration: f = m g.
struct Gravity {
  static constexpr std::string_view kType = "gravity";  // the scene file's [[force]] type
  Vec3 acceleration{0, -9.81, 0};
};
// The same force on every particle (wind given as a force): f = F.
struct ConstantForce {
  static constexpr std::string_view kType = "constant";  // the scene file's [[force]] type
  Vec3 force{0, 0, 0};
};
// Wind given as an air velocity w with a linear drag coupling c: f = c (w - v).
struct WindDrag {
  static constexpr std::string_view kType = "wind";  // the scene file's [[force]] type
  Vec3 velocity{0, 0, 0};
  double coupling = 1.0;
};
// Linear (Stokes) drag: f = -c v.
struct LinearDrag {
  static constexpr std::string_view kType = "drag";  // the scene file's [[force]] type
  double coefficient = 0.1;
};
// Quadratic (Newton) drag: f = -c |v| v.
struct QuadraticDrag {
  static constexpr std::string_view kType = "quadratic_drag";  // the scene file's [[force]] type
  double coefficient = 0.1;
};
// A vortex flow field u(x) around an axis through `center`; particles are coupled to the air by
// linear drag: f = c (u(x) - v). |u| = strength r / (r^2 + core^2) at distance r from the axis.
struct Vortex {
  static constexpr std::string_view kType = "vortex";  // the scene file's [[force]] type
  Vec3 center{0, 0, 0};
  Vec3 axis{0, 0, 1};
  double strength = 1.0;  // m^2/s
  double core = 0.1;      // m
  double coupling = 1.0;  // kg/s
};
// Divergence-free turbulence: the curl of a random Fourier-series potential, f = c (u(x,t) - v).
struct Turbulence {
  static constexpr std::string_view kType = "turbulence";  // the scene file's [[force]] type
  double amplitude = 1.0;                                  // RMS air speed, m/s
  double scale = 1.0;                                      // dominant wavelength, m
  double frequency = 0.2;                                  // how fast the field changes, Hz
  int modes = 16;                                          // Fourier modes summed
  double coupling = 1.0;                                   // kg/s
  std::uint64_t seed = 0;                                  // mixed with the scene seed
};
// Penalty wall: a half-space boundary pushing back with a spring and damper when penetrated,
// f = -(k d + c (v.n)) n for signed distance d = (x - p).n < 0.
struct PenaltyWall {
  static constexpr std::string_view kType = "wall";  // the scene file's [[force]] type
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 1, 0};
  double stiffness = 1000.0;  // N/m
  double damping = 1.0;       // N s/m
};

// Penalty sphere (an obstacle cloth drapes over): f = -(k d + c (v.n)) n while the signed
// distance d = |x - centre| - radius is negative, n the outward normal.
struct PenaltySphere {
  static constexpr std::string_view kType = "sphere";  // the scene file's [[force]] type
  Vec3 center{0, 0, 0};
  double radius = 0.5;        // m
  double stiffness = 1000.0;  // N/m
  double damping = 1.0;       // N s/m
};

// Air pressure on the faces of sheets (Model::faces; nothing without): each triangle, of area A
// and unit normal n, feels f = c A (n.(u - v)) n, a third on each corner, v the mean velocity of
// its corners and u the air's at its centroid: `velocity` plus, with gust > 0, a turbulence field
// of that RMS speed (Turbulence's, coupled through the faces instead of per particle). Pressure
// drag on a plate is normal to it; linear in the normal air speed, as WindDrag is linear.
// Per-particle wind cannot fold a sheet: air varying across it pulls neighbours apart in the
// plane as much as it bends it (the demo cloth stretched 11-40% under turbulence strong enough
// to fold it), while a face force only pushes along the normal.
struct Aerodynamic {
  static constexpr std::string_view kType = "aerodynamic";  // the scene file's [[force]] type
  Vec3 velocity{0, 0, 0};                                   // m/s
  double coefficient = 1.0;    // c, kg/(m^2 s): N per m^2 of face per m/s of normal air speed
  double gust = 0;             // RMS gust speed, m/s
  double gustScale = 1.0;      // m
  double gustFrequency = 0.2;  // Hz
  int gustModes = 8;
  std::uint64_t seed = 0;  // mixed with the scene seed
};

using ForceSpec = std::variant<Gravity, ConstantForce, WindDrag, LinearDrag, QuadraticDrag, Vortex,
                               Turbulence, PenaltyWall, PenaltySphere, Aerodynamic>;

// Damped spring between particles a and b (the n-ary force of the lecture).
struct Spring {
  int a = 0, b = 0;
  double stiffness = 1.0;  // k_s, N/m
  double damping = 0.0;    // k_d, N s/m
  double rest = 0.0;       // r, m
};

// A triangle of a sheet: particle indices, counter-clockwise seen from +z as the grid is laid out.
struct Face {
  int a = 0, b = 0, c = 0;
};

// Ground plane applied as a velocity-level constraint after each step: particles below it are
// projected onto it, their normal velocity reflected with `restitution`, their tangential
// velocity reduced by Coulomb `friction` (mu times the normal impulse). A sticky plane stops
// what touches it for good (snow settles): the particle is frozen where it lands.
struct PlaneCollider {
  static constexpr std::string_view kType = "plane";  // the scene file's [[collider]] type
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 1, 0};
  double restitution = 0.5;
  double friction = 0.0;
  bool sticky = false;
};

// A solid ball (a disc in 2D) with the same contact response along its outward normal: a
// particle inside is projected to the surface, then restitution and friction as for the plane.
struct SphereCollider {
  static constexpr std::string_view kType = "sphere";
  Vec3 center{0, 0, 0};
  double radius = 1.0;  // m
  double restitution = 0.0;
  double friction = 0.0;
};

// Every collider kind; System sorts them by kind (planes first, then balls).
using ColliderSpec = std::variant<PlaneCollider, SphereCollider>;

// Whether the local/global solver takes this collider's contact inside its iterations
// (sim/local_global_contact.cpp): not a sticky plane (it freezes what it catches) nor one with
// restitution (it bounces): those are velocity responses, left to the step's constraints.
inline bool contactInSolve(const ColliderSpec& c) {
  return std::visit(
      [](const auto& k) {
        if constexpr (requires { k.sticky; })
          if (k.sticky) return false;
        return k.restitution == 0;
      },
      c);
}

// Emits particles over a box, at a steady rate or at scheduled times: the k-th particle is born
// at start + k / rate (or at times[k]), with position, velocity, mass, size, brightness, colour
// and lifetime drawn from hashCounter(seed, emitter, k), and dies at the end of its lifetime,
// its alpha fading over its last `fade` seconds. An emitter with neither rate nor times is a
// pool that only bursts fill: when a particle of an emitter with `burstInto` dies (with
// probability `burstProbability`), `burstCount` particles of the pool start at its position
// with its velocity plus a speed in [burstSpeedMin, burstSpeedMax] along directions uniform on
// the sphere (circle in 2D), taking its colour. Every emitter owns a fixed ring of slots (see
// capacity()), so memory stays flat however long the clip.
struct Emitter {
  std::string name;
  double rate = 100;          // particles/s; 0 with no times: a pool
  std::vector<double> times;  // s, ascending: scheduled births instead of a rate
  Vec3 boxMin{-1, 1, -1}, boxMax{1, 1, 1};
  Vec3 velocity{0, 0, 0};
  double velocityJitter = 0;  // m/s, uniform in [-j, j] per component
  double massMin = 1e-3, massMax = 1e-3;
  double sizeMin = 0.05, sizeMax = 0.05;  // m (the look)
  double brightnessMin = 1, brightnessMax = 1;
  double lifetime = 5;     // s: each particle's lifetime is drawn in [lifetimeMin, lifetime]
  double lifetimeMin = 0;  // s; 0: the same as lifetime
  double fade = 1;         // s
  double start = 0;        // s
  std::vector<Eigen::Vector3d> colors;  // palette (one drawn per particle); empty: the look's
  double hot = 0;                       // fraction of life spent white-hot, then the colour
  int trail = 0;                        // trail samples (one per step) drawn as segments
  int burstInto = -1;                   // index of the pool emitter, -1: none
  int burstCount = 0;
  double burstSpeedMin = 0, burstSpeedMax = 0;
  double burstProbability = 1;
  std::size_t poolCapacity = 0;  // slots of a pool (the loader sizes it from its sources)
  bool isPool() const { return rate <= 0 && times.empty(); }
  // Slots: a steady emitter ceil(rate * lifetime) + 1 (particle k's slot, k mod capacity, is
  // free again by the time particle k + capacity is born); a schedule one per time; a pool its
  // poolCapacity (when full, a burst reuses the oldest slots).
  std::size_t capacity() const;
};

// The path of each of some initial particles ([[trail]] in the scene), drawn as line segments
// through samples of its positions (sim/trails.h): the last `length` seconds, fading towards the
// tail, or with length = kWholePath the whole path at full alpha.
struct Trail {
  static constexpr double kWholePath = std::numeric_limits<double>::infinity();
  std::vector<int> particles;            // indices of initial particles, ascending
  double length = kWholePath;            // s of history drawn
  std::optional<Eigen::Vector4d> color;  // none: each particle's own (the look's)
};

enum class Precision { Double, Float };

// How the particles look in the draw list (sim/draw_list.h): sizes in world units, colours as
// linear 0..1 RGBA. Nothing here knows about pixels.
struct Look {
  double pointSize = 0.05;  // m, diameter
  Eigen::Vector4d pointColor{1, 1, 1, 1};
  // Pinned particles (1/m = 0: an anchor) drawn apart; by default as the others.
  double pinnedSize = 0.05;
  Eigen::Vector4d pinnedColor{1, 1, 1, 1};
  bool showParticles = true;
  bool showSprings = true;
  Eigen::Vector4d springColor{0.6, 0.7, 0.9, 1};
  // Plain: springColor. Strain, by e = (|x_a - x_b| - r) / r: springColor at rest, towards
  // kStretchColor as e reaches +strainScale, towards kCompressColor as it reaches -strainScale.
  // Normal: each end's springColor scaled by the sheet's shade there (shade(), sim/draw.h).
  enum class SpringColoring { Plain, Strain, Normal };
  SpringColoring springColorBy = SpringColoring::Plain;
  double strainScale = 0.05;
  // The sheets (Model::faces) as filled triangles under the springs, surfaceColor shaded per
  // corner by the surface normal there against the light.
  bool showSurface = false;
  Eigen::Vector4d surfaceColor{0.8, 0.35, 0.25, 1};
  // The light's direction (towards it, need not be unit) and the shade of a face edge-on to it:
  // shade = ambient + (1 - ambient) |n.l|, two-sided because a sheet has no inside.
  Vec3 light{0.3, 1.0, 0.8};
  double ambient = 0.3;
};

struct Model {
  int dimension = 3;
  double duration = 1.0;  // s
  double prewarm = 0;     // s simulated before a rendered clip's first frame
  double dt = 0.01;       // s
  Method method = Method::SymplecticEuler;
  // method = "auto" in the scene: the tool picks method and dt for this position tolerance (m)
  // before simulating (study/accuracy.h, chooseMethod); until then `method` and `dt` are defaults.
  bool autoMethod = false;
  // How implicit Euler solves its step: Baraff-Witkin (one Newton step, CG), the local/global
  // iterations of Liu et al. 2013 (a constant matrix factored once; springs only, no emitters),
  // or Newton's method to convergence (sim/newton_springs.h; springs only, no emitters).
  enum class ImplicitSolver { ConjugateGradient, LocalGlobal, Newton };
  ImplicitSolver implicitSolver = ImplicitSolver::ConjugateGradient;
  int localGlobalIterations = 2;  // the count, or with a tolerance the cap
  // Chebyshev semi-iterative acceleration of the local/global iterations (Wang 2015), with the
  // spectral radius rho of the plain iteration; 0: estimated from the factored matrix
  // (LocalGlobalSolver::estimateRho).
  // Or L-BFGS with the factored matrix as its first Hessian (Liu, Bouaziz & Kavan 2017), keeping
  // localGlobalHistory pairs.
  enum class Acceleration { None, Chebyshev, LBFGS };
  Acceleration localGlobalAcceleration = Acceleration::None;
  double localGlobalRho = 0;
  int localGlobalHistory = 5;
  // The global step's linear solve: a sparse LDL^T factor (exact, back-substitutions whose cost
  // grows as N log N with fill), or one V-cycle of algebraic multigrid from the last iterate
  // (sim/multigrid.h; inexact, linear cost, the same fixed point).
  enum class GlobalSolve { Direct, Multigrid };
  GlobalSolve localGlobalSolve = GlobalSolve::Direct;
  // m; > 0: iterate until the plain local/global update max |A^-1 grad g(x)| is at most this
  // (docs/methods.md), at most localGlobalIterations times. 0: always localGlobalIterations.
  double localGlobalTolerance = 0;
  int newtonIterations = 20;      // the cap a step
  double newtonTolerance = 1e-9;  // m, on the last Newton step's max |dx|
  double tolerance = 0;
  std::uint64_t seed = 0;
  // FNV-1a of the scene file's bytes (set by the scene loader; 0 for a model built in code): a
  // checkpoint records it and loads only into a simulation of the same scene.
  std::uint64_t sourceHash = 0;
  Precision precision = Precision::Double;
  // Threads for the per-particle forces (flow fields, quadratic drag, walls, spheres). Results
  // are bit-identical for any count: each particle is computed by one thread, nothing is summed
  // across threads.
  int threads = 1;

  // Initial particles (positions in m, velocities in m/s, masses in kg).
  std::vector<Vec3> positions;
  std::vector<Vec3> velocities;
  std::vector<double> masses;
  std::vector<int> pinned;  // indices of particles that never move

  std::vector<ForceSpec> forces;
  std::vector<Spring> springs;
  // The triangles of every sheet (a [[grid]] with counts [nx, ny, 1] in 3D), two a cell: the
  // surface that aerodynamic forces push on and that the draw list shades and fills.
  std::vector<Face> faces;
  std::vector<ColliderSpec> colliders;  // in the scene's order
  std::vector<Emitter> emitters;        // their slots follow the initial particles
  std::vector<Trail> trails;
  Look look;

  std::size_t particleCount() const { return positions.size(); }  // initial particles
  std::size_t emittedCapacity() const;                            // slots of all emitters
};

}  // namespace flurry::sim
