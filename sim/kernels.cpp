#include "sim/kernels.h"

#include <algorithm>
#include <cmath>

#include "sim/cosine.h"

namespace flurry::sim::kernels {
namespace {

// The loop once, inlined into each variant below, which GCC vectorises for its target. Restrict
// pointers: the arrays never overlap, so the loop has no aliasing check to fail.
[[gnu::always_inline]] inline void addModeTurnsBody(std::size_t count, const float* __restrict x,
                                                    const float* __restrict y,
                                                    const float* __restrict z, const float* k,
                                                    float c, const float* dir, float* __restrict ux,
                                                    float* __restrict uy, float* __restrict uz) {
  const float kx = k[0], ky = k[1], kz = k[2], dx = dir[0], dy = dir[1], dz = dir[2];
  for (std::size_t p = 0; p < count; ++p) {
    const float cs = cosTurns(kx * x[p] + ky * y[p] + kz * z[p] + c);
    ux[p] += cs * dx;
    uy[p] += cs * dy;
    uz[p] += cs * dz;
  }
}

// Branch-free within a block, so that it vectorises: every particle's drag is computed and the
// sum kept only where 1/m != 0 (a select, not a multiply by a mask: a skipped slot's f stays bit
// for bit, whatever its v holds). Blocks with no particle to act on are passed over: an emitter's
// ring holds long runs of empty and settled slots (snow: ~2/3 of them), whose v and f need not
// be read or written.
[[gnu::always_inline]] inline void addQuadraticDragBody(
    std::size_t begin, std::size_t end, float c, const float* __restrict invMass,
    const float* __restrict vx, const float* __restrict vy, const float* __restrict vz,
    float* __restrict fx, float* __restrict fy, float* __restrict fz) {
  const float minusC = -c;
  constexpr std::size_t kBlock = 64;
  for (std::size_t b = begin; b < end; b += kBlock) {
    const std::size_t e = std::min(end, b + kBlock);
    if (invMass) {
      int any = 0;
      for (std::size_t i = b; i < e; ++i) any |= invMass[i] != 0.0f;
      if (!any) continue;
    }
    for (std::size_t i = b; i < e; ++i) {
      const float x = vx[i], y = vy[i], z = vz[i];
      const float coef = minusC * std::sqrt(x * x + (y * y + z * z));
      const float sx = fx[i] + coef * x, sy = fy[i] + coef * y, sz = fz[i] + coef * z;
      const bool acts = !invMass || invMass[i] != 0.0f;
      fx[i] = acts ? sx : fx[i];
      fy[i] = acts ? sy : fy[i];
      fz[i] = acts ? sz : fz[i];
    }
  }
}

#define FLURRY_MODE_VARIANT(name, ...)                                                     \
  __VA_ARGS__ void name(std::size_t count, const float* x, const float* y, const float* z, \
                        const float* k, float c, const float* dir, float* ux, float* uy,   \
                        float* uz) {                                                       \
    addModeTurnsBody(count, x, y, z, k, c, dir, ux, uy, uz);                               \
  }
FLURRY_MODE_VARIANT(addModeBaseline, [[gnu::noinline]])
#if defined(__x86_64__)
FLURRY_MODE_VARIANT(addModeAvx2, [[gnu::noinline, gnu::target("avx2")]])
FLURRY_MODE_VARIANT(addModeAvx512, [[gnu::noinline, gnu::target("avx512f")]])
#endif
#undef FLURRY_MODE_VARIANT

#define FLURRY_DRAG_VARIANT(name, ...)                                                           \
  __VA_ARGS__ void name(std::size_t begin, std::size_t end, float c, const float* invMass,       \
                        const float* vx, const float* vy, const float* vz, float* fx, float* fy, \
                        float* fz) {                                                             \
    addQuadraticDragBody(begin, end, c, invMass, vx, vy, vz, fx, fy, fz);                        \
  }
FLURRY_DRAG_VARIANT(dragBaseline, [[gnu::noinline]])
#if defined(__x86_64__)
FLURRY_DRAG_VARIANT(dragAvx2, [[gnu::noinline, gnu::target("avx2")]])
FLURRY_DRAG_VARIANT(dragAvx512, [[gnu::noinline, gnu::target("avx512f")]])
#endif
#undef FLURRY_DRAG_VARIANT

bool runs(Isa isa) {
#if defined(__x86_64__)
  switch (isa) {
    case Isa::Avx2:
      return __builtin_cpu_supports("avx2");
    case Isa::Avx512:
      return __builtin_cpu_supports("avx512f");
    case Isa::Baseline:
      return true;
  }
  return true;
#else
  return isa == Isa::Baseline;
#endif
}

}  // namespace

const char* isaName(Isa isa) {
  switch (isa) {
    case Isa::Avx2:
      return "avx2";
    case Isa::Avx512:
      return "avx512f";
    case Isa::Baseline:
      return "baseline";
  }
  return "baseline";
}

std::vector<Isa> supportedIsas() {
  std::vector<Isa> out;
  for (Isa isa : {Isa::Baseline, Isa::Avx2, Isa::Avx512})
    if (runs(isa)) out.push_back(isa);
  return out;
}

Isa bestIsa() {
  static const Isa best = supportedIsas().back();
  return best;
}

void addModeTurns(Isa isa, std::size_t count, const float* x, const float* y, const float* z,
                  const float k[3], float c, const float dir[3], float* ux, float* uy, float* uz) {
#if defined(__x86_64__)
  if (isa == Isa::Avx512 && runs(isa)) return addModeAvx512(count, x, y, z, k, c, dir, ux, uy, uz);
  if (isa == Isa::Avx2 && runs(isa)) return addModeAvx2(count, x, y, z, k, c, dir, ux, uy, uz);
#endif
  addModeBaseline(count, x, y, z, k, c, dir, ux, uy, uz);
}

void addQuadraticDrag(Isa isa, std::size_t begin, std::size_t end, float c, const float* invMass,
                      const float* vx, const float* vy, const float* vz, float* fx, float* fy,
                      float* fz) {
#if defined(__x86_64__)
  if (isa == Isa::Avx512 && runs(isa))
    return dragAvx512(begin, end, c, invMass, vx, vy, vz, fx, fy, fz);
  if (isa == Isa::Avx2 && runs(isa))
    return dragAvx2(begin, end, c, invMass, vx, vy, vz, fx, fy, fz);
#endif
  dragBaseline(begin, end, c, invMass, vx, vy, vz, fx, fy, fz);
}

}  // namespace flurry::sim::kernels
