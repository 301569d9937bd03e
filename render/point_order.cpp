#include "render/point_order.h"

#include <algorithm>
#include <cmath>

namespace flurry::render {

// GL discards a point whose centre lies outside the clip volume, whatever its size; dropping
// those here changes no pixel (tested) and keeps llvmpipe on its fast path: a single clipped
// vertex sends its whole batch through the draw module's clipping stage (bench/render_frame
// SnowFrame: 17.7 ms a frame culled, 20.8 ms not). The test keeps a relative margin of 1e-6 so
// that rounding here never drops a point GL would draw; GL clips the few it lets through.
// The kept points are then ordered by screen tile (a stable counting sort), so each batch of
// drawPoints touches a few of llvmpipe's 64x64 tiles instead of all of them: SnowFrame 16.7 ms
// against 18.3 ms, and a snow render 13.9 s against 15.0-15.8 s (the framebuffer and the bins
// stay in cache while x264 runs on the other core).
// Small points (tents) and the others are drawn by two programs, so they are sorted into two
// groups: a counting sort on (group, tile), stable, with the tile 0 when not tiling.
std::size_t visibleInTileOrder(const std::vector<sim::PointVertex>& points,
                               const Eigen::Matrix4f& m, float pixelsPerUnit, int width, int height,
                               bool cullAndTile, TileOrder& scratch,
                               std::vector<sim::PointVertex>& out, const std::uint8_t* exclude) {
  const int tilesX = cullAndTile ? (width + kPointTile - 1) / kPointTile : 1;
  const int tilesY = cullAndTile ? (height + kPointTile - 1) / kPointTile : 1;
  const std::uint32_t tiles = std::uint32_t(tilesX * tilesY);
  const std::uint32_t culled = 2 * tiles;  // the last bucket, cut off at the end
  const std::size_t n = points.size();
  scratch.tile.resize(n);
  scratch.start.assign(std::size_t(culled) + 2, 0);
  std::uint32_t* key = scratch.tile.data();
  std::size_t* count = scratch.start.data() + 1;
  const float margin = 1 + 1e-6f;
  // Tile column and row of the centre: (ndc + 1) / 2 * size / kPointTile (clip y is flipped, as
  // render() flips it: the order only needs to be a fixed function of the position).
  const float sx = 0.5f * float(width) / float(kPointTile);
  const float sy = 0.5f * float(height) / float(kPointTile);
  for (std::size_t i = 0; i < n; ++i) {
    const sim::PointVertex& p = points[i];
    const float x = m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2) * p.z + m(0, 3);
    const float y = m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2) * p.z + m(1, 3);
    const float z = m(2, 0) * p.x + m(2, 1) * p.y + m(2, 2) * p.z + m(2, 3);
    const float w = m(3, 0) * p.x + m(3, 1) * p.y + m(3, 2) * p.z + m(3, 3);
    const float wm = w * margin;
    // w > 0 also drops the degenerate w = 0 at the eye, where 1 / w below is not finite.
    const bool inside = w > 0 && std::abs(x) <= wm && std::abs(y) <= wm && std::abs(z) <= wm;
    // Small: as points.vert measures it (w clamped there as here), the group decided once, here.
    const bool small = p.size * pixelsPerUnit <= kTentMaxPixels * std::max(w, 1e-6f);
    std::uint32_t k = small ? 0 : tiles;
    if (cullAndTile) {
      const float invW = inside ? 1 / w : 0.0f;
      const int tx = std::clamp(int((x * invW + 1) * sx), 0, tilesX - 1);
      const int ty = std::clamp(int((y * invW + 1) * sy), 0, tilesY - 1);
      k = inside ? k + std::uint32_t(ty * tilesX + tx) : culled;
    }
    if (exclude && exclude[i]) k = culled;
    key[i] = k;
    ++count[k];
  }
  for (std::size_t k = 1; k < scratch.start.size(); ++k) scratch.start[k] += scratch.start[k - 1];
  const std::size_t small = scratch.start[tiles], kept = scratch.start[culled];
  // Every point to its place, the culled ones after the kept, which is where out is cut.
  out.resize(n);
  std::size_t* next = scratch.start.data();
  for (std::size_t i = 0; i < n; ++i) out[next[key[i]]++] = points[i];
  out.resize(kept);
  return small;
}

}  // namespace flurry::render
