// Hot loops of the per-particle forces, compiled for several x86 instruction sets and chosen
// once by the CPU at run time. Every variant does the same float operations in the same order
// (no FMA: the build has -ffp-contract=off; no -ffast-math), so each gives the same bits as
// the baseline (SSE2) one: wider vectors only do more particles an instruction. Tested:
// tests/sim/kernels_test.cpp compares every variant this CPU runs against the baseline.
#pragma once

#include <cstddef>
#include <vector>

namespace flurry::sim::kernels {

enum class Isa { Baseline, Avx2, Avx512 };
const char* isaName(Isa isa);
std::vector<Isa> supportedIsas();  // Baseline first, then those this CPU runs
Isa bestIsa();                     // the widest this CPU runs, chosen once

// One turbulence mode in float: (ux, uy, uz)[p] += cosTurns(k.(x, y, z)[p] + c) dir for
// p < count (sim/cosine.h), with k in turns per metre. An `isa` this CPU does not run falls back
// to the baseline.
void addModeTurns(Isa isa, std::size_t count, const float* x, const float* y, const float* z,
                  const float k[3], float c, const float dir[3], float* ux, float* uy, float* uz);
inline void addModeTurns(std::size_t count, const float* x, const float* y, const float* z,
                         const float k[3], float c, const float dir[3], float* ux, float* uy,
                         float* uz) {
  addModeTurns(bestIsa(), count, x, y, z, k, c, dir, ux, uy, uz);
}

// Quadratic drag in 3D float: f += -c |v| v for the particles in [begin, end) with 1/m != 0
// (all of them if invMass is null), |v| = sqrt(vx^2 + (vy^2 + vz^2))
// (Eigen's norm() sums a 3-vector as a tree: x + (y + z)), the others' f left as it
// is; the formula and order of QuadraticDragForce's scalar loop.
void addQuadraticDrag(Isa isa, std::size_t begin, std::size_t end, float c, const float* invMass,
                      const float* vx, const float* vy, const float* vz, float* fx, float* fy,
                      float* fz);
inline void addQuadraticDrag(std::size_t begin, std::size_t end, float c, const float* invMass,
                             const float* vx, const float* vy, const float* vz, float* fx,
                             float* fy, float* fz) {
  addQuadraticDrag(bestIsa(), begin, end, c, invMass, vx, vy, vz, fx, fy, fz);
}

}  // namespace flurry::sim::kernels
