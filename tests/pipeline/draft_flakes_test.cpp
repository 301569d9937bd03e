// What the encoder makes of a rendered clip (issue 30): draft snow keeps the falling flakes of the
// final clip, counted in the decoded MP4s, not in the frames, as the encoder is where most of
// them were lost; and the YUV dither leaves the bytes independent of the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "support/run_flurry.h"
#include "support/temp_dir.h"
#include "support/video_probe.h"

namespace flurry::pipeline {
namespace {

namespace fs = std::filesystem;
using flurry::test::Plane;

class DraftFlakes : public flurry::test::TempDirTest {};

// 2x2 means, rounded: the final clip's luma at the draft size, as the encoder's area average
// makes it from the full-size frame.
Plane halved(const Plane& y) {
  Plane out{y.width / 2, y.height / 2, {}};
  for (int row = 0; row < out.height; ++row)
    for (int x = 0; x < out.width; ++x)
      out.samples.push_back(
          std::uint8_t((y.at(2 * x, 2 * row) + y.at(2 * x + 1, 2 * row) + y.at(2 * x, 2 * row + 1) +
                        y.at(2 * x + 1, 2 * row + 1) + 2) /
                       4));
  return out;
}

// A visible flake: a blob of 8-connected pixels at least kContrast luma steps above its row's
// median, in the sky (the top half: snow's horizon lies at 0.55 of the height). 10 steps is a
// flake one sees on the dark sky at a glance, and more than the YUV dither's 4 (draft), so
// the dither never makes one.
constexpr int kContrast = 10;

int visibleFlakes(const Plane& y) {
  const int w = y.width, h = y.height / 2;
  std::vector<char> bright(std::size_t(w) * h);
  for (int row = 0; row < h; ++row) {
    std::vector<std::uint8_t> line(y.samples.begin() + row * w, y.samples.begin() + (row + 1) * w);
    std::nth_element(line.begin(), line.begin() + w / 2, line.end());
    for (int x = 0; x < w; ++x) bright[row * w + x] = y.at(x, row) >= line[w / 2] + kContrast;
  }
  int blobs = 0;
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (!bright[start]) continue;
    ++blobs;
    bright[start] = 0;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int at = stack.back(), x = at % w, row = at / w;
      stack.pop_back();
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = row + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h || !bright[ny * w + nx]) continue;
          bright[ny * w + nx] = 0;
          stack.push_back(ny * w + nx);
        }
    }
  }
  return blobs;
}

// Flakes per frame, summed over the clip; the final clip's halved first.
long flakesIn(const std::string& path, bool halve) {
  long total = 0;
  const auto info = flurry::test::probeVideo(
      path, {}, [&](const Plane& y) { total += visibleFlakes(halve ? halved(y) : y); });
  EXPECT_TRUE(info.opened) << info.error;
  EXPECT_EQ(info.width, halve ? 1280 : 640);
  return total;
}

// At least 90% of the final clip's visible flakes at draft. Measured on 1 s of snow (the whole
// clip takes 30 s at final on this machine, too long for the suite): 96% now (3,379 of 3,508 a
// frame); 49% when draft drew at 640x360 (which loses 16% before the encoder) and x264 kept its
// dead zone. 90% is the bar.
TEST_F(DraftFlakes, DraftSnowKeepsNineTenthsOfTheFinalClipsFlakes) {
  const std::string scene = std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml";
  const std::string finalClip = (dir_ / "final.mp4").string(),
                    draftClip = (dir_ / "draft.mp4").string();
  for (const auto& [quality, path] :
       {std::pair{"final", finalClip}, std::pair{"draft", draftClip}}) {
    const auto r = flurry::test::runFlurry("render " + scene + " -q --duration 1 --quality " +
                                           quality + " -o " + path);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const long atFinal = flakesIn(finalClip, true), atDraft = flakesIn(draftClip, false);
  ASSERT_GT(atFinal, 30 * 1000);  // snow's sky holds thousands of flakes a frame
  EXPECT_GE(double(atDraft), 0.9 * double(atFinal)) << atDraft << " of " << atFinal;
}

// The dither's pattern is made once from (plane, x, y), never from the order the work is done
// in: a clip's bytes are the same with one thread and with several, at both qualities.
TEST_F(DraftFlakes, ClipBytesAreTheSameWithAnyThreadCount) {
  const std::string scene = std::string(FLURRY_SOURCE_DIR) + "/scenes/demo_burst.toml";
  for (const char* quality : {"final", "draft"}) {
    std::string bytes[2];
    for (int k = 0; k < 2; ++k) {
      const std::string path = (dir_ / ("clip" + std::to_string(k) + ".mp4")).string();
      const auto r = flurry::test::runFlurry(
          "render " + scene + " -q --duration 0.5 --width 640 --height 360 --quality " + quality +
          " --threads " + (k ? "3" : "1") + " -o " + path);
      ASSERT_EQ(r.status, 0) << r.output;
      std::ifstream in(path, std::ios::binary);
      bytes[k].assign(std::istreambuf_iterator<char>(in), {});
    }
    EXPECT_FALSE(bytes[0].empty());
    EXPECT_TRUE(bytes[0] == bytes[1]) << quality << ": --threads 3 changed the clip's bytes";
  }
}

}  // namespace
}  // namespace flurry::pipeline
