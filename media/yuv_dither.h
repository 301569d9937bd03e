// Rounds 16-bit YUV planes to 8 bits with a fixed dither pattern: what keeps a dark gradient
// from coming back out of the encoder as bands (docs/performance.md, 2026-12-22).
#pragma once

#include <cstdint>
#include <vector>

namespace flurry::media {

// One plane of samples in 1/256 of an 8-bit step (FFmpeg's yuv420p16 as swscale writes it:
// 8-bit level v is v << 8), rounded to 8 bits with triangular noise of `amplitude` steps either
// way. The noise is a hash of (plane, x, y) computed once: every frame, every run and every
// thread count get the same pattern, and as the pattern stands still the encoder codes it once
// and predicts it in every later frame (a noise drawn per frame is new detail in every frame and
// costs bits in each).
class PlaneDither {
 public:
  PlaneDither(int plane, int width, int height, double amplitude);
  // src: width x height samples, srcStride in samples; dst: 8-bit, dstStride in bytes.
  void apply(const std::uint16_t* src, int srcStride, std::uint8_t* dst, int dstStride) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  std::vector<std::int16_t> offset_;  // noise + 1/2 step, in 1/256 steps, row-major
};

// Triangular noise on (-1, 1) from the hash of (plane, x, y): the sum of two uniform variates
// less one. Exposed for its test (mean, spread, independence of neighbours).
double triangularNoise(int plane, int x, int y);

}  // namespace flurry::media
