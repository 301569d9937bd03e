#include "render/bloom.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

// On the CPU rather than as GL passes (the read-back image is in memory anyway): the same
// quarter-size blur as four full-screen GL passes (threshold and 4x4 mean, blur along x, along
// y, bilinear add) took llvmpipe 44 ms more a 1280x720 fireworks frame (bench/render_frame
// FireworksFrame, 126% of the frame), this 2.7 ms of CPU (10%). Here the full-size work is a table
// look-up a pixel, and the rows and 4-pixel blocks the glow does not reach are skipped.

namespace flurry::render {

namespace {

constexpr int kFactor = 4;  // the quarter-size image's texels are 4x4 pixels
// The dither repeats every 64 px each way, a table made once: hashing each pixel cost 6% of the
// bloom, and a 64 px period of noise under half a step does not show.
constexpr int kDitherTile = 64;

// (0, 1), from a hash of the pixel (lowbias32, Chris Wellons' constants; as shaders/
// background.frag, with another offset so the glow's pattern is not the background's).
float uniformAt(int x, int y) {
  std::uint32_t h =
      (std::uint32_t(x) + 40503u) * 0x9e3779b9u ^ (std::uint32_t(y) + 27449u) * 0x85ebca6bu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return (float(h >> 8) + 0.5f) / 16777216.0f;
}

// out (qw x qh texels, RGB): the mean over each 4x4 block of max(c - threshold, 0). The
// threshold comes before the mean, not after: a 1 px spark averaged first would fall below it.
// rowAny[ty]: the texel row holds light.
void brightPart(float threshold, const std::uint8_t* rgba, int w, int h, int qw,
                std::vector<float>& out, std::vector<char>& rowAny) {
  float excess[256];  // per byte, / 16: the block's sum is then its mean
  int first = 256;    // the smallest byte above the threshold
  for (int i = 255; i >= 0; --i) {
    excess[i] = std::max(0.0f, float(i) / 255.0f - threshold) / 16.0f;
    if (excess[i] > 0) first = i;
  }
  std::fill(out.begin(), out.end(), 0.0f);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* line = rgba + std::size_t(y) * std::size_t(w) * 4;
    float* row = &out[std::size_t(y / kFactor) * std::size_t(qw) * 3];
    for (int x0 = 0; x0 < w; x0 += kFactor) {
      // The block's 4 pixels of this row tested without a branch (most of a frame is dark).
      const int end = std::min(w, x0 + kFactor);
      bool hit = false;
      for (int x = x0; x < end; ++x) {
        const std::uint8_t* p = line + 4 * std::size_t(x);
        hit |= (p[0] >= first) | (p[1] >= first) | (p[2] >= first);
      }
      if (!hit) continue;
      float* t = row + std::size_t(x0 / kFactor) * 3;
      for (int x = x0; x < end; ++x)
        for (int c = 0; c < 3; ++c) t[c] += excess[line[4 * std::size_t(x) + std::size_t(c)]];
      rowAny[std::size_t(y / kFactor)] = 1;
    }
  }
}

// Uniform noise under half a step either way (addToPixel), a pixel of the tile each; 0.998: no
// value lands on a tie between two steps.
void makeDitherTile(std::vector<float>& tile) {
  tile.resize(std::size_t(kDitherTile) * kDitherTile);
  for (int y = 0; y < kDitherTile; ++y)
    for (int x = 0; x < kDitherTile; ++x)
      tile[std::size_t(y) * kDitherTile + std::size_t(x)] = 0.998f * (uniformAt(x, y) - 0.5f);
}

// One axis of the Gaussian: out[i] = sum over k of weights[k + n] in[i + k step], for the
// texels i + k step inside the image (the others are black: light blurred off the frame is
// lost). The k loop is outside the texel loop so that the latter vectorises; each out[i] still
// adds its terms in the order of k, whatever the machine.
void blurRow(const float* in, float* out, int count, int stride,
             const std::vector<float>& weights) {
  const int n = int(weights.size() / 2);
  std::fill(out, out + count * stride, 0.0f);
  for (int k = -n; k <= n; ++k) {
    const float wk = weights[std::size_t(k + n)];
    const int lo = std::max(0, -k) * stride, hi = std::min(count, count - k) * stride;
    for (int i = lo; i < hi; ++i) out[i] += wk * in[i + k * stride];
  }
}

// p's RGB += scale x (the glow between texels r0 and r1, weight wx on r1), dithered.
inline void addToPixel(std::uint8_t* p, const float* l, const float* c, const float* r, float wl,
                       float wc, float wr, float scale, float u) {
  // Uniform noise under half a step either way: E[round(v + u)] = v, so the light added holds
  // on average, and v + u stays above -1/2 where the clamp at 0 would add light (the
  // background's triangular noise reaches -1 step: over black it would add 1/8 step a pixel).
  for (int k = 0; k < 3; ++k) {
    const float v = wl * l[k] + wc * c[k] + wr * r[k];
    if (v <= 0) continue;  // a channel the glow does not reach keeps its byte
    // Rounded to nearest by truncation: the sum + 1/2 is > 0 (v > 0, u > -1/2).
    const int out = int(float(p[k]) + scale * v + u + 0.5f);
    p[k] = std::uint8_t(std::min(out, 255));
  }
}

// Pixel 4m + j lies (j + 0.5) / 4 - 0.5 texels from texel m's centre: between texels
// m + kFirst[j] and the next, with weight kWeight[j] on the next.
constexpr int kFirst[kFactor] = {-1, -1, 0, 0};
constexpr float kWeight[kFactor] = {0.625f, 0.875f, 0.125f, 0.375f};

// One row of pixels p += scale x the glow of `row` (a quarter-size row, already interpolated
// between texel rows), upsampled along x a block of 4 pixels at a time: the block of texel m
// reads texels m - 1, m and m + 1 (clamped) with fixed weights, and a block whose three hold no
// glow is skipped. ditherRow: the dither tile's row for this pixel row.
void addGlowRow(const float* row, const char* litTexel, int qw, std::uint8_t* p, int w, float scale,
                const float* ditherRow) {
  // Pixel j of the block: (1 - kWeight[j]) on texel m + kFirst[j], kWeight[j] on the next, as
  // weights on texels m - 1, m, m + 1.
  constexpr float kLeft[kFactor] = {0.375f, 0.125f, 0, 0};
  constexpr float kCentre[kFactor] = {0.625f, 0.875f, 0.875f, 0.625f};
  constexpr float kRight[kFactor] = {0, 0, 0.125f, 0.375f};
  for (int m = 0; m < qw; ++m) {
    const int l = std::max(m - 1, 0), r = std::min(m + 1, qw - 1);
    if (!litTexel[l] && !litTexel[m] && !litTexel[r]) continue;
    const float *tl = &row[3 * std::size_t(l)], *tc = &row[3 * std::size_t(m)],
                *tr = &row[3 * std::size_t(r)];
    const int x0 = kFactor * m, end = std::min(kFactor, w - x0);
    for (int j = 0; j < end; ++j)
      addToPixel(p + 4 * std::size_t(x0 + j), tl, tc, tr, kLeft[j], kCentre[j], kRight[j], scale,
                 ditherRow[(x0 + j) % kDitherTile]);
  }
}

// rgba += strength x glow upsampled bilinearly (pixel x's centre at (x + 0.5) / 4 - 0.5 texels,
// clamped to the edge), dithered and rounded. Texel rows the glow does not reach are skipped.
void addGlow(float strength, const std::vector<float>& glow, const std::vector<char>& lit,
             std::uint8_t* rgba, int w, int h, int qw, int qh, BloomBuffers& b) {
  const std::size_t rowSize = std::size_t(qw) * 3;
  b.row.resize(rowSize);
  b.litTexel.resize(std::size_t(qw));
  const float scale = 255.0f * strength;
  for (int y = 0; y < h; ++y) {
    const int m = y / kFactor, j = y % kFactor;
    const int t0 = std::clamp(m + kFirst[j], 0, qh - 1);
    const int t1 = std::clamp(m + kFirst[j] + 1, 0, qh - 1);
    if (!lit[std::size_t(t0)] && !lit[std::size_t(t1)]) continue;
    const float wy = kWeight[j];
    const float* a = &glow[std::size_t(t0) * rowSize];
    const float* c = &glow[std::size_t(t1) * rowSize];
    for (std::size_t i = 0; i < rowSize; ++i) b.row[i] = (1 - wy) * a[i] + wy * c[i];
    for (std::size_t t = 0; t < std::size_t(qw); ++t)  // every term is >= 0
      b.litTexel[t] = b.row[3 * t] + b.row[3 * t + 1] + b.row[3 * t + 2] > 0;
    addGlowRow(b.row.data(), b.litTexel.data(), qw, rgba + std::size_t(y) * std::size_t(w) * 4, w,
               scale, &b.dither[std::size_t(y % kDitherTile) * kDitherTile]);
  }
}

// The Gaussian's weights to 3 sigma, normalised to sum 1 (in double, then rounded once).
void gaussianWeights(float sigma, std::vector<float>& weights) {
  const int n = int(std::ceil(3 * sigma));
  std::vector<double> g(std::size_t(2 * n + 1));
  for (int k = -n; k <= n; ++k) g[std::size_t(k + n)] = std::exp(-0.5 * k * k / (sigma * sigma));
  double total = 0;
  for (double v : g) total += v;
  weights.resize(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) weights[k] = float(g[k] / total);
}

}  // namespace

