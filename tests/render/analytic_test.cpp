// Analytic pixel checks: where a point or line must land, and what blending must give.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "gl_fixture.h"
#include "small_scene.h"

namespace flurry::render {
namespace {

using test::renderList;

using test::point;
using test::smallView;

// Where the camera maps a world point, in image pixels from the top-left (pixel centres at .5).
Eigen::Vector2d project(const View& v, const Eigen::Vector3f& p) {
  CameraMatrices m = cameraMatrices(v.camera, v.width, v.height, 0);
  Eigen::Vector4f clip = m.viewProjection * Eigen::Vector4f(p.x(), p.y(), p.z(), 1);
  return {(clip.x() / clip.w() + 1) * 0.5 * v.width, (1 - clip.y() / clip.w()) * 0.5 * v.height};
}

// Intensity-weighted centroid of the red channel, in pixel coordinates (centres at .5).
Eigen::Vector2d centroid(const media::Image& img) {
  double sx = 0, sy = 0, s = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double w = img.pixel(x, y)[0];
      sx += w * (x + 0.5);
      sy += w * (y + 0.5);
      s += w;
    }
  return s > 0 ? Eigen::Vector2d(sx / s, sy / s) : Eigen::Vector2d(-1, -1);
}

// A 5-pixel sprite is symmetric about its centre, so its centroid is the projected point; a
// quarter pixel allows for the sprite's pixel-grid snapping.
constexpr double kCentroidTolerancePx = 0.25;

TEST(Pixels, PointLandsOnItsProjectionPerspective) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Perspective);
  const Eigen::Vector3f p(0.8f, -0.4f, 1.0f);
  // 5 px wide at this depth: size = 5 px * depth / pixelsPerUnit.
  const float depth = 5 - p.z();
  const float size = 5 * depth / cameraMatrices(v.camera, v.width, v.height, 0).pixelsPerUnit;
  sim::DrawList list;
  list.points.push_back(point(p.x(), p.y(), p.z(), size));
  media::Image img = renderList(list, v);
  Eigen::Vector2d expected = project(v, p);
  EXPECT_GT(img.pixel(int(expected.x()), int(expected.y()))[0], 250);  // the centre is lit
  EXPECT_LT((centroid(img) - expected).norm(), kCentroidTolerancePx)
      << "centroid " << centroid(img).transpose() << " expected " << expected.transpose();
}

TEST(Pixels, PointLandsOnItsProjectionOrthographic) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Orthographic);
  // rect 4 x 3 m on 64 x 48 px: 16 px/m. Pixel centre (40.5, 12.5) is world (0.53125, 0.71875).
  const Eigen::Vector3f p(0.53125f, 0.71875f, 0);
  sim::DrawList list;
  list.points.push_back(point(p.x(), p.y(), p.z(), 5.0f / 16));
  media::Image img = renderList(list, v);
  EXPECT_NEAR(project(v, p).x(), 40.5, 1e-4);
  EXPECT_NEAR(project(v, p).y(), 12.5, 1e-4);
  EXPECT_GT(img.pixel(40, 12)[0], 250);
  EXPECT_EQ(img.pixel(36, 12)[0], 0);  // 4 px away: outside a 5 px sprite
  EXPECT_LT((centroid(img) - Eigen::Vector2d(40.5, 12.5)).norm(), kCentroidTolerancePx);
}

// With multisampling every point is a sprite, and the renderer undoes where this GL puts them
// (llvmpipe: about half a pixel up and left; Renderer::measureSpriteShift): points of 3 to 9 px
// at sub-pixel centres, perspective and orthographic, land within 0.15 px of their projection,
// as without multisampling. (Without the measured shift: 0.6-0.7 px off.)
TEST(Pixels, MultisampledPointsLandOnTheirProjection) {
  FLURRY_REQUIRE_GL();
  for (const auto kind : {Camera::Kind::Perspective, Camera::Kind::Orthographic}) {
    View v = smallView(kind);
    v.msaa = true;
    for (const float px : {3.0f, 5.0f, 9.0f}) {
      const Eigen::Vector3f p(0.37f * px / 9, -0.21f, 0.5f);
      const float w = kind == Camera::Kind::Perspective ? 5 - p.z() : 1.0f;
      const float size = px * w / cameraMatrices(v.camera, v.width, v.height, 0).pixelsPerUnit;
      sim::DrawList list;
      list.points.push_back(point(p.x(), p.y(), p.z(), size));
      const media::Image img = renderList(list, v);
      const Eigen::Vector2d expected = project(v, p);
      EXPECT_LT((centroid(img) - expected).norm(), 0.15)
          << px << " px: centroid " << centroid(img).transpose() << " expected "
          << expected.transpose();
    }
  }
}

