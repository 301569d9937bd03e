// Helpers to read and write one particle's vector in a planar array (component k of particle i
// at index k * n + i). In 2D the z component reads as 0 and is never written.
#pragma once

#include <Eigen/Core>
#include <cstddef>

namespace flurry::sim {

template <typename Real>
using Vec3T = Eigen::Matrix<Real, 3, 1>;

template <typename Real>
Vec3T<Real> loadVec(const Real* a, std::size_t n, int dim, std::size_t i) {
  return Vec3T<Real>(a[i], a[n + i], dim == 3 ? a[2 * n + i] : Real(0));
}

template <typename Real>
void addVec(Real* a, std::size_t n, int dim, std::size_t i, const Vec3T<Real>& value) {
  for (int k = 0; k < dim; ++k) a[k * n + i] += value[k];
}

}  // namespace flurry::sim
