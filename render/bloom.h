// Glow around bright pixels (View::bloom, [render.bloom]): a quarter-size Gaussian of each
// channel's light above a threshold, added to the frame. Plain CPU code on the read-back image.
//
// What it keeps: the bright part B = sum over pixels and channels of max(c - threshold, 0) (c in
// 0-1) of the frame as drawn. It is averaged over 4x4 blocks (weights 1/16), blurred by a
// Gaussian whose weights sum to 1 on each axis, and upsampled bilinearly (each quarter-size
// texel's weights over the frame sum to 16): so strength x B is added, less what the blur
// carries past the frame's edge (lost, never folded back), and the sum is rounded to 8 bits
// with dither whose mean is 0 (uniform, under half a step either way), so it holds on average
// over the pixels and never drifts with the light's level. A channel the glow does not reach
// keeps its byte. The order of every sum is fixed: the same bytes on any machine and any thread
// count.
#pragma once

#include <cstdint>
#include <vector>

#include "render/view.h"

namespace flurry::render {

// applyBloom's working images, kept between frames to save their allocation.
struct BloomBuffers {
  std::vector<float> bright, blurred, row, weights, dither;
  std::vector<char> litTexel;
};

// Adds bloom's glow to the width x height RGBA8 image `rgba` (rows top-down; alpha untouched).
void applyBloom(const Bloom& bloom, std::uint8_t* rgba, int width, int height, BloomBuffers& b);

// The Gaussian's sigma in quarter-size texels for a frame of `height` rows.
inline float bloomSigmaTexels(const Bloom& bloom, int height) {
  return bloom.radius * float(height) / 720.0f / 4.0f;
}

}  // namespace flurry::render
