#include "media/yuv_dither.h"

#include <algorithm>
#include <cmath>

namespace flurry::media {
namespace {

// lowbias32 (Chris Wellons' constants), as shaders/background.frag hashes its pixels.
std::uint32_t hash(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

// Uniform on [0, 1) from (plane, x, y, draw).
double uniform(int plane, int x, int y, int draw) {
  const std::uint32_t key = std::uint32_t(x) * 0x9e3779b9u ^ std::uint32_t(y) * 0x85ebca6bu ^
                            std::uint32_t(plane * 2 + draw) * 0xc2b2ae35u;
  return double(hash(key) >> 8) / 16777216.0;
}

}  // namespace

double triangularNoise(int plane, int x, int y) {
  return uniform(plane, x, y, 0) + uniform(plane, x, y, 1) - 1.0;
}

PlaneDither::PlaneDither(int plane, int width, int height, double amplitude)
    : width_(width), height_(height), offset_(std::size_t(width) * height) {
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      offset_[std::size_t(y) * width + x] =
          std::int16_t(128 + std::lround(256 * amplitude * triangularNoise(plane, x, y)));
}

void PlaneDither::apply(const std::uint16_t* src, int srcStride, std::uint8_t* dst,
                        int dstStride) const {
  for (int y = 0; y < height_; ++y) {
    const std::uint16_t* in = src + std::size_t(y) * srcStride;
    const std::int16_t* noise = offset_.data() + std::size_t(y) * width_;
    std::uint8_t* out = dst + std::size_t(y) * dstStride;
    for (int x = 0; x < width_; ++x)
      out[x] = std::uint8_t(std::clamp((int(in[x]) + noise[x]) >> 8, 0, 255));
  }
}

}  // namespace flurry::media
