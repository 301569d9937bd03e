#include "regress/verdict.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>

namespace flurry::regress {
namespace {

std::string format(const char* pattern, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

// Which of the pixel thresholds failed, first found first: the report's one-line reason.
std::string pixelFailure(const media::CompareResult& r, double ssim, const Thresholds& t) {
  const media::CompareThresholds& c = t.compare;
  const double total = double(std::max(1LL, r.pixels));
  if (r.verdict == media::Verdict::Fail && r.maxError > c.hardFail)
    return format("max error %.4g above hardfail %.4g", r.maxError, c.hardFail);
  if (r.verdict == media::Verdict::Fail)
    return format("%.4g%% of pixels above fail, more than failpercent %.4g%%",
                  100.0 * double(r.failPixels) / total, c.failPercent) +
           format(" (fail %.4g, max error %.4g)", c.fail, r.maxError);
  if (t.maxMean && r.meanError > *t.maxMean)
    return format("mean error %.4g above mean %.4g", r.meanError, *t.maxMean);
  if (t.minSsim && ssim < *t.minSsim) return format("SSIM %.6f below ssim %.6f", ssim, *t.minSsim);
  return {};
}

}  // namespace

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Pass:
      return "pass";
    case Verdict::Warning:
      return "warning";
    case Verdict::Updated:
      return "updated";
    case Verdict::PhysicsChanged:
      return "physics changed";
    case Verdict::DrawingChanged:
      return "drawing changed";
    case Verdict::MissingGolden:
      return "missing golden";
    case Verdict::CouldNotRun:
      return "could not run";
  }
  return "?";
}

bool isFailure(Verdict v) {
  return v == Verdict::PhysicsChanged || v == Verdict::DrawingChanged ||
         v == Verdict::MissingGolden;
}

Verdict judge(std::uint64_t goldenHash, std::uint64_t newHash, const media::CompareResult& r,
              double ssim, const Thresholds& t, std::string& why) {
  const std::string pixels = pixelFailure(r, ssim, t);
  if (goldenHash != newHash) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "the state hash is %016" PRIx64 ", the golden's %016" PRIx64 "; ", newHash,
                  goldenHash);
    why = buffer + (pixels.empty() ? std::string("the pixels are within the thresholds")
                                   : "the pixels too: " + pixels);
    return Verdict::PhysicsChanged;
  }
  if (!pixels.empty()) {
    why = "same state hash, but " + pixels;
    return Verdict::DrawingChanged;
  }
  if (r.verdict == media::Verdict::Warning) {
    why = format("%.0f pixels above warn %.4g", double(r.warnPixels), t.compare.warn);
    return Verdict::Warning;
  }
  why = "same state hash, pixels within the thresholds";
  return Verdict::Pass;
}

bool failsSuite(Verdict v, bool strict) {
  return isFailure(v) || (strict && v == Verdict::Warning);
}

int suiteExitCode(const std::vector<FrameResult>& results, bool strict) {
  int code = kSuitePassed;
  for (const FrameResult& r : results) {
    if (r.verdict == Verdict::CouldNotRun) return kSuiteCouldNotRun;
    if (isFailure(r.verdict)) code = kSuiteRegressed;
    if (strict && r.verdict == Verdict::Warning && code == kSuitePassed) code = kSuiteWarnings;
  }
  return code;
}

}  // namespace flurry::regress
