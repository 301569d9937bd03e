// Where the tiles of a --sheet or a --compare frame lie: C x R tiles of one size and the gutters
// between them partition the frame (the scene's width x height, or --width/--height) exactly,
// below a band for --title when --compare has one.
#pragma once

#include <vector>

#include "render/text.h"
#include "render/view.h"

namespace flurry::pipeline {

struct TileLayout {
  int width = 0, height = 0;  // the whole frame, px
  int columns = 0, rows = 0;  // 0: no tiles
  int tileWidth = 0, tileHeight = 0;
  int band = 0;           // rows above the tiles, for the title
  std::vector<int> left;  // each column's first pixel
  std::vector<int> top;   // each row's first pixel
  // The tile k's corner (left to right, top to bottom).
  int x(int k) const { return left[std::size_t(k % columns)]; }
  int y(int k) const { return top[std::size_t(k / columns)]; }
};

// A gutter's nominal width: 4 px at 720 rows, at least 2 (kGutterAt720 / 720 of the height).
inline constexpr int kGutterAt720 = 4;
int gutterWidth(int height);

// The title's band: its size at 720 rows (pipeline/overlays.cpp's titleOverlay) and the band's
// height over that size: the margin above (0.6), a DejaVu line (1.164), the box's pad (0.3) and
// as much again below, rounded up.
inline constexpr float kTitleSizeAt720 = 30;
inline constexpr float kTitleBandOverSize = 2.4f;
int titleBand(int height);

// The layout of columns x rows tiles in width x height with `band` rows above them. The tiles are
// (width - (columns - 1) * gutter) / columns wide, rounded down, and the pixels left over widen
// the gutters by one each, from the left; the same down the rows.
TileLayout layoutTiles(int width, int height, int columns, int rows, int band);

// The text scale of a tile: the frame's (height / 720) times the tile's share of the frame, the
// smaller of its width and height shares; `at` positions map each axis onto the tile.
render::TextScale tileTextScale(const TileLayout& layout);

// A colour that stands out against the background: dark grey on a light one, light on dark.
Eigen::Vector3f gutterColor(const render::View& view);

}  // namespace flurry::pipeline
