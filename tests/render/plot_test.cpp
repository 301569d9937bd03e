// [[plot]] sizes and places against the frame they are drawn on, and drawPlot's work bounded
// whatever it is given (issue 29: a 1e9 px plot on a 64x48 clip spun for minutes). CPU only; the
// end-to-end cases stop before any GL context is made.
#include "render/plot.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "render/text.h"
#include "scene/scene_loader.h"
#include "support/run_flurry.h"

namespace flurry::render {
namespace {

namespace fs = std::filesystem;

const char* kScene = R"(dimension = 2
duration = 1.0
dt = 0.1
method = "euler"
[[particle]]
position = [0, 0]
velocity = [1, 0]
[render]
width = 1280
height = 720
[[plot]]
series = "kinetic"
)";

TEST(PlotFits, ASizeOrPlaceOutsideTheFrameIsRefusedAtItsKey) {
  Plot p;
  p.sizeAt = {"s.toml", 14, 8};
  p.atAt = {"s.toml", 15, 6};
  EXPECT_TRUE(checkPlotFits(p, 64, 48));  // 400 x 220 of 960 x 720 at 720 rows
  p.size = {1e9f, 1e9f};
  Status big = checkPlotFits(p, 64, 48);
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().text(),
            "s.toml:14:8: 'size' = [1e+09, 1e+09] px is larger than the 64x48 frame it is drawn "
            "on, 960 x 720 px at 720 rows; give a size of at most [960, 720]");
  p.size = {400, 721};  // a frame is 720 px tall at 720 rows, whatever its pixels
  EXPECT_FALSE(checkPlotFits(p, 1280, 720));
  p.size = {1281, 220};
  EXPECT_FALSE(checkPlotFits(p, 1280, 720));
  EXPECT_TRUE(checkPlotFits(p, 2560, 720));
  p.size = {400, 220};
  p.atGiven = true;
  p.at = {961, 10};
  Status far = checkPlotFits(p, 64, 48);
  ASSERT_FALSE(far);
  EXPECT_EQ(far.error().text().rfind("s.toml:15:6: 'at' = [961, 10] px is outside the 64x48", 0),
            0u)
      << far.error().text();
  p.at = {960, 720};  // the far corner is in the frame
  EXPECT_TRUE(checkPlotFits(p, 64, 48));
}

// Drawn anyway (a caller that did not check), a huge or far plot and a series whose tick step is
// below its values' precision cost about what a frame-sized plot costs.
TEST(PlotDrawing, WorkIsBoundedWhateverThePlotAndSeries) {
  auto font = Font::load(kDefaultFontPath, kDefaultFontHash);
  ASSERT_TRUE(font) << font.error().message;
  media::Image image(64, 48);
  PlotSeries constant{{0, 1, 2}, {1e20, 1e20, 1e20}};  // ticks of 0.5 do not move 1e20
  PlotSeries ramp{{0, 1, 2}, {0, 1, 2}};
  Plot plot;
  const auto start = std::chrono::steady_clock::now();
  drawPlot(image, **font, constant, plot, 1.0);
  for (float size : {1e7f, 1e9f, 1e30f, std::numeric_limits<float>::infinity()}) {
    plot.size = {size, size};
    drawPlot(image, **font, ramp, plot, 1.0);
  }
  plot.size = {400, 220};
  plot.atGiven = true;
  plot.at = {-1e30f, 1e30f};
  drawPlot(image, **font, ramp, plot, 1.0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Each draw is a few thousand pixels (~1 ms); 5 s leaves room for a sanitizer build. Before
  // the fix the first draw never ended and 1e9 px took more than 60 s.
  EXPECT_LT(seconds, 5.0);
}

TEST(PlotFits, TheSceneLoaderBoundsSizeAndPlace) {
  const std::string base = std::string(kScene);
  auto ok = scene::loadSceneString(base + "size = [16384, 300]\n", "p.toml");
  EXPECT_TRUE(ok) << ok.error().text();
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->view.plots[0].sizeAt.text(), "p.toml:13:8");
  EXPECT_EQ(ok->view.plots[0].atAt.text(), "p.toml:11:1");  // the [[plot]] table's line
  auto huge = scene::loadSceneString(base + "size = [1e9, 1e9]\n", "p.toml");
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().text().rfind("p.toml:13:8: 'size' must be [width, height] of 40 to "
                                      "16384 px each",
                                      0),
            0u)
      << huge.error().text();
  auto away = scene::loadSceneString(base + "at = [-5, 10]\n", "p.toml");
  ASSERT_FALSE(away);
  EXPECT_EQ(away.error().text().rfind("p.toml:13:6: 'at' must be [x, y] px", 0), 0u)
      << away.error().text();
}

// The frame is the command line's (--width, --height) when it gives one: the check waits for it.
TEST(PlotFits, TheRenderRefusesAPlotLargerThanItsFrameBeforeDrawing) {
  const fs::path dir = fs::temp_directory_path() / ("flurry_plot_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path scene = dir / "wide.toml";
  std::ofstream(scene) << kScene << "size = [1000, 300]\n";
  const std::string out = (dir / "clip.mp4").string();
  auto fits = test::runFlurry("render " + scene.string() + " -q --width 64 --height 48 -o " + out);
  EXPECT_EQ(fits.status, 2) << fits.output;
  EXPECT_NE(fits.output.find(scene.string() +
                             ":13:8: 'size' = [1000, 300] px is larger than the 64x48 frame"),
            std::string::npos)
      << fits.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace flurry::render
