// The tiles of --sheet and --compare: they and their gutters partition the frame, and every
// overlay's text lies inside its tile (issue 30).
#include "pipeline/tile_layout.h"

#include <gtest/gtest.h>

#include <string>

#include "pipeline/overlays.h"
#include "scene/scene_loader.h"

namespace flurry::pipeline {
namespace {

// Both frame sizes the issue watched: the final one and draft (--draft halves it).
constexpr int kSizes[2][2] = {{1280, 720}, {640, 360}};

// The gutters between `count` spans: what is left of `extent` past the spans' ends.
void expectPartition(const std::vector<int>& starts, int from, int extent, int size, int gutter) {
  ASSERT_FALSE(starts.empty());
  EXPECT_EQ(starts.front(), from);
  for (std::size_t k = 1; k < starts.size(); ++k) {
    const int gap = starts[k] - starts[k - 1] - size;
    EXPECT_GE(gap, gutter);
    EXPECT_LE(gap, gutter + 1);  // the pixels left over widen a gutter by one at most
  }
  EXPECT_EQ(starts.back() + size, from + extent);  // the last tile ends on the frame's edge
}

TEST(TileLayout, TilesAndGuttersPartitionTheFrameExactly) {
  for (const auto& size : kSizes)
    for (int c = 1; c <= 4; ++c)
      for (int r = 1; r <= 3; ++r) {
        SCOPED_TRACE(std::to_string(c) + "x" + std::to_string(r) + " at " +
                     std::to_string(size[0]));
        const TileLayout l = layoutTiles(size[0], size[1], c, r, 0);
        const int gutter = gutterWidth(size[1]);
        EXPECT_EQ(gutter, size[1] == 720 ? 4 : 2);
        expectPartition(l.left, 0, size[0], l.tileWidth, gutter);
        expectPartition(l.top, 0, size[1], l.tileHeight, gutter);
      }
  const TileLayout three = layoutTiles(1280, 720, 3, 1, 0);  // the 1278 px sheet
  EXPECT_EQ(three.tileWidth, 424);
  EXPECT_EQ(three.left[2] + three.tileWidth, 1280);
  const TileLayout one = layoutTiles(1280, 720, 1, 1, 0);
  EXPECT_EQ(one.tileWidth, 1280);
  EXPECT_EQ(one.tileHeight, 720);
}

// The course lessons (docs/course.md): orbit.toml and orbit_charts.toml --compare with 2, 3 and 4
// methods, the HUD with the longest method name and a blown-up energy; every overlay's and
// plot's box inside its tile, and the title's inside the band above the tiles. Before, the
// charts' 480 x 300 px plots were refused in a 3x1 tile ("larger than the 424x720 frame").
TEST(TileLayout, CompareOverlaysAndPlotsLieInsideTheirTiles) {
  for (const char* scene : {"orbit.toml", "orbit_charts.toml"}) {
    auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/course/" + scene);
    ASSERT_TRUE(loaded) << loaded.error().text();
    auto font = loadRenderFont(loaded->view);
    ASSERT_TRUE(font) << font.error().message;
    sim::Model model = loaded->model;
    model.method = sim::Method::SymplecticEuler;
    const SimulationFeed::Stats stats{.alive = 2, .energy = 7244.123, .kinetic = 1};
    const SimulationFeed::Frame frame{
        .list = nullptr, .index = 599, .time = 19.97, .stats = &stats};
    for (const auto& size : kSizes)
      for (int n = 2; n <= 4; ++n) {
        SCOPED_TRACE(std::string(scene) + ", " + std::to_string(n) + " tiles at " +
                     std::to_string(size[0]));
        const int columns = n == 4 ? 2 : n, rows = n == 4 ? 2 : 1;
        const TileLayout l = layoutTiles(size[0], size[1], columns, rows, titleBand(size[1]));
        render::View view = loaded->view;
        view.width = l.tileWidth, view.height = l.tileHeight;
        auto overlays = FrameOverlays::create(view, model, "orbit", "Three methods", {}, *font,
                                              false, tileTextScale(l));
        ASSERT_TRUE(overlays && *overlays) << (overlays ? "" : overlays.error().text());
        const media::Image tile(l.tileWidth, l.tileHeight);
        auto boxes = (*overlays)->boxes(tile, frame);
        EXPECT_EQ(boxes.size(), loaded->view.overlays.size());  // no title in a tile
        const auto plots = (*overlays)->plotBoxes(tile);
        EXPECT_EQ(plots.size(), loaded->view.plots.size());
        boxes.insert(boxes.end(), plots.begin(), plots.end());
        for (const render::TextBox& b : boxes) {
          EXPECT_GE(b.x0, 0);
          EXPECT_GE(b.y0, 0);
          EXPECT_LE(b.x1, l.tileWidth);
          EXPECT_LE(b.y1, l.tileHeight);
        }
        const media::Image whole(l.width, l.height);
        const render::Overlay title = titleOverlay();
        const render::TextBox t = render::measureText(whole, **font, "Three methods", title,
                                                      render::frameTextScale(whole));
        EXPECT_GE(t.y0, 0);
        EXPECT_LE(t.y1, l.band);
        EXPECT_GE(t.x0, 0);
        EXPECT_LE(t.x1, l.width);
      }
  }
}

}  // namespace
}  // namespace flurry::pipeline