void applyBloom(const Bloom& bloom, std::uint8_t* rgba, int width, int height, BloomBuffers& b) {
  const int qw = (width + kFactor - 1) / kFactor, qh = (height + kFactor - 1) / kFactor;
  const std::size_t texels = std::size_t(qw) * std::size_t(qh) * 3, rowSize = std::size_t(qw) * 3;
  b.bright.resize(texels);
  b.blurred.resize(texels);
  std::vector<char> any(std::size_t(qh), 0);
  brightPart(bloom.threshold, rgba, width, height, qw, b.bright, any);

  gaussianWeights(bloomSigmaTexels(bloom, height), b.weights);
  const int n = int(b.weights.size() / 2);

  // Along x, row by row (rows without light stay black), then along y, into bright.
  for (int y = 0; y < qh; ++y) {
    float* out = &b.blurred[std::size_t(y) * rowSize];
    if (any[std::size_t(y)])
      blurRow(&b.bright[std::size_t(y) * rowSize], out, qw, 3, b.weights);
    else
      std::fill(out, out + rowSize, 0.0f);
  }
  // Along y, into bright: each row the weighted sum of the rows within n that hold light, in
  // the order of k; rows the glow does not reach are black.
  std::vector<char> lit(std::size_t(qh), 0);  // the glow reaches the texel row
  for (int y = 0; y < qh; ++y) {
    float* out = &b.bright[std::size_t(y) * rowSize];
    std::fill(out, out + rowSize, 0.0f);
    for (int k = std::max(-n, -y); k <= std::min(n, qh - 1 - y); ++k) {
      if (!any[std::size_t(y + k)]) continue;
      lit[std::size_t(y)] = 1;
      const float wk = b.weights[std::size_t(k + n)];
      const float* in = &b.blurred[std::size_t(y + k) * rowSize];
      for (std::size_t i = 0; i < rowSize; ++i) out[i] += wk * in[i];
    }
  }
  if (b.dither.empty()) makeDitherTile(b.dither);
  addGlow(bloom.strength, b.bright, lit, rgba, width, height, qw, qh, b);
}

}  // namespace flurry::render
