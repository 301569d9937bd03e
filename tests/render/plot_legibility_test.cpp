// Charts a viewer can read (issue 30): ink against its panel at WCAG's 4.5:1, computed and then
// read back from drawn pixels; tick labels and titles at least 10 px tall at draft size (640x360);
// plots sharing an anchor stacked, not drawn over each other. CPU only.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/plot.h"
#include "render/text.h"
#include "scene/scene_loader.h"

namespace flurry::render {
namespace {

const std::string kOrbitCharts =
    std::string(FLURRY_SOURCE_DIR) + "/scenes/course/orbit_charts.toml";

View orbitChartsView() {
  auto loaded = scene::loadSceneFile(kOrbitCharts);
  EXPECT_TRUE(loaded) << loaded.error().text();
  return loaded ? loaded->view : View{};
}

// Before the fix: the panel at 0.55 over orbit_charts' background, the inks as given. The issue
// measured 1.1:1 and 1.3:1; a lower bound of 2 keeps the figure honest without its digits.
TEST(PlotInk, TheSceneColoursWereIllegibleOnTheOldPanel) {
  const View view = orbitChartsView();
  ASSERT_EQ(view.plots.size(), 2u);
  const Eigen::Vector3f oldPanel = panelOver({0, 0, 0, 0.55f}, view.backgroundTop);
  for (const Plot& p : view.plots) {
    const double ratio = contrastRatio(p.color.head<3>(), oldPanel);
    std::printf("%s ink on the old panel: %.2f:1\n", p.series.c_str(), ratio);
    EXPECT_LT(ratio, 2.0);
  }
}

// Every ink, the defaults' and orbit_charts', on its panel over the background at both ends of
// the scene's gradient, and over black and white (any flat background a scene may give).
TEST(PlotInk, DefaultAndSceneInksReachWcagContrastOnThePanel) {
  std::vector<Plot> plots = orbitChartsView().plots;
  plots.emplace_back();  // the defaults
  const std::vector<Eigen::Vector3f> backgrounds = {
      orbitChartsView().backgroundTop, Eigen::Vector3f::Zero(), Eigen::Vector3f::Ones()};
  for (const Plot& given : plots)
    for (const Eigen::Vector3f& under : backgrounds) {
      const Plot p = withLegibleInk(given, under, under);
      const Eigen::Vector3f panel = panelOver(p.boxColor, under);
      EXPECT_GE(contrastRatio(p.color.head<3>(), panel), kMinInkContrast) << p.series;
      EXPECT_GE(contrastRatio(p.axisColor.head<3>(), panel), kMinInkContrast) << p.series;
      std::printf("%s over (%.2f %.2f %.2f): curve %.2f:1, axes %.2f:1\n", p.series.c_str(),
                  under.x(), under.y(), under.z(), contrastRatio(p.color.head<3>(), panel),
                  contrastRatio(p.axisColor.head<3>(), panel));
    }
}

// An ink that already reaches the figure is left as it is (a scene's colour is kept when it can).
TEST(PlotInk, ALegibleInkIsKept) {
  const Eigen::Vector4f white(1, 1, 1, 1);
  EXPECT_EQ(legibleInk(white, {Eigen::Vector3f::Zero()}), white);
}

void fill(media::Image& image, const Eigen::Vector3f& colour) {
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int k = 0; k < 3; ++k) image.pixel(x, y)[k] = std::uint8_t(std::lround(colour[k] * 255));
}

Eigen::Vector3f colourAt(const media::Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  return Eigen::Vector3f(p[0], p[1], p[2]) / 255.0f;
}

// Drawn and read back: the curve's fully inked pixels (those of the ink's own bytes) against a
// panel pixel inside the box, away from every line and label (its top-right corner).
TEST(PlotInk, DrawnCurvePixelsContrastWithTheirPanel) {
  auto font = Font::load(kDefaultFontPath, kDefaultFontHash);
  ASSERT_TRUE(font) << font.error().message;
  const View view = orbitChartsView();
  const PlotSeries ramp{{0, 6, 12}, {1, 2, 3.3}};
  constexpr int kMinInkPixels =
      50;  // a curve across the area has hundreds; a few AA'd ones do not count
  for (int height : {360, 720}) {
    media::Image image(height * 16 / 9, height);
    for (const Plot& given : stackPlots(view.plots, image.width, image.height)) {
      fill(image, view.backgroundTop);
      const Plot p = withLegibleInk(given, view.backgroundTop, view.backgroundBottom);
      drawPlot(image, **font, ramp, p, 12);
      const PlotBox box = plotBox(p, 1280);
      const float scale = float(height) / 720;
      const Eigen::Vector3f panel =
          colourAt(image, int((box.left + box.width) * scale) - 3, int(box.top * scale) + 2);
      int inked = 0;
      double least = 21;
      for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
          const std::uint8_t* q = image.pixel(x, y);
          bool same = true;
          for (int k = 0; k < 3; ++k) same = same && q[k] == std::lround(p.color[k] * 255);
          if (!same) continue;
          ++inked;
          least = std::min(least, contrastRatio(colourAt(image, x, y), panel));
        }
      std::printf("%s at %d rows: %d ink pixels, contrast %.2f:1\n", p.series.c_str(), height,
                  inked, least);
      EXPECT_GE(inked, kMinInkPixels) << p.series << " at " << height;
      EXPECT_GE(least, kMinInkContrast) << p.series << " at " << height;
    }
  }
}

