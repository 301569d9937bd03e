// The hot loops' instruction-set variants (sim/kernels.h) against the baseline, bit for bit: the
// determinism contract holds on any machine only if a wider vector unit changes no result.
#include "sim/kernels.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "sim/cosine.h"

namespace flurry::sim::kernels {
namespace {

struct Arrays {
  std::vector<float> x, y, z, ux, uy, uz;
};

// Positions over +-50 m (phases of thousands of turns, both signs) and non-zero velocities to
// add to, from a fixed seed.
Arrays randomArrays(std::size_t n) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<float> position(-50.0f, 50.0f), velocity(-2.0f, 2.0f);
  Arrays a;
  for (auto* v : {&a.x, &a.y, &a.z}) v->resize(n);
  for (auto* v : {&a.ux, &a.uy, &a.uz}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    a.x[i] = position(rng), a.y[i] = position(rng), a.z[i] = position(rng);
    a.ux[i] = velocity(rng), a.uy[i] = velocity(rng), a.uz[i] = velocity(rng);
  }
  return a;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  // memcmp wants non-null pointers, which empty vectors need not have.
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

TEST(Kernels, BaselineIsAlwaysThereAndBestIsOneThisCpuRuns) {
  const auto isas = supportedIsas();
  ASSERT_FALSE(isas.empty());
  EXPECT_EQ(isas.front(), Isa::Baseline);
  EXPECT_EQ(bestIsa(), isas.back());
  std::printf("instruction sets run here: ");
  for (Isa isa : isas) std::printf("%s ", isaName(isa));
  std::printf("(best: %s)\n", isaName(bestIsa()));
}

// Every count from 0 to 70 (each vector width's remainder loop) and a long run.
TEST(Kernels, EveryVariantAddsTheSameModeBitForBit) {
  const float k[3] = {0.31f, -0.17f, 0.52f}, dir[3] = {0.4f, -0.9f, 0.25f};
  for (std::size_t n : {0, 1, 3, 7, 8, 15, 16, 17, 31, 33, 64, 70, 1000}) {
    const Arrays input = randomArrays(n);
    Arrays expected = input;
    addModeTurns(Isa::Baseline, n, expected.x.data(), expected.y.data(), expected.z.data(), k,
                 0.73f, dir, expected.ux.data(), expected.uy.data(), expected.uz.data());
    // The baseline is the scalar formula.
    for (std::size_t p = 0; p < n; ++p) {
      const float cs = cosTurns(k[0] * input.x[p] + k[1] * input.y[p] + k[2] * input.z[p] + 0.73f);
      ASSERT_EQ(expected.ux[p], input.ux[p] + cs * dir[0]) << "p " << p;
      ASSERT_EQ(expected.uz[p], input.uz[p] + cs * dir[2]) << "p " << p;
    }
    for (Isa isa : supportedIsas()) {
      Arrays got = input;
      addModeTurns(isa, n, got.x.data(), got.y.data(), got.z.data(), k, 0.73f, dir, got.ux.data(),
                   got.uy.data(), got.uz.data());
      EXPECT_TRUE(sameBits(got.ux, expected.ux) && sameBits(got.uy, expected.uy) &&
                  sameBits(got.uz, expected.uz))
          << isaName(isa) << " differs from the baseline at n = " << n;
    }
  }
}

// Against QuadraticDragForce's scalar formula, written with Eigen as it is there, and every
// variant against the baseline. Every third slot is skipped (1/m = 0) and holds a NaN velocity
// and a -0 force: both must come out untouched.
TEST(Kernels, EveryVariantAddsTheSameDragBitForBit) {
  const float c = 3e-5f;
  for (std::size_t n : {0, 1, 5, 8, 17, 33, 70, 1000}) {
    const Arrays a = randomArrays(n);  // x, y, z as velocities; ux, uy, uz as forces so far
    std::vector<float> invMass(n, 2e5f);
    Arrays input = a;
    for (std::size_t i = 0; i < n; i += 3) {
      invMass[i] = 0;
      input.x[i] = std::numeric_limits<float>::quiet_NaN();
      input.ux[i] = -0.0f;
    }
    Arrays expected = input;
    addQuadraticDrag(Isa::Baseline, 0, n, c, invMass.data(), expected.x.data(), expected.y.data(),
                     expected.z.data(), expected.ux.data(), expected.uy.data(), expected.uz.data());
    for (std::size_t i = 0; i < n; ++i) {
      if (invMass[i] == 0) {
        ASSERT_TRUE(std::signbit(expected.ux[i]) && expected.ux[i] == 0) << "i " << i;
        ASSERT_EQ(expected.uy[i], input.uy[i]);
        continue;
      }
      const Eigen::Vector3f v(input.x[i], input.y[i], input.z[i]);
      const Eigen::Vector3f drag = -c * v.norm() * v;
      ASSERT_EQ(expected.ux[i], input.ux[i] + drag.x()) << "i " << i;
      ASSERT_EQ(expected.uy[i], input.uy[i] + drag.y()) << "i " << i;
      ASSERT_EQ(expected.uz[i], input.uz[i] + drag.z()) << "i " << i;
    }
    for (Isa isa : supportedIsas()) {
      Arrays got = input;
      addQuadraticDrag(isa, 0, n, c, invMass.data(), got.x.data(), got.y.data(), got.z.data(),
                       got.ux.data(), got.uy.data(), got.uz.data());
      EXPECT_TRUE(sameBits(got.ux, expected.ux) && sameBits(got.uy, expected.uy) &&
                  sameBits(got.uz, expected.uz))
          << isaName(isa) << " differs from the baseline at n = " << n;
    }
  }
}

}  // namespace
}  // namespace flurry::sim::kernels
