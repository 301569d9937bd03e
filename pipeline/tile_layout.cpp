#include "pipeline/tile_layout.h"

#include <algorithm>
#include <cmath>

namespace flurry::pipeline {
namespace {

// `count` spans of `size` px along `extent` px from `from`, the gutters between them sharing what
// is left: the span starts.
std::vector<int> spanStarts(int from, int extent, int count, int size) {
  std::vector<int> starts;
  const int gaps = count - 1, spare = extent - count * size;
  int at = from;
  for (int k = 0; k < count; ++k) {
    starts.push_back(at);
    if (k < gaps) at += size + spare / gaps + (k < spare % gaps ? 1 : 0);
  }
  return starts;
}

}  // namespace

int gutterWidth(int height) {
  return std::max(2, int(std::lround(kGutterAt720 * double(height) / 720.0)));
}

int titleBand(int height) {
  return int(std::ceil(kTitleBandOverSize * kTitleSizeAt720 * float(height) / 720.0f));
}

TileLayout layoutTiles(int width, int height, int columns, int rows, int band) {
  TileLayout l;
  l.width = width, l.height = height, l.columns = columns, l.rows = rows, l.band = band;
  const int gutter = gutterWidth(height);
  const int below = height - band;
  l.tileWidth = std::max(1, (width - (columns - 1) * gutter) / columns);
  l.tileHeight = std::max(1, (below - (rows - 1) * gutter) / rows);
  l.left = spanStarts(0, width, columns, l.tileWidth);
  l.top = spanStarts(band, below, rows, l.tileHeight);
  return l;
}

render::TextScale tileTextScale(const TileLayout& l) {
  const float frame = float(l.height) / 720.0f;
  const float sx = float(l.tileWidth) / float(l.width);
  const float sy = float(l.tileHeight) / float(l.height);
  return {frame * std::min(sx, sy), {frame * sx, frame * sy}};
}

Eigen::Vector3f gutterColor(const render::View& view) {
  const Eigen::Vector3f mean = 0.5f * (view.backgroundTop + view.backgroundBottom);
  const float luma = 0.2126f * mean.x() + 0.7152f * mean.y() + 0.0722f * mean.z();
  return luma > 0.5f ? Eigen::Vector3f(0.25f, 0.25f, 0.25f) : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
}

}  // namespace flurry::pipeline
