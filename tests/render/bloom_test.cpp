// The bloom ([render.bloom], render/renderer_bloom.cpp): what light it adds, where, and when not.
#include <algorithm>
#include <cmath>

#include "gl_fixture.h"
#include "scene/scene_loader.h"
#include "small_scene.h"

namespace flurry::render {
namespace {

using test::point;
using test::renderList;

// 320 x 240 px, 1 world unit a pixel (orthographic), no MSAA: a point's pixels are exact.
View pixelView() {
  View v;
  v.width = 320;
  v.height = 240;
  v.msaa = false;
  v.camera.kind = Camera::Kind::Orthographic;
  v.camera.position = {0, 0, 5};
  v.camera.lookAt = {0, 0, 0};
  v.camera.rect = {0, 320, 0, 240};
  v.bloom.radius = 24;  // px at 720 rows: sigma 8 px here, 2 quarter-size texels
  v.bloom.threshold = 0.5f;
  return v;
}

// Per channel, the sum over pixels of max(c - threshold, 0) (c in 0-1), and of c.
struct Light {
  double bright[3] = {0, 0, 0}, total[3] = {0, 0, 0};
};

Light light(const media::Image& img, double threshold) {
  Light l;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k) {
        const double c = img.pixel(x, y)[k] / 255.0;
        l.bright[k] += std::max(0.0, c - threshold);
        l.total[k] += c;
      }
  return l;
}

// One point drawn on pixelView() without bloom and with it at `strength`.
struct OffAndOn {
  media::Image off, on;
};

OffAndOn drawBoth(const sim::PointVertex& p, float strength) {
  View v = pixelView();
  sim::DrawList list;
  list.points.push_back(p);
  OffAndOn r;
  r.off = renderList(list, v);
  v.bloom.strength = strength;
  r.on = renderList(list, v);
  return r;
}

// A lone 8 px point on black, red and green above the threshold, blue below: the light added
// is strength x the bright part of the frame drawn without bloom, channel by channel (the box,
// the blur and the upsampling each keep the sum; render/bloom.h), and none in blue.
TEST(Bloom, AddsStrengthTimesTheBrightPartOfALonePoint) {
  FLURRY_REQUIRE_GL();
  constexpr float kStrength = 0.75f;
  const auto [off, on] = drawBoth(point(160.3f, 120.2f, 0, 8, 204, 166, 100), kStrength);
  const double threshold = pixelView().bloom.threshold;
  const Light a = light(off, threshold), b = light(on, threshold);
  // The tolerance: the composite's dither leaves each pixel it reaches off by a rounding error
  // of variance 1/6 step^2 (uniform noise and the rounding, 1/12 each); the glow reaches a
  // square of 4 (2 ceil(3 sigma) + 3) px a side (the blur's taps, the box and the bilinear
  // tent), 4 x 15 = 60 px here, so the sum is off by sqrt(3600 / 6) = 24.5 steps at one
  // standard deviation. Four of them: 0.38 of a pixel's full light, 2.8% of red's added light.
  constexpr double kReachPx = 60, kDitherSigmas = 4;
  const double tolerance = kDitherSigmas * std::sqrt(kReachPx * kReachPx / 6) / 255;
  ASSERT_GT(a.bright[0], 5.0);  // the point is bright: ~27 px of a 0.3 excess (8 px, soft rim)
  for (int k = 0; k < 3; ++k) {
    const double added = b.total[k] - a.total[k];
    EXPECT_NEAR(added, kStrength * a.bright[k], tolerance)
        << "channel " << k << ": added " << added << ", bright part " << a.bright[k];
  }
  EXPECT_EQ(a.bright[2], 0.0);
  // The glow is round and centred: as much light left of the point's centre as right of it.
  double left = 0, right = 0;
  for (int y = 0; y < on.height; ++y)
    for (int x = 0; x < on.width; ++x) {
      const int d = on.pixel(x, y)[0] - off.pixel(x, y)[0];
      (x < 160 ? left : right) += d;
    }
  EXPECT_NEAR(left / 255, right / 255, 2 * tolerance);
}

// A point whose every channel is under the threshold gets no glow: the frame's bytes are those
// drawn without bloom. So is a frame with nothing bright in it at all.
TEST(Bloom, LeavesAPointBelowTheThresholdAsItWas) {
  FLURRY_REQUIRE_GL();
  const auto [off, on] = drawBoth(point(100.5f, 80.5f, 0, 8, 127, 120, 90), 2);  // 127/255 < 0.5
  EXPECT_EQ(on.rgba, off.rgba);
}

// Light the blur carries past the frame's edge is lost, never folded back: a bright point on
// the edge adds less than strength x its bright part.
TEST(Bloom, LosesTheLightThatTheBlurCarriesOffTheFrame) {
  FLURRY_REQUIRE_GL();
  const auto [off, on] = drawBoth(point(1.5f, 120.5f, 0, 8, 255, 255, 255), 1);
  const double threshold = pixelView().bloom.threshold;
  const Light a = light(off, threshold), b = light(on, threshold);
  const double added = b.total[0] - a.total[0];
  EXPECT_GT(added, 0.0);
  EXPECT_LT(added, 0.8 * a.bright[0]);  // about half of the glow falls left of the frame
}

// [render.bloom]: on with its table (strength 1 unless given), off with show = false, and a
// radius of 0 refused at its place in the file.
TEST(Bloom, SceneKeysTurnItOnAndOff) {
  const std::string scene = "dimension = 2\n[[particle]]\nposition = [0, 0]\n";
  const std::string base = scene + "[render.bloom]\n";
  auto on = scene::loadSceneString(base + "radius = 12\nthreshold = 0.6\n", "a.toml");
  ASSERT_TRUE(on) << on.error().text();
  EXPECT_EQ(on->view.bloom.strength, 1.0f);
  EXPECT_EQ(on->view.bloom.radius, 12.0f);
  EXPECT_EQ(on->view.bloom.threshold, 0.6f);
  auto off = scene::loadSceneString(base + "show = false\nstrength = 3\n", "b.toml");
  ASSERT_TRUE(off) << off.error().text();
  EXPECT_FALSE(off->view.bloom.on());
  auto none = scene::loadSceneString(scene, "c.toml");
  ASSERT_TRUE(none) << none.error().text();
  EXPECT_FALSE(none->view.bloom.on());
  auto bad = scene::loadSceneString(base + "radius = 0\n", "d.toml");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().text().find("d.toml:5:"), std::string::npos) << bad.error().text();
}

}  // namespace
}  // namespace flurry::render
