// FNV-1a, 64 bit: the one byte hash flurry uses (determinism hashes, checkpoint checksums, scene
// file hashes, cache keys). Not cryptographic; fast enough for a few MB a call.
#pragma once

#include <cstddef>
#include <cstdint>

namespace flurry {

inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;

// The hash of `bytes` bytes at `data`, continuing from `h` (kFnvOffset to start one).
inline std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace flurry
