// Counter-based random numbers: a value is a pure function of (seed, stream, index, counter), so
// results never depend on iteration order or thread count.
#pragma once

#include <cstdint>

namespace flurry::sim {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t hashCounter(std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                                    std::uint64_t counter = 0) {
  std::uint64_t h = mix64(seed + 0x9e3779b97f4a7c15ULL);
  h = mix64(h ^ (stream + 0x632be59bd9b4e019ULL));
  h = mix64(h ^ (index + 0x8cb92ba72f3d8dd7ULL));
  return mix64(h ^ counter);
}

// Uniform in [0, 1) from the top 53 bits.
constexpr double uniform01(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace flurry::sim