// The orthographic rectangle is in world coordinates wherever the camera stands.
TEST(Pixels, OrthographicRectIsInWorldCoordinates) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Orthographic);
  v.camera.position = {5, 3, 10};
  v.camera.lookAt = {5, 3, 0};
  v.camera.rect = {1, 5, 1.5, 4.5};  // 4 x 3 m, 16 px/m: world (3, 3) is pixel (32, 24)
  sim::DrawList list;
  list.points.push_back(point(3.03125f, 2.96875f, 0, 5.0f / 16));  // centre of pixel (32, 24)
  media::Image img = renderList(list, v);
  EXPECT_GT(img.pixel(32, 24)[0], 250);
  EXPECT_LT((centroid(img) - Eigen::Vector2d(32.5, 24.5)).norm(), kCentroidTolerancePx);
}

TEST(Pixels, HorizontalLineCoversItsRow) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Orthographic);
  v.lineWidth = 1.5f;  // covers pixel centres within 0.75 px: exactly one row
  // Row 20's centre (y = 20.5 px from the top) is world y = 1.5 - 20.5 / 16.
  const float y = 1.5f - 20.5f / 16;
  sim::DrawList list;
  list.lines.push_back({-3, y, 0, 255, 255, 255, 255});
  list.lines.push_back({3, y, 0, 255, 255, 255, 255});
  media::Image img = renderList(list, v);
  for (int x = 0; x < v.width; ++x) {
    EXPECT_EQ(img.pixel(x, 20)[0], 255) << "x " << x;
    EXPECT_EQ(img.pixel(x, 18)[0], 0) << "x " << x;
    EXPECT_EQ(img.pixel(x, 22)[0], 0) << "x " << x;
  }
}

TEST(Pixels, HalfAlphaWhitePointOverBlackIsHalfGrey) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Orthographic);
  sim::DrawList list;
  list.points.push_back(point(0, 0, 0, 1.0f, 255, 255, 255, 128));  // 16 px; alpha 128/255
  media::Image img = renderList(list, v);
  const double expected = 255.0 * 128 / 255;  // a * 1 + (1 - a) * 0
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.pixel(32, 24)[c], expected, 1.0) << "channel " << c;
  EXPECT_EQ(img.pixel(32, 24)[3], 255);  // frames stay opaque
}

// Ground fog (Scenery::fog): a point lying on a plane at distance d from the eye keeps
// (1 - d / fog)^2 of its alpha, one in the air all of it. Orthographic, so the eye is the
// camera's position, 5 m from the plane z = 0; plane (no grid) and background black, so the
// plane adds nothing. A 16 px white disc's centre at (-1, 0, 0), 5.10 m from the eye: 255 (1 -
// 5.10/8)^2 = 33.5 on the plane; 255 in the air at z = 1; 1.5 levels allow the scenery's dither
// (+-1) and the 8-bit rounding.
TEST(Pixels, GroundFogFadesPointsOnThePlaneOnly) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Orthographic);
  v.scenery.planes.push_back({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, 1)});
  v.scenery.planeColor = Eigen::Vector3f::Zero();
  v.scenery.gridSpacing = 0;
  v.scenery.fog = 8;
  sim::DrawList list;
  list.points.push_back(point(-1, 0, 0, 1.0f));  // on the plane
  list.points.push_back(point(1, 0, 1, 1.0f));   // 1 m above it
  media::Image img = renderList(list, v);
  const Eigen::Vector2d on = project(v, {-1, 0, 0}), air = project(v, {1, 0, 1});
  EXPECT_NEAR(img.pixel(int(on.x()), int(on.y()))[0], 255 * std::pow(1 - std::sqrt(26.0) / 8, 2),
              1.5);
  EXPECT_NEAR(img.pixel(int(air.x()), int(air.y()))[0], 255, 1.5);
}

