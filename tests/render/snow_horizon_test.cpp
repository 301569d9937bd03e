// Snow's ground meets the sky with no edge (issue 30), measured where the viewer sees it: in the
// rendered PNG and in the decoded clips at both qualities. The old ground ended 49 m out, where
// the emitters' field did, in a step between two rows' medians of 19 luma levels in the PNG, 16
// in the final clip and 21 at draft.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "media/image.h"
#include "support/read_png.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"
#include "support/video_probe.h"

namespace flurry::render {
namespace {

using flurry::test::Plane;

class SnowHorizon : public flurry::test::TempDirTest {
 protected:
  void renderSnow(const std::string& args) {
    const auto r = flurry::test::runFlurry("render " + std::string(FLURRY_SOURCE_DIR) +
                                           "/scenes/snow.toml -q " + args);
    ASSERT_EQ(r.status, 0) << r.output;
  }
};

// The largest step between the medians of two neighbouring rows of a luma plane. The median, not
// the mean: the falling flakes cover a few percent of a row and would add their own noise (a
// mean's row-to-row steps reach 1.5 levels in the empty sky), while the median follows the ground
// and the sky they fall over.
int largestRowStep(const Plane& y) {
  int largest = 0, previous = -1;
  std::vector<std::uint8_t> row(std::size_t(y.width));
  for (int r = 0; r < y.height; ++r) {
    std::copy_n(y.samples.begin() + std::ptrdiff_t(r) * y.width, y.width, row.begin());
    std::nth_element(row.begin(), row.begin() + y.width / 2, row.end());
    const int median = row[std::size_t(y.width / 2)];
    if (previous >= 0) largest = std::max(largest, std::abs(median - previous));
    previous = median;
  }
  return largest;
}

// The bound, in 8-bit levels between neighbouring rows: 2 a row at 720 rows, the full width of
// the frames' dither (triangular, +-1 level), so the pixels of two neighbouring rows always
// overlap in value and no line between them stands out of the grain; the sky's own gradient is
// 0.06 a row. Per height of the picture, not per row: a 360-row frame shown at the same size has
// rows twice as tall, so 4 there. The fog's curve steps at most 8/27 fog / (h f) of the contrast
// a row (render/view.h, Scenery::fog: 0.0086 at 720 rows for snow's 32 m, h = 1.6 m, f = 691
// px), under 1 level for the ~60-100 levels between the far carpet and the sky.
int boundAt(int height) {
  return int(std::lround(2.0 * 720 / height));
}

int largestStepInClip(const std::string& path, int height) {
  int largest = 0, frames = 0;
  const auto info = flurry::test::probeVideo(path, {}, [&](const Plane& y) {
    largest = std::max(largest, largestRowStep(y));
    ++frames;
  });
  EXPECT_TRUE(info.opened) << info.error;
  EXPECT_EQ(info.height, height);
  EXPECT_GE(frames, 6);
  return largest;
}

// Measured: 1 level in the final clip, 2 at draft, 1 in the PNG (the old ground: 19 in the PNG).
TEST_F(SnowHorizon, TheGroundMeetsTheSkyWithNoEdgeInTheDecodedClips) {
  const std::string finalClip = (dir_ / "final.mp4").string(),
                    draftClip = (dir_ / "draft.mp4").string();
  renderSnow("--duration 0.2 -o " + finalClip);
  renderSnow("--duration 0.2 --quality draft -o " + draftClip);
  const int atFinal = largestStepInClip(finalClip, 720);
  const int atDraft = largestStepInClip(draftClip, 360);
  EXPECT_LE(atFinal, boundAt(720));
  EXPECT_LE(atDraft, boundAt(360));
  std::printf("snow, largest row-to-row step of the row median: %d levels final, %d draft\n",
              atFinal, atDraft);
}

TEST_F(SnowHorizon, TheGroundMeetsTheSkyWithNoEdgeInThePng) {
  const std::string png = (dir_ / "frame.png").string();
  renderSnow("--at 0 -o " + png);
  media::Image image;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng(png, image, error)) << error;
  Plane luma{image.width, image.height, {}};  // BT.709's weights, as the encoder's matrix
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      luma.samples.push_back(
          std::uint8_t(std::lround(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2])));
    }
  const int largest = largestRowStep(luma);
  EXPECT_LE(largest, boundAt(image.height));
  std::printf("snow PNG, largest row-to-row step of the row median: %d levels\n", largest);
}

}  // namespace
}  // namespace flurry::render
