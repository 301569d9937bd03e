#include "sim/forces.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "sim/kernels.h"
#include "sim/planar.h"
#include "sim/random.h"

namespace flurry::sim {
namespace {

template <typename Real>
class QuadraticDragForce final : public PerParticleForce<Real> {
 public:
  explicit QuadraticDragForce(const QuadraticDrag& spec) : c_(Real(spec.coefficient)) {}

  void accumulateRange(double, const PhaseView<Real>& s, Real* f, std::size_t begin,
                       std::size_t end) const override {
    if constexpr (std::is_same_v<Real, float>) {
      if (s.dim == 3) {  // the snow scene's: vectorised, the same bits (sim/kernels.h)
        const std::size_t n = s.n;
        return kernels::addQuadraticDrag(begin, end, c_, s.invMass, s.v, s.v + n, s.v + 2 * n, f,
                                         f + n, f + 2 * n);
      }
    }
    for (std::size_t i = begin; i < end; ++i) {
      if (s.skips(i)) continue;
      Vec3T<Real> v = loadVec(s.v, s.n, s.dim, i);
      addVec(f, s.n, s.dim, i, Vec3T<Real>(-c_ * v.norm() * v));
    }
  }

  // d(-c |v| v)/dv = -c (|v| I + v v^T / |v|): symmetric, negative semi-definite.
  void addJacobians(double, const PhaseView<Real>& s, JacobianTriplets<Real>& out) const override {
    for (std::size_t i = 0; i < s.n; ++i) {
      Vec3T<Real> v = loadVec(s.v, s.n, s.dim, i);
      Real speed = v.norm();
      if (speed == Real(0)) continue;
      for (int r = 0; r < s.dim; ++r)
        for (int c = 0; c < s.dim; ++c) {
          Real value = -c_ * ((r == c ? speed : Real(0)) + v[r] * v[c] / speed);
          out.dfdv.emplace_back(int(r * s.n + i), int(c * s.n + i), value);
        }
    }
  }

 private:
  Real c_;
};

// Air moving with velocity u(x, t), felt through linear drag: f = c (u - v). The Jacobian
// c du/dx is not symmetric, so the implicit solver treats this force explicitly.
template <typename Real>
class FlowForce : public PerParticleForce<Real> {
 public:
  explicit FlowForce(double coupling) : c_(coupling) {}
  virtual Vec3 velocityAt(const Vec3& x, double t, int dim) const = 0;

  void accumulateRange(double t, const PhaseView<Real>& s, Real* f, std::size_t begin,
                       std::size_t end) const override {
    for (std::size_t i = begin; i < end; ++i) {
      if (s.skips(i)) continue;
      Vec3 x = loadVec(s.x, s.n, s.dim, i).template cast<double>();
      Vec3 v = loadVec(s.v, s.n, s.dim, i).template cast<double>();
      addVec(f, s.n, s.dim, i,
             Vec3T<Real>((c_ * (velocityAt(x, t, s.dim) - v)).template cast<Real>()));
    }
  }

  // The drag part, -c I, is symmetric and stiff for light particles: give it to the solver.
  void addJacobians(double, const PhaseView<Real>& s, JacobianTriplets<Real>& out) const override {
    for (std::size_t d = 0; d < s.dim * s.n; ++d) out.dfdv.emplace_back(int(d), int(d), Real(-c_));
  }

 private:
  double c_;
};

// |u| = strength r / (r^2 + core^2) around the axis: azimuthal with a magnitude depending only
// on r, hence divergence-free; the core keeps it finite on the axis.
template <typename Real>
class VortexForce final : public FlowForce<Real> {
 public:
  explicit VortexForce(const Vortex& spec)
      : FlowForce<Real>(spec.coupling), spec_(spec), axis_(spec.axis.normalized()) {}

  Vec3 velocityAt(const Vec3& x, double, int dim) const override {
    Vec3 r = x - spec_.center;
    Vec3 axis = dim == 2 ? Vec3(0, 0, 1) : axis_;
    if (dim == 2) r.z() = 0;
    Vec3 perp = r - r.dot(axis) * axis;
    return spec_.strength * axis.cross(perp) / (perp.squaredNorm() + spec_.core * spec_.core);
  }

