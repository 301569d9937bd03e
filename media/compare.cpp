#include "media/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace flurry::media {

namespace {

bool opaque(const Image& image) {
  for (std::size_t i = 3; i < image.rgba.size(); i += 4)
    if (image.rgba[i] != 255) return false;
  return true;
}

}  // namespace

CompareResult compareImages(const Image& a, const Image& b, const CompareThresholds& t) {
  CompareResult r;
  r.statChannels = opaque(a) && opaque(b) ? 3 : 4;
  r.pixels = (long long)a.width * a.height;
  double sum = 0, sumSquares = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t* pa = a.pixel(x, y);
      const std::uint8_t* pb = b.pixel(x, y);
      double worst = 0;
      for (int c = 0; c < 4; ++c) {
        const double e = std::abs(int(pa[c]) - int(pb[c])) / 255.0;
        if (c < r.statChannels) {  // an opaque pair's alpha errors are 0: only the divisor differs
          sum += e;
          sumSquares += e * e;
        }
        if (e > r.maxError) {
          r.maxError = e;
          r.maxX = x;
          r.maxY = y;
          r.maxChannel = c;
        }
        worst = std::max(worst, e);
      }
      if (worst > t.warn) ++r.warnPixels;
      if (worst > t.fail) ++r.failPixels;
    }
  const double values = double(r.pixels) * r.statChannels;
  r.meanError = values > 0 ? sum / values : 0;
  r.rmsError = values > 0 ? std::sqrt(sumSquares / values) : 0;
  r.psnr =
      r.rmsError > 0 ? 20 * std::log10(1.0 / r.rmsError) : std::numeric_limits<double>::infinity();
  const double total = double(std::max(1LL, r.pixels));
  if (r.maxError > t.hardFail || 100.0 * r.failPixels / total > t.failPercent)
    r.verdict = Verdict::Fail;
  else if (100.0 * r.warnPixels / total > t.warnPercent)
    r.verdict = Verdict::Warning;
  return r;
}

Image errorHeatMap(const Image& a, const Image& b, double gain) {
  Image out(a.width, a.height);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      int worst = 0;
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, std::abs(a.pixel(x, y)[c] - b.pixel(x, y)[c]));
      const double v = std::min(1.0, gain * worst / 255.0) * 3;  // 0..3: black-red-yellow-white
      std::uint8_t* p = out.pixel(x, y);
      p[0] = std::uint8_t(std::lround(255 * std::min(1.0, v)));
      p[1] = std::uint8_t(std::lround(255 * std::clamp(v - 1, 0.0, 1.0)));
      p[2] = std::uint8_t(std::lround(255 * std::clamp(v - 2, 0.0, 1.0)));
      p[3] = 255;
    }
  return out;
}

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Pass:
      return "PASS";
    case Verdict::Warning:
      return "WARNING";
    case Verdict::Fail:
      return "FAIL";
  }
  return "?";
}

std::string toJson(const CompareResult& r) {
  char buffer[1024];
  const char* psnr = std::isinf(r.psnr) ? "null" : nullptr;
  char psnrText[64];
  if (!psnr) {
    std::snprintf(psnrText, sizeof psnrText, "%.6g", r.psnr);
    psnr = psnrText;
  }
  std::snprintf(
      buffer, sizeof buffer,
      "{\"verdict\": \"%s\", \"pixels\": %lld, \"mean_error\": %.9g, \"rms_error\": %.9g, "
      "\"psnr_db\": %s, \"max_error\": %.9g, \"max_pixel\": [%d, %d], \"max_channel\": %d, "
      "\"warn_pixels\": %lld, \"fail_pixels\": %lld, \"stats_over\": \"%s\"}",
      verdictName(r.verdict), r.pixels, r.meanError, r.rmsError, psnr, r.maxError, r.maxX, r.maxY,
      r.maxChannel, r.warnPixels, r.failPixels, r.statChannels == 3 ? "RGB" : "RGBA");
  return buffer;
}

}  // namespace flurry::media