TEST(Pixels, AdditiveSparksAdd) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Orthographic);
  v.backgroundTop = v.backgroundBottom = {0.1f, 0.1f, 0.1f};
  sim::DrawList list;
  list.points.push_back(point(0, 0, 0, 1.0f, 100, 60, 20, 255));
  list.points.push_back(point(0, 0, 0, 1.0f, 100, 60, 20, 255));
  v.blend = Blend::Additive;
  media::Image added = renderList(list, v);
  v.blend = Blend::Alpha;
  media::Image blended = renderList(list, v);
  const double bg = std::round(0.1 * 255);
  const int rgb[3] = {100, 60, 20};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(added.pixel(32, 24)[c], bg + 2 * rgb[c], 1.0) << "channel " << c;
    EXPECT_NEAR(blended.pixel(32, 24)[c], rgb[c], 1.0) << "channel " << c;  // opaque: on top
  }
}

// Every sprite is the disc points.frag describes, whatever its size and its place in its pixel:
// a white point over black is 255 * a(d) at each pixel centre d px from the point's centre,
// a(d) = 1 - smoothstep(max(0, R - 1.5), R, d) for radius R (px / 2; a point under 1 px keeps
// R = 0.5 and fades by its area). GL draws a square of whole pixels that points.vert sizes to
// just hold the disc, so a pixel the square left out would show here as a lit pixel missing.
// (With MSAA every point is a sprite, sprites.frag: MultisampledPointsLandOnTheirProjection.)
TEST(Pixels, SpritesAreTheirDiscAtEverySizeAndSubpixelOffset) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Orthographic);
  v.width = 320;
  v.height = 240;
  v.camera.rect = {-10, 10, -7.5, 7.5};  // 16 px/m; cells of 16 x 16 px, one point each
  const float sizes[] = {0.6f, 1.0f, 1.3f, 1.5f, 2.0f, 2.5f, 3.2f, 4.0f, 5.5f, 7.0f};
  sim::DrawList list;
  std::vector<Eigen::Vector3d> expected;  // centre x, y in image pixels, diameter px
  for (int cy = 0; cy < 15; ++cy)
    for (int cx = 0; cx < 20; ++cx) {
      const int k = cy * 20 + cx;
      // Offsets within the pixel from a low-discrepancy sequence: 300 places, every size at 30.
      const double fx = std::fmod(0.5 + 0.6180339887 * k, 1.0),
                   fy = std::fmod(0.7548776662 * k, 1.0);
      const double px = cx * 16 + 8 + fx, py = cy * 16 + 8 + fy;
      const float d = sizes[k % 10];
      list.points.push_back(point(float(-10 + px / 16), float(7.5 - py / 16), 0, d / 16));
      expected.push_back({px, py, d});
    }
  media::Image img = renderList(list, v);
  int lit = 0;
  for (const Eigen::Vector3d& e : expected) {
    // Discs under 3 px: the 3 px profile, dimmed by (px / 3)^2.
    const double radius = std::max(1.5, e.z() / 2), lo = std::max(0.0, radius - 1.5);
    const double dim = e.z() < 3 ? e.z() * e.z() / 9 : 1.0;
    const double energy = 0.075 * std::numbers::pi * e.z() * e.z();  // the tent's, up to 2 px
    for (int y = int(e.y()) - 6; y <= int(e.y()) + 6; ++y)
      for (int x = int(e.x()) - 6; x <= int(e.x()) + 6; ++x) {
        const double dx = x + 0.5 - e.x(), dy = y + 0.5 - e.y(), d = std::hypot(dx, dy);
        const double t = std::clamp((d - lo) / (radius - lo), 0.0, 1.0);
        const double a = e.z() <= kTentMaxPixels ? energy * std::max(0.0, 1 - std::abs(dx)) *
                                                       std::max(0.0, 1 - std::abs(dy))
                                                 : dim * (1 - t * t * (3 - 2 * t));
        const int want = int(std::lround(255 * a));
        lit += want > 0;
        ASSERT_NEAR(img.pixel(x, y)[0], want, 1)
            << "a " << e.z() << " px point at (" << e.x() << ", " << e.y() << "), pixel (" << x
            << ", " << y << "), " << d << " px away";
      }
  }
  EXPECT_GT(lit, 2000);  // the discs were there to check
}

