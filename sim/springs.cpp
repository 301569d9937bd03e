// The spring network: damped springs between particle pairs,
//   f_a = -[k_s (|dx| - r) + k_d (dv . dx / |dx|)] dx / |dx|,  f_b = -f_a,
// with dx = x_a - x_b and dv = v_a - v_b (Witkin & Baraff, "Particle System Dynamics").
#include <cmath>

#include "sim/forces.h"
#include "sim/planar.h"

namespace flurry::sim {
namespace {

template <typename Real>
class SpringNetwork final : public Force<Real> {
 public:
  explicit SpringNetwork(const std::vector<Spring>& springs) : springs_(springs) {}

  void accumulate(double, const PhaseView<Real>& s, Real* f) const override {
    for (const Spring& sp : springs_) {
      Vec3T<Real> dx = loadVec(s.x, s.n, s.dim, sp.a) - loadVec(s.x, s.n, s.dim, sp.b);
      Vec3T<Real> dv = loadVec(s.v, s.n, s.dim, sp.a) - loadVec(s.v, s.n, s.dim, sp.b);
      Real length = dx.norm();
      Vec3T<Real> fa;
      if (length > Real(0)) {
        Vec3T<Real> dir = dx / length;
        fa =
            -(Real(sp.stiffness) * (length - Real(sp.rest)) + Real(sp.damping) * dv.dot(dir)) * dir;
      } else {
        // Coincident ends: the direction is undefined. For a zero-rest spring the elastic force
        // -k_s dx is zero here anyway; damping along an undefined axis is dropped.
        fa.setZero();
      }
      addVec(f, s.n, s.dim, sp.a, fa);
      addVec(f, s.n, s.dim, sp.b, Vec3T<Real>(-fa));
    }
  }

  // df_a/dx_a = -k_s [u u^T + max(0, 1 - r/|dx|) (I - u u^T)] with u = dx/|dx|, and
  // df_a/dv_a = -k_d u u^T; the (b, b) blocks are the same and the (a, b) blocks their negatives.
  // The clamp drops the negative transverse stiffness of a compressed spring, which would make
  // the implicit system indefinite (Choi & Ko 2002); the step stays first order. The damping
  // term's dx-derivative is not symmetric and is left out, as Baraff & Witkin do.
  void addJacobians(double, const PhaseView<Real>& s, JacobianTriplets<Real>& out) const override {
    using Mat3 = Eigen::Matrix<Real, 3, 3>;
    for (const Spring& sp : springs_) {
      Vec3T<Real> dx = loadVec(s.x, s.n, s.dim, sp.a) - loadVec(s.x, s.n, s.dim, sp.b);
      Real length = dx.norm();
      Mat3 kx, kv;
      if (length > Real(0)) {
        Vec3T<Real> u = dx / length;
        Mat3 uu = u * u.transpose();
        Real transverse = std::max(Real(0), Real(1) - Real(sp.rest) / length);
        kx = -Real(sp.stiffness) * (uu + transverse * (Mat3::Identity() - uu));
        kv = -Real(sp.damping) * uu;
      } else {
        kx = -Real(sp.stiffness) * Mat3::Identity() * (sp.rest == 0 ? Real(1) : Real(0));
        kv.setZero();
      }
      addPairBlocks(s, sp.a, sp.b, kx, out.dfdx);
      addPairBlocks(s, sp.a, sp.b, kv, out.dfdv);
    }
  }

  double potential(const PhaseView<Real>& s) const override {
    double e = 0;
    for (const Spring& sp : springs_) {
      Vec3 dx =
          (loadVec(s.x, s.n, s.dim, sp.a) - loadVec(s.x, s.n, s.dim, sp.b)).template cast<double>();
      double stretch = dx.norm() - sp.rest;
      e += 0.5 * sp.stiffness * stretch * stretch;
    }
    return e;
  }

 private:
  static void addPairBlocks(const PhaseView<Real>& s, int a, int b,
                            const Eigen::Matrix<Real, 3, 3>& k,
                            std::vector<Eigen::Triplet<Real>>& out) {
    for (int r = 0; r < s.dim; ++r)
      for (int c = 0; c < s.dim; ++c) {
        Real value = k(r, c);
        if (value == Real(0)) continue;
        int ra = int(r * s.n + a), rb = int(r * s.n + b);
        int ca = int(c * s.n + a), cb = int(c * s.n + b);
        out.emplace_back(ra, ca, value);
        out.emplace_back(rb, cb, value);
        out.emplace_back(ra, cb, -value);
        out.emplace_back(rb, ca, -value);
      }
  }

  std::vector<Spring> springs_;
};

}  // namespace

template <typename Real>
std::unique_ptr<Force<Real>> makeSpringNetwork(const std::vector<Spring>& springs) {
  return std::make_unique<SpringNetwork<Real>>(springs);
}

template std::unique_ptr<Force<float>> makeSpringNetwork<float>(const std::vector<Spring>&);
template std::unique_ptr<Force<double>> makeSpringNetwork<double>(const std::vector<Spring>&);

}  // namespace flurry::sim
