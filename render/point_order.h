// Which points a frame draws and in what order: plain CPU code, no GL (tested without a
// context).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/draw_list.h"

namespace flurry::render {

// Side of the screen tiles drawPoints orders points by, in pixels (llvmpipe bins in 64x64).
inline constexpr int kPointTile = 64;
struct TileOrder {                  // visibleInTileOrder's scratch, kept between frames
  std::vector<std::uint32_t> tile;  // each point's bucket: group and tile, or culled
  std::vector<std::size_t> start;   // where each bucket starts in the output
};

// Points at most this many pixels across are drawn as tents (shaders/tent.frag): a bilinear
// splat over the 2x2 pixels nearest their centre, whose pixels sum to the same energy wherever
// the centre falls, so small particles do not twinkle as they cross pixels.
inline constexpr float kTentMaxPixels = 2.0f;

// Sorts `points` into `out` for drawing: first the small ones (at most kTentMaxPixels across at
// pixelsPerUnit / w), then the others, and returns how many are small. With cullAndTile, the
// points whose centres lie outside the clip volume of m are dropped (-w <= x, y, z <= w, with a
// relative margin of 1e-6; GL discards them whatever their size) and each group is ordered by
// the kPointTile-pixel tile of a width x height image its centre falls in, row by row; the
// given order holds within a tile (without cullAndTile, within each group).
// Points i with exclude[i] != 0 (exclude may be null) are dropped too: those drawn elsewhere,
// as the settled layer's.
std::size_t visibleInTileOrder(const std::vector<sim::PointVertex>& points,
                               const Eigen::Matrix4f& m, float pixelsPerUnit, int width, int height,
                               bool cullAndTile, TileOrder& scratch,
                               std::vector<sim::PointVertex>& out,
                               const std::uint8_t* exclude = nullptr);

}  // namespace flurry::render
