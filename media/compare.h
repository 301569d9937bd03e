// Regression comparison of two images, following OpenImageIO idiff's conventions: per-channel
// absolute error in [0, 1]; a pixel "exceeds" a threshold when any channel's error is above it.
#pragma once

#include <string>

#include "media/image.h"

namespace flurry::media {

struct CompareThresholds {
  // Defaults: a re-render on the same machine is bit-identical and passes; a change of one 8-bit
  // step (1/255 ~ 0.0039, e.g. OSMesa against EGL) stays under warn; any pixel off by more than
  // 0.05 (~13 steps) fails, so a 5x5 regression anywhere fails however large the image.
  double warn = 0.01;
  double warnPercent = 0;
  double fail = 0.05;
  double failPercent = 0;
  double hardFail = 1.0;  // any pixel above this fails whatever the percentages (1: never)
};

enum class Verdict { Pass = 0, Warning = 1, Fail = 2 };

struct CompareResult {
  // Over R, G and B when both images are opaque (alpha then carries nothing, and PSNR matches
  // ImageMagick's and FFmpeg's), over R, G, B and A otherwise: `statChannels` says which.
  double meanError = 0, rmsError = 0, psnr = 0;  // psnr in dB, infinite when identical
  int statChannels = 4;
  double maxError = 0;
  int maxX = 0, maxY = 0, maxChannel = 0;
  long long warnPixels = 0, failPixels = 0, pixels = 0;
  Verdict verdict = Verdict::Pass;
};

// a and b must have the same size.
CompareResult compareImages(const Image& a, const Image& b, const CompareThresholds& t);

// Heat map of the largest channel error per pixel, scaled by `gain` (errors of 1/gain and more
// are white): black, red, yellow, white.
Image errorHeatMap(const Image& a, const Image& b, double gain = 20);

const char* verdictName(Verdict v);
std::string toJson(const CompareResult& r);

}  // namespace flurry::media