// The rows of a glyph with at least half coverage: the height a reader sees.
int inkedRows(Font& font, char32_t c, float sizePx) {
  constexpr int kHalfCoverage = 128;
  const Font::Glyph& g = font.glyph(c, sizePx);
  int rows = 0;
  for (int y = 0; y < g.height; ++y) {
    bool any = false;
    for (int x = 0; x < g.width; ++x) any = any || g.coverage[y * g.width + x] >= kHalfCoverage;
    rows += any;
  }
  return rows;
}

// At 360 rows (draft) every digit of a tick label and a title's capitals and tall letters.
TEST(PlotLabels, AreAtLeastTenPxTallAtDraftSize) {
  auto font = Font::load(kDefaultFontPath, kDefaultFontHash);
  ASSERT_TRUE(font) << font.error().message;
  constexpr int kMinRows = 10;
  constexpr float kDraft = 360.0f / 720.0f;
  int digits = 100, title = 100;
  for (char32_t c : U"0123456789")
    digits = std::min(digits, inkedRows(**font, c, kPlotTickLabelSize * kDraft));
  for (char32_t c : U"EJRKd")
    title = std::min(title, inkedRows(**font, c, kPlotTitleSize * kDraft));
  std::printf("at 640x360: tick digits %d px, title letters %d px tall\n", digits, title);
  EXPECT_GE(digits, kMinRows);
  EXPECT_GE(title, kMinRows);
}

void expectApartAndInside(const std::vector<Plot>& plots, int width, int height) {
  const float columns = 720.0f * float(width) / float(height);
  std::vector<PlotBox> boxes;
  for (const Plot& p : plots) boxes.push_back(plotBox(p, columns));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::printf("%dx%d plot %zu: [%.0f, %.0f] x [%.0f, %.0f] at 720 rows\n", width, height, i,
                boxes[i].left, boxes[i].left + boxes[i].width, boxes[i].top,
                boxes[i].top + boxes[i].height);
    EXPECT_GE(boxes[i].left, 0);
    EXPECT_GE(boxes[i].top, 0);
    EXPECT_LE(boxes[i].left + boxes[i].width, columns);
    EXPECT_LE(boxes[i].top + boxes[i].height, 720);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_FALSE(intersects(boxes[i], boxes[j])) << i << " and " << j << " at " << width;
  }
}

// orbit_charts as given (top_right and bottom_right) and with both plots left at the default
// anchor (top_right, the case), and three at bottom_right.
TEST(PlotStack, PlotsSharingAnAnchorDoNotIntersect) {
  const View view = orbitChartsView();
  std::vector<Plot> same = view.plots;
  for (Plot& p : same) p.anchor = Overlay::Anchor::TopRight;
  std::vector<Plot> bottom(2);
  for (Plot& p : bottom) p.anchor = Overlay::Anchor::BottomRight;
  for (auto [w, h] : {std::pair{1280, 720}, std::pair{640, 360}}) {
    std::vector<std::size_t> overflow;
    expectApartAndInside(stackPlots(view.plots, w, h, &overflow), w, h);
    expectApartAndInside(stackPlots(same, w, h, &overflow), w, h);
    expectApartAndInside(stackPlots(bottom, w, h, &overflow), w, h);
    EXPECT_TRUE(overflow.empty());
  }
  std::vector<std::size_t> overflow;
  stackPlots(std::vector<Plot>(3), 1280, 720, &overflow);  // 3 x 300 px do not fit 720
  EXPECT_EQ(overflow, std::vector<std::size_t>{2});
}

// Every tick label inside the plot's panel, for series whose ticks need many digits (an RK4
// energy drifting by 1e-6, as orbit_charts' tile under --compare showed: "0.9999995" ran past
// the panel's left edge at the fixed margin, light ink on the light scene) and for plain ones:
// on a white frame, nothing is drawn outside the plot's box. 1280x720, 640x360 and a 3x1
// --compare tile's scale.
TEST(PlotLabels, TickLabelsLieInsideThePanel) {
  auto font = Font::load(kDefaultFontPath, kDefaultFontHash);
  ASSERT_TRUE(font) << font.error().message;
  const std::vector<PlotSeries> series = {
      {{0, 12}, {1, 0.9999985}}, {{0, 12}, {1, 3.3}}, {{0, 12}, {-12345.5, 98765.25}}};
  struct Frame {
    int width, height;
    float scale;
  };
  for (const Frame f : {Frame{1280, 720, 0}, Frame{640, 360, 0}, Frame{424, 720, 1.0f / 3}})
    for (const PlotSeries& s : series) {
      media::Image image(f.width, f.height);
      fill(image, {1, 1, 1});
      Plot p;
      p.anchor = Overlay::Anchor::TopRight;
      const float scale = f.scale > 0 ? f.scale : float(f.height) / 720;
      p = stackPlots({p}, f.width, f.height, nullptr, f.scale).front();
      drawPlot(image, **font, s, p, 6, f.scale);
      const PlotBox box = plotBox(p, float(f.width) / scale, float(f.height) / scale);
      int outside = 0;
      for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
          const bool in = x >= int(box.left * scale) &&
                          x < int((box.left + box.width) * scale) + 1 &&
                          y >= int(box.top * scale) && y < int((box.top + box.height) * scale) + 1;
          const std::uint8_t* q = image.pixel(x, y);
          outside += !in && (q[0] != 255 || q[1] != 255 || q[2] != 255);
        }
      EXPECT_EQ(outside, 0) << "series to " << s.y.back() << " at " << f.width << "x" << f.height;
    }
}

}  // namespace
}  // namespace flurry::render
