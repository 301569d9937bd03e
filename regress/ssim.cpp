#include "regress/ssim.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace flurry::regress {
namespace {

// The paper's constants: C1 = (K1 L)^2, C2 = (K2 L)^2 with K1 = 0.01, K2 = 0.03 and the dynamic
// range L = 255 of 8-bit luma. They keep the ratios finite where the means or variances are ~0.
constexpr double kDynamicRange = 255;
constexpr double kC1 = (0.01 * kDynamicRange) * (0.01 * kDynamicRange);
constexpr double kC2 = (0.03 * kDynamicRange) * (0.03 * kDynamicRange);
constexpr int kWindow = 11;  // the paper's circular-symmetric Gaussian window, sigma 1.5
constexpr double kSigma = 1.5;

std::vector<double> luma(const media::Image& image) {
  std::vector<double> out(std::size_t(image.width) * image.height);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint8_t* p = &image.rgba[i * 4];
    out[i] = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
  }
  return out;
}

std::vector<double> gaussian(int size) {
  std::vector<double> w(std::size_t(size), 0.0);
  double sum = 0;
  for (int i = 0; i < size; ++i) {
    const double d = i - (size - 1) / 2.0;
    w[std::size_t(i)] = std::exp(-d * d / (2 * kSigma * kSigma));
    sum += w[std::size_t(i)];
  }
  for (double& v : w) v /= sum;
  return w;
}

// The five weighted moments of one window: means, second moments and the cross moment.
struct Moments {
  double a = 0, b = 0, aa = 0, bb = 0, ab = 0;
};

double ssimOf(const Moments& m) {
  const double varA = m.aa - m.a * m.a, varB = m.bb - m.b * m.b, cov = m.ab - m.a * m.b;
  return ((2 * m.a * m.b + kC1) * (2 * cov + kC2)) /
         ((m.a * m.a + m.b * m.b + kC1) * (varA + varB + kC2));
}

// Separable filtering: the rows first, each row's window sums kept for the columns, so a window
// costs 2 x 11 weights instead of 121 (the images here are small, the suites large).
std::vector<Moments> filterRows(const std::vector<double>& a, const std::vector<double>& b,
                                int width, int height, const std::vector<double>& w) {
  const int size = int(w.size()), outWidth = width - size + 1;
  std::vector<Moments> rows(std::size_t(outWidth) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < outWidth; ++x) {
      Moments m;
      for (int k = 0; k < size; ++k) {
        const std::size_t i = std::size_t(y) * width + x + k;
        const double wk = w[std::size_t(k)];
        m.a += wk * a[i], m.b += wk * b[i];
        m.aa += wk * a[i] * a[i], m.bb += wk * b[i] * b[i], m.ab += wk * a[i] * b[i];
      }
      rows[std::size_t(y) * outWidth + x] = m;
    }
  return rows;
}

}  // namespace

double ssim(const media::Image& a, const media::Image& b) {
  const int width = a.width, height = a.height;
  if (width <= 0 || height <= 0) return 1;
  const int size = std::min({kWindow, width, height});
  const std::vector<double> w = gaussian(size);
  const std::vector<Moments> rows = filterRows(luma(a), luma(b), width, height, w);
  const int outWidth = width - size + 1, outHeight = height - size + 1;
  double sum = 0;
  for (int y = 0; y < outHeight; ++y)
    for (int x = 0; x < outWidth; ++x) {
      Moments m;
      for (int k = 0; k < size; ++k) {
        const Moments& r = rows[std::size_t(y + k) * outWidth + x];
        const double wk = w[std::size_t(k)];
        m.a += wk * r.a, m.b += wk * r.b, m.aa += wk * r.aa, m.bb += wk * r.bb, m.ab += wk * r.ab;
      }
      sum += ssimOf(m);
    }
  return sum / (double(outWidth) * outHeight);
}

}  // namespace flurry::regress
