// cos(2 pi t) in float, branch-free and inline, so that GCC vectorises loops that call it
// (std::cos is a libm call per element; without -ffast-math it never vectorises).
//
// Reduction: t is in turns. r = t - round(t) is exact in float and lies in [-1/2, 1/2];
// cos(2 pi r) = cos(2 pi a) for a = |r|, and for a > 1/4, cos(2 pi a) = -cos(2 pi (1/2 - a))
// with 1/2 - a exact (Sterbenz). So only b in [0, 1/4] (angles up to pi/2) is left, where
// cos(2 pi b) ~ P(b^2), an even polynomial of degree 10 fitted by weighted minimax (Lawson's
// algorithm, long double): 2.2e-10 from cos in exact arithmetic. Rounding the coefficients to
// float and evaluating in float make the error, over every float r in [0, 1/2] (which covers
// every input with |t| < 2^22): at most 1.43e-7, 1.2 float ulps of 1, the largest near the zeros
// of cos, where 1 + b^2 (...) cancels. Rejected: a sine polynomial in 1/4 - a (one fewer term)
// measured 2.1e-7, its rounding largest near cos = 1.
//
// Rounding to an integer adds and subtracts 1.5 * 2^23, which needs |t| < 2^22; beyond it a float
// has no fractional bits left, so no phase information either. With -ffp-contract=off and no
// -ffast-math the result is the same bits on every build, scalar or vector.
#pragma once

#include <algorithm>
#include <cmath>

namespace flurry::sim {

inline float cosTurns(float t) {
  constexpr float kRound = 12582912.0f;  // 1.5 * 2^23: (t + kRound) - kRound = nearest integer
  const float a = std::fabs(t - ((t + kRound) - kRound));
  // Both sides computed, then selected: GCC does not if-convert conditional float arithmetic
  // (it might trap), and a loop with a branch does not vectorise.
  const float b = std::min(a, 0.5f - a);
  const float sign = a > 0.25f ? -1.0f : 1.0f;
  const float b2 = b * b;
  const float p =
      1.0f +
      b2 * (-1.973920822e+01f +
            b2 * (6.493934631e+01f +
                  b2 * (-8.545357513e+01f + b2 * (6.014401627e+01f + b2 * -2.498225403e+01f))));
  return sign * p;
}

}  // namespace flurry::sim