 private:
  Vortex spec_;
  Vec3 axis_;
};

// Curl noise from random Fourier modes. 3D: vector potential psi = sum_j b_j sin(theta_j) with
// theta_j = k_j.x - w_j t + phi_j, so u = curl psi = sum_j cos(theta_j) (k_j x b_j). 2D: stream
// function psi = sum_j sin(theta_j), u = (dpsi/dy, -dpsi/dx) = sum_j cos(theta_j) (k_jy, -k_jx).
// Either way div u = 0 exactly (a curl has no divergence), and u is smooth and analytic, which
// Perlin-noise curl noise (Bridson et al. 2007) only approximates with finite differences.
//
// Evaluation, the snow scene's hot loop: blocks of up to kBlock particles that forces act on are
// gathered into small arrays, the modes run in the outer loop and the particles in the inner
// one, which vectorises. In double storage theta is formed as in velocityAt and std::cos takes
// it (full accuracy for the accuracy studies; the results are those of the scalar form, bit for
// bit). In float storage theta is in turns, theta_j / 2 pi = k_j / 2 pi . x + c_j with the time
// part c_j = (phi_j - w_j t) / 2 pi reduced to [0, 1) in double once per call, and cosTurns
// (sim/cosine.h, within 1.5e-7; the loop is sim/kernels.h's, in the widest vectors the CPU has)
// takes it: the phase then keeps float's absolute resolution (~1e-6 turns at |k.x| ~ 10) at any
// t. Each particle's arithmetic depends on that particle alone, so neither the blocks, nor the
// thread split, nor the vector width change a bit.
template <typename Real>
class TurbulenceForce final : public FlowForce<Real> {
 public:
  TurbulenceForce(const Turbulence& spec, const Model& model)
      : FlowForce<Real>(spec.coupling), coupling_(Real(spec.coupling)) {
    const std::uint64_t seed = model.seed ^ mix64(spec.seed + 0x7475726255ULL);
    double meanSquare = 0;
    for (int j = 0; j < spec.modes; ++j) {
      auto u = [&](int c) { return uniform01(hashCounter(seed, 1, std::uint64_t(j), c)); };
      Mode m;
      double wavenumber = 2 * std::numbers::pi / spec.scale * (0.5 + u(0));
      m.k = randomDirection(u(1), u(2), model.dimension) * wavenumber;
      m.phase = 2 * std::numbers::pi * u(3);
      m.omega = 2 * std::numbers::pi * spec.frequency * (0.5 + u(4));
      if (model.dimension == 3)
        m.dir = m.k.cross(randomDirection(u(5), u(6), 3));
      else
        m.dir = Vec3(m.k.y(), -m.k.x(), 0);
      meanSquare += 0.5 * m.dir.squaredNorm();  // <cos^2> = 1/2 over space
      modes_.push_back(m);
    }
    // Scale so the RMS air speed is the requested amplitude.
    double scale = meanSquare > 0 ? spec.amplitude / std::sqrt(meanSquare) : 0;
    for (Mode& m : modes_) {
      m.dir *= scale;
      m.kTurns = (m.k / (2 * std::numbers::pi)).template cast<float>();
      m.dirFloat = m.dir.template cast<float>();
    }
  }

  Vec3 velocityAt(const Vec3& x, double t, int) const override {
    Vec3 u = Vec3::Zero();
    for (const Mode& m : modes_) u += std::cos(m.k.dot(x) - m.omega * t + m.phase) * m.dir;
    return u;
  }