// Small points do not twinkle: a point at most 2 px across puts the same light into the image
// wherever its centre falls in a pixel (the tent's weights sum to 1), 0.075 pi px^2 of it, the
// energy of its disc. (The disc itself, sampled at one to four pixel centres, gave a 1 px point
// anything from 0 at a pixel corner to 1 at a pixel centre.) With MSAA the tent is the 2 px
// square's sample coverage, counted in 4 samples a pixel: more, fainter pixels to round. Discs
// under 3 px have the 3 px profile dimmed by area (the same light; their own narrower cone
// varied by 13-18%): from 2 to 5 px the light varies by under 4%. Not so MSAA sprites over 2 px,
// whose squares' sample coverage cuts into the rim (5-30%; a pixel of margin would fix it and
// cost MSAA frames of 10^5 such points ~20%). 64 sub-pixel offsets a size.
TEST(Pixels, SmallPointsKeepTheirBrightnessAtAnySubpixelOffset) {
  FLURRY_REQUIRE_GL();
  for (const bool msaa : {false, true}) {
    View v = smallView(Camera::Kind::Orthographic);
    v.msaa = msaa;
    v.width = 256;
    v.height = 64;
    v.camera.rect = {-8, 8, -2, 2};  // 16 px/m; cells of 8 x 8 px, one point each
    for (const float size : {0.4f, 0.8f, 1.0f, 1.5f, 2.0f, 2.3f, 2.7f, 3.2f, 4.0f, 5.0f}) {
      sim::DrawList list;
      std::vector<Eigen::Vector2d> centres;
      for (int k = 0; k < 64; ++k) {
        const double px = (k % 32) * 8 + 4 + (k % 8) / 8.0, py = (k / 32) * 8 + 4 + (k / 8) / 8.0;
        list.points.push_back(point(float(-8 + px / 16), float(2 - py / 16), 0, size / 16));
        centres.push_back({px, py});
      }
      const media::Image img = renderList(list, v);
      const double want = 255 * 0.075 * std::numbers::pi * size * size;  // under 3 px
      double lo = 1e9, hi = 0, mean = 0;
      for (const Eigen::Vector2d& c : centres) {
        int sum = 0;
        for (int y = int(c.y()) - 3; y <= int(c.y()) + 3; ++y)
          for (int x = int(c.x()) - 3; x <= int(c.x()) + 3; ++x) sum += img.pixel(x, y)[0];
        lo = std::min(lo, double(sum));
        hi = std::max(hi, double(sum));
        mean += sum / 64.0;
        // Tents: four pixels, each rounded to 8 bits: within 2 of the energy (with MSAA up to
        // nine pixels, the square's edges inside them). Discs: 3% and the rounding of more.
        const double tolerance =
            size <= kTentMaxPixels ? (msaa ? 0.05 * want + 4 : 2.0) : 0.03 * want + 4;
        if (size < 3 && (!msaa || size <= kTentMaxPixels)) {
          EXPECT_NEAR(sum, want, tolerance) << "msaa " << msaa << ": a " << size << " px point at ("
                                            << c.x() << ", " << c.y() << ")";
        }
      }
      // (MSAA sprites over 2 px: the square's coverage still cuts into the rim, 5-30%.)
      if (!msaa || size <= kTentMaxPixels) {
        EXPECT_LE(hi - lo, 0.04 * mean + 4) << "msaa " << msaa << ", " << size << " px";
      }
      std::printf("msaa %d, %.1f px: light %.0f-%.0f (%.1f under 3 px)\n", int(msaa), size, lo, hi,
                  want);
    }
  }
}

TEST(Pixels, SameFrameTwiceIsByteIdentical) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Perspective);
  v.msaa = true;
  sim::DrawList list;
  for (int i = 0; i < 200; ++i)
    list.points.push_back(point(std::sin(i * 0.7f) * 2, std::cos(i * 1.3f), std::sin(i * 0.1f),
                                0.1f, 200, 180, 255, 160));
  EXPECT_EQ(renderList(list, v).rgba, renderList(list, v).rgba);
}

TEST(Pixels, SizesBeyondTheGlLimitAreRefused) {
  FLURRY_REQUIRE_GL();
  const int max = queryLimits(test::sharedContext()->gl()).maxImageSize;
  auto tooWide = Renderer::create(*test::sharedContext(), max + 1, 16, false);
  ASSERT_FALSE(tooWide);
  EXPECT_EQ(tooWide.error().kind, ErrorKind::BadInput);  // the user can choose another size
  EXPECT_NE(tooWide.error().message.find("outside what this GL can render"), std::string::npos)
      << tooWide.error().message;
  EXPECT_FALSE(Renderer::create(*test::sharedContext(), 0, 16, false));
}

}  // namespace
}  // namespace flurry::render