  // f = c (u - v), as FlowForce's, in blocks of kBlock slots (see above). An emitter's ring holds
  // long runs of slots that forces act on (the flakes in the air) and of slots they skip (empty,
  // settled): a block of the first kind is evaluated in place, one of the second passed over,
  // and only a mixed block gathers its particles into the small arrays.
  void accumulateRange(double t, const PhaseView<Real>& s, Real* f, std::size_t begin,
                       std::size_t end) const override {
    std::size_t index[kBlock];
    Real x[3][kBlock], u[3][kBlock];
    const std::size_t n = s.n;
    for (std::size_t first = begin; first < end; first += kBlock) {
      const std::size_t last = std::min(end, first + kBlock), size = last - first;
      std::size_t count = 0;
      if (s.invMass) {
        for (std::size_t i = first; i < last; ++i) count += s.invMass[i] != Real(0);
      } else {
        count = size;
      }
      if (count == 0) continue;
      for (int k = 0; k < 3; ++k) std::fill(u[k], u[k] + count, Real(0));
      if (count == size && s.dim == 3) {  // every slot: in place, no gather
        addVelocities(t, size, s.x + first, s.x + n + first, s.x + 2 * n + first, u[0], u[1], u[2]);
        for (int k = 0; k < 3; ++k) {
          Real* fk = f + k * n + first;
          const Real* vk = s.v + k * n + first;
          for (std::size_t p = 0; p < size; ++p) fk[p] += coupling_ * (u[k][p] - vk[p]);
        }
        continue;
      }
      count = 0;
      for (std::size_t i = first; i < last; ++i)
        if (!s.skips(i)) index[count++] = i;
      for (int k = 0; k < 3; ++k)
        for (std::size_t p = 0; p < count; ++p)
          x[k][p] = k < s.dim ? s.x[k * n + index[p]] : Real(0);
      addVelocities(t, count, x[0], x[1], x[2], u[0], u[1], u[2]);
      for (int k = 0; k < s.dim; ++k)
        for (std::size_t p = 0; p < count; ++p) {
          const std::size_t d = k * n + index[p];
          f[d] += coupling_ * (u[k][p] - s.v[d]);
        }
    }
  }

 private:
  static constexpr std::size_t kBlock = 256;  // 6 arrays of 256 floats stay in L1
  struct Mode {
    Vec3 k, dir;
    double phase = 0, omega = 0;
    // For float storage: k / 2 pi (turns per metre) and dir in float.
    Vec3T<float> kTurns = Vec3T<float>::Zero(), dirFloat = Vec3T<float>::Zero();
  };

  // (ux, uy, uz)[p] += sum_j cos(theta_j((x, y, z)[p], t)) dir_j for p < count.
  void addVelocities(double t, std::size_t count, const Real* __restrict x,
                     const Real* __restrict y, const Real* __restrict z, Real* __restrict ux,
                     Real* __restrict uy, Real* __restrict uz) const {
    for (const Mode& m : modes_) {
      if constexpr (std::is_same_v<Real, float>) {
        const double turns = (m.phase - m.omega * t) / (2 * std::numbers::pi);
        const float c = float(turns - std::floor(turns));
        kernels::addModeTurns(count, x, y, z, m.kTurns.data(), c, m.dirFloat.data(), ux, uy, uz);
      } else {
        const double wt = m.omega * t, kx = m.k[0], ky = m.k[1], kz = m.k[2];
        const double dx = m.dir[0], dy = m.dir[1], dz = m.dir[2];
        for (std::size_t p = 0; p < count; ++p) {
          const double cs = std::cos(kx * x[p] + ky * y[p] + kz * z[p] - wt + m.phase);
          ux[p] += cs * dx;
          uy[p] += cs * dy;
          uz[p] += cs * dz;
        }
      }
    }
  }

  static Vec3 randomDirection(double u0, double u1, int dim) {
    double phi = 2 * std::numbers::pi * u0;
    if (dim == 2) return Vec3(std::cos(phi), std::sin(phi), 0);
    double z = 2 * u1 - 1, r = std::sqrt(std::max(0.0, 1 - z * z));
    return Vec3(r * std::cos(phi), r * std::sin(phi), z);
  }
  std::vector<Mode> modes_;
  Real coupling_;
};

// A penalty surface pushes a penetrating particle out along the surface normal n with a spring
// and damper, f = -(k d + c (v.n)) n for signed distance d < 0. The Jacobians keep the normal
// part only, -k n n^T and -c n n^T: a curved surface's tangential term is left out, as a
// compressed spring's is, to keep the implicit system definite. Subclasses give d and n.
template <typename Real>
class PenaltySurfaceForce : public PerParticleForce<Real> {
 public:
  PenaltySurfaceForce(double stiffness, double damping) : k_(Real(stiffness)), c_(Real(damping)) {}
  // Signed distance of particle i from the surface (negative inside) and the outward normal.
  virtual Real distance(const PhaseView<Real>& s, std::size_t i, Vec3T<Real>& n) const = 0;