namespace flurry::render {
namespace {

// The settled layer is cached by what it holds, not by the caller's key: one renderer drawing
// two layers with the same key but different points draws each one's own, the same as a fresh
// renderer, and the layer's points lie under the live ones.
TEST(Pixels, SettledLayerFollowsItsPointsNotItsKey) {
  FLURRY_REQUIRE_GL();
  const View v = smallView(Camera::Kind::Orthographic);
  sim::DrawList a, b;
  SettledLayer la, lb;
  la.key = lb.key = 7;
  la.points = {point(-1, 0, 0, 0.3f, 255, 0, 0)};
  lb.points = {point(1, 0, 0, 0.3f, 0, 255, 0)};
  b.points = {point(1, 0, 0, 0.3f, 0, 0, 255)};  // on top of b's layer point
  auto created = Renderer::create(*test::sharedContext(), v.width, v.height, v.msaa);
  ASSERT_TRUE(created) << created.error().text();
  std::unique_ptr<Renderer> renderer = std::move(*created);
  media::Image first, second;
  renderer->render(a, la, v, 0, first);
  renderer->render(b, lb, v, 0, second);
  EXPECT_EQ(first.rgba, renderList(a, la, v).rgba);
  EXPECT_EQ(second.rgba, renderList(b, lb, v).rgba);
  const Eigen::Vector2d centre = project(v, {1, 0, 0});
  const std::uint8_t* p = second.pixel(int(centre.x()), int(centre.y()));
  EXPECT_EQ(p[2], 255);  // the live point covers the settled one
  EXPECT_EQ(p[1], 0);
  const Eigen::Vector2d old = project(v, {-1, 0, 0});
  EXPECT_EQ(second.pixel(int(old.x()), int(old.y()))[0], 0);  // a's layer is gone
}

// A settled point fading through its epoch (SettledLayer::endAlpha) is drawn as the mix of
// the layer at the epoch's two ends: for a lone point over the background that is the point at
// the mixed alpha, within 8-bit rounding (each layer and the blend round once: 2/255), with or
// without MSAA; at mix 0 it is the start layer exactly. Points that do not fade, and live points
// drawn over the layer, are as without the mix.
TEST(Pixels, FadingSettledPointsMixTheLayerAtBothEnds) {
  FLURRY_REQUIRE_GL();
  for (const bool msaa : {false, true}) {
    View v = smallView(Camera::Kind::Orthographic);
    v.msaa = msaa;
    v.backgroundTop = {0.1f, 0.2f, 0.4f};
    v.backgroundBottom = {0.3f, 0.1f, 0.2f};
    sim::DrawList live;
    live.points = {point(0.2f, -0.6f, 0, 0.3f, 0, 0, 255)};
    SettledLayer mixed;
    mixed.key = 3;
    mixed.points = {point(-1, 0, 0, 0.5f, 255, 240, 200, 230),
                    point(1, 0.5f, 0, 0.4f, 200, 255, 255, 180)};
    mixed.endAlpha = {30, 180};  // the first fades, the second keeps its alpha
    for (const float mix : {0.0f, 0.25f, 0.7f}) {
      mixed.mix = mix;
      SettledLayer expected = mixed;  // the first point at the mixed alpha, drawn one by one
      expected.endAlpha.clear();
      expected.points[0].a = std::uint8_t(std::lround(230 + mix * (30 - 230)));
      auto created = Renderer::create(*test::sharedContext(), v.width, v.height, v.msaa);
      ASSERT_TRUE(created) << created.error().text();
      std::unique_ptr<Renderer> renderer = std::move(*created);
      media::Image got;
      renderer->render(live, mixed, v, 0, got);
      const media::Image want = renderList(live, expected, v);
      int worst = 0;
      for (std::size_t i = 0; i < got.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(got.rgba[i]) - int(want.rgba[i])));
      if (mix == 0) {
        EXPECT_EQ(got.rgba, want.rgba) << "msaa " << msaa;
      } else {
        EXPECT_LE(worst, 2) << "msaa " << msaa << " mix " << mix;
      }
      // The mix shows: the fading point is dimmer than at its start alpha.
      SettledLayer start = mixed;
      start.endAlpha.clear();
      const media::Image atStart = renderList(live, start, v);
      const Eigen::Vector2d c = project(v, {-1, 0, 0});
      if (mix > 0.5f) {
        EXPECT_LT(got.pixel(int(c.x()), int(c.y()))[0] + 20,
                  atStart.pixel(int(c.x()), int(c.y()))[0]);
      }
    }
  }
}

// With an orbiting camera, which moves every frame, the layer cannot be reused, so it is drawn
// once a frame with each fading settled point at that frame's alpha: the same bytes as a list
// holding that alpha, whatever was drawn before. Without the orbit, the two-ended layer and its
// mix return.
TEST(Pixels, FadingSettledPointsUnderAMovingCameraAreDrawnAtTheFramesAlpha) {
  FLURRY_REQUIRE_GL();
  View v = smallView(Camera::Kind::Perspective);
  v.camera.orbitDegreesPerSecond = 40;
  const sim::DrawList none;
  SettledLayer mixed;
  mixed.key = 3;
  mixed.points = {point(-1, 0, 0, 0.5f, 255, 240, 200, 230),
                  point(1, 0.5f, 0, 0.4f, 200, 255, 255, 180)};
  mixed.endAlpha = {30, 180};
  mixed.mix = 0.4f;
  SettledLayer expected = mixed;
  expected.endAlpha.clear();
  expected.points[0].a = std::uint8_t(int(230 + 0.4f * (30 - 230) + 0.5f));
  auto created = Renderer::create(*test::sharedContext(), v.width, v.height, v.msaa);
  ASSERT_TRUE(created) << created.error().text();
  std::unique_ptr<Renderer> renderer = std::move(*created);
  for (const double t : {0.0, 0.25, 0.5}) {  // the camera turns 10 degrees a frame
    media::Image got;
    renderer->render(none, mixed, v, t, got);
    EXPECT_EQ(got.rgba, renderList(none, expected, v, t).rgba) << "t " << t;
  }
  View still = v;  // no orbit: the mixed layer, within rounding, and not the same bytes
  still.camera.orbitDegreesPerSecond = 0;
  media::Image got;
  renderer->render(none, mixed, still, 0, got);
  const media::Image want = renderList(none, expected, still, 0);
  int worst = 0;
  for (std::size_t i = 0; i < got.rgba.size(); ++i)
    worst = std::max(worst, std::abs(int(got.rgba[i]) - int(want.rgba[i])));
  EXPECT_LE(worst, 2);
  EXPECT_NE(got.rgba, want.rgba);  // the two-ended layer was used
}

// GL discards a point whose centre is outside the clip volume even where its sprite would reach
// into the image, so culling those changes no pixel, and neither does the tile order where
// sprites do not overlap: big sprites just past each edge, behind the camera and beyond the far
// plane around a grid of small ones, drawn with the ordering on and off.
TEST(Pixels, CullingAndTileOrderChangeNoPixel) {
  FLURRY_REQUIRE_GL();
  for (const auto kind : {Camera::Kind::Perspective, Camera::Kind::Orthographic}) {
    View v = smallView(kind);
    v.width = 200;  // 4 x 3 tiles, the last ones partial
    v.height = 150;
    const Eigen::Matrix4f m = cameraMatrices(v.camera, v.width, v.height, 0).viewProjection;
    sim::DrawList list;
    for (float x = -4.5f; x <= 4.5f; x += 0.2f)
      for (float y = -3.5f; y <= 3.5f; y += 0.2f) {
        const Eigen::Vector4f c = m * Eigen::Vector4f(x, y, 0, 1);
        const bool outside = std::max(std::abs(c.x()), std::abs(c.y())) > c.w();
        list.points.push_back(point(x, y, 0, outside ? 0.9f : 0.08f, std::uint8_t(40 * x + 128),
                                    std::uint8_t(40 * y + 128), 200, 160));
      }
    list.points.push_back(point(0, 0, 9, 2.0f));      // behind a perspective camera
    list.points.push_back(point(0, 0, -1e6f, 2.0f));  // beyond the far plane
    auto created = Renderer::create(*test::sharedContext(), v.width, v.height, v.msaa);
    ASSERT_TRUE(created) << created.error().text();
    std::unique_ptr<Renderer> renderer = std::move(*created);
    media::Image ordered, given;
    renderer->render(list, v, 0, ordered);
    renderer->setPointOrdering(false);
    renderer->render(list, v, 0, given);
    EXPECT_EQ(ordered.rgba, given.rgba);
    TileOrder scratch;
    std::vector<sim::PointVertex> inside;
    visibleInTileOrder(list.points, m, cameraMatrices(v.camera, v.width, v.height, 0).pixelsPerUnit,
                       v.width, v.height, true, scratch, inside);
    EXPECT_LT(inside.size(), list.points.size());  // some were culled, or the test shows nothing
    EXPECT_GT(inside.size(), 100u);
  }
}

}  // namespace
}  // namespace flurry::render