  void accumulateRange(double, const PhaseView<Real>& s, Real* f, std::size_t begin,
                       std::size_t end) const override {
    for (std::size_t i = begin; i < end; ++i) {
      if (s.skips(i)) continue;
      Vec3T<Real> n;
      const Real d = distance(s, i, n);
      if (d >= 0) continue;
      const Real vn = loadVec(s.v, s.n, s.dim, i).dot(n);
      addVec(f, s.n, s.dim, i, Vec3T<Real>(-(k_ * d + c_ * vn) * n));
    }
  }

  void addJacobians(double, const PhaseView<Real>& s, JacobianTriplets<Real>& out) const override {
    for (std::size_t i = 0; i < s.n; ++i) {
      Vec3T<Real> n;
      if (distance(s, i, n) >= 0) continue;
      for (int r = 0; r < s.dim; ++r)
        for (int c = 0; c < s.dim; ++c) {
          const int row = int(r * s.n + i), col = int(c * s.n + i);
          out.dfdx.emplace_back(row, col, -k_ * n[r] * n[c]);
          out.dfdv.emplace_back(row, col, -c_ * n[r] * n[c]);
        }
    }
  }

  double potential(const PhaseView<Real>& s) const override {
    double e = 0;
    for (std::size_t i = 0; i < s.n; ++i) {
      Vec3T<Real> n;
      const double d = distance(s, i, n);
      if (d < 0) e += 0.5 * double(k_) * d * d;
    }
    return e;
  }

 private:
  Real k_, c_;
};

// A half-space through p with normal n: d = (x - p).n.
template <typename Real>
class PenaltyWallForce final : public PenaltySurfaceForce<Real> {
 public:
  explicit PenaltyWallForce(const PenaltyWall& spec)
      : PenaltySurfaceForce<Real>(spec.stiffness, spec.damping),
        p_(spec.point.cast<Real>()),
        n_(spec.normal.normalized().cast<Real>()) {}
  Real distance(const PhaseView<Real>& s, std::size_t i, Vec3T<Real>& n) const override {
    n = n_;
    return (loadVec(s.x, s.n, s.dim, i) - p_).dot(n_);
  }

 private:
  Vec3T<Real> p_, n_;
};

// A solid sphere: d = |x - centre| - radius, n radial.
template <typename Real>
class PenaltySphereForce final : public PenaltySurfaceForce<Real> {
 public:
  explicit PenaltySphereForce(const PenaltySphere& spec)
      : PenaltySurfaceForce<Real>(spec.stiffness, spec.damping),
        c_(spec.center.cast<Real>()),
        r_(Real(spec.radius)) {}
  Real distance(const PhaseView<Real>& s, std::size_t i, Vec3T<Real>& n) const override {
    const Vec3T<Real> offset = loadVec(s.x, s.n, s.dim, i) - c_;
    const Real length = offset.norm();
    n = length > 0 ? Vec3T<Real>(offset / length) : Vec3T<Real>(0, 1, 0);
    return length - r_;
  }

 private:
  Vec3T<Real> c_;
  Real r_;
};

// Face pressure (model.h's Aerodynamic). Whole, not per particle: a face's force goes to its three
// corners. Explicit in both solvers (no Jacobian): a particle of mass m among faces of total area
// A_p is damped at rate c A_p / m, stable while c A_p dt / m stays well under 2 (the demo cloth:
// 1e-3 m^2, 1 g, c = 4, dt = 1/60 s gives 0.07).
template <typename Real>
class AerodynamicForce final : public Force<Real> {
 public:
  AerodynamicForce(const Aerodynamic& spec, const Model& model)
      : spec_(spec), faces_(model.faces), gusts_(gustField(spec), model) {}

  void accumulate(double t, const PhaseView<Real>& s, Real* f) const override {
    if (s.dim != 3) return;
    const Real c(spec_.coefficient);
    for (const Face& face : faces_) {
      const std::size_t i[3] = {std::size_t(face.a), std::size_t(face.b), std::size_t(face.c)};
      Vec3T<Real> x[3], v = Vec3T<Real>::Zero();
      for (int k = 0; k < 3; ++k) {
        x[k] = loadVec(s.x, s.n, 3, i[k]);
        v += loadVec(s.v, s.n, 3, i[k]) / Real(3);
      }
      const Vec3T<Real> cross = (x[1] - x[0]).cross(x[2] - x[0]);  // |cross| = 2 A
      const Real twiceArea = cross.norm();
      if (twiceArea == Real(0)) continue;
      const Vec3T<Real> n = cross / twiceArea;
      const Vec3T<Real> u = airAt((x[0] + x[1] + x[2]) / Real(3), t);
      // c A (n.(u - v)) n, a third to each corner: c (2A / 6) ...
      const Vec3T<Real> share = c * twiceArea / Real(6) * n.dot(u - v) * n;
      for (int k = 0; k < 3; ++k)
        if (!s.skips(i[k])) addVec(f, s.n, 3, i[k], share);
    }
  }

 private:
  static Turbulence gustField(const Aerodynamic& spec) {
    Turbulence t;
    t.amplitude = spec.gust;
    t.scale = spec.gustScale;
    t.frequency = spec.gustFrequency;
    t.modes = spec.gustModes;
    t.coupling = 0;  // only its velocity field is used
    t.seed = spec.seed;
    return t;
  }
  Vec3T<Real> airAt(const Vec3T<Real>& x, double t) const {
    Vec3 u = spec_.velocity;
    if (spec_.gust > 0) u += gusts_.velocityAt(x.template cast<double>(), t, 3);
    return u.template cast<Real>();
  }

  Aerodynamic spec_;
  std::vector<Face> faces_;
  TurbulenceForce<double> gusts_;
};

}  // namespace

template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const QuadraticDrag& spec, const Model&) {
  return std::make_unique<QuadraticDragForce<Real>>(spec);
}
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const Vortex& spec, const Model&) {
  return std::make_unique<VortexForce<Real>>(spec);
}
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const Turbulence& spec, const Model& model) {
  return std::make_unique<TurbulenceForce<Real>>(spec, model);
}
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const PenaltyWall& spec, const Model&) {
  return std::make_unique<PenaltyWallForce<Real>>(spec);
}
template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const PenaltySphere& spec, const Model&) {
  return std::make_unique<PenaltySphereForce<Real>>(spec);
}

template <typename Real>
std::unique_ptr<Force<Real>> makeForce(const Aerodynamic& spec, const Model& model) {
  return std::make_unique<AerodynamicForce<Real>>(spec, model);
}

Vec3 flowVelocity(const Vortex& spec, const Model& model, const Vec3& x, double t) {
  return VortexForce<double>(spec).velocityAt(x, t, model.dimension);
}
Vec3 flowVelocity(const Turbulence& spec, const Model& model, const Vec3& x, double t) {
  return TurbulenceForce<double>(spec, model).velocityAt(x, t, model.dimension);
}

#define FLURRY_MAKE_FORCE(Kind)                                                       \
  template std::unique_ptr<Force<float>> makeForce<float>(const Kind&, const Model&); \
  template std::unique_ptr<Force<double>> makeForce<double>(const Kind&, const Model&);
FLURRY_MAKE_FORCE(QuadraticDrag)
FLURRY_MAKE_FORCE(Vortex)
FLURRY_MAKE_FORCE(Turbulence)
FLURRY_MAKE_FORCE(PenaltyWall)
FLURRY_MAKE_FORCE(PenaltySphere)
FLURRY_MAKE_FORCE(Aerodynamic)
#undef FLURRY_MAKE_FORCE

}  // namespace flurry::sim
