// Camera maths and point ordering without GL: this executable links no GL library, so nothing
// here can create a context.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/point_order.h"
#include "small_scene.h"

namespace flurry::render {
namespace {

using test::point;
using test::smallView;

// A perspective camera on the axis maps the world origin to the image centre and a point at
// (0, 1, 0) seen from z = 5 with a 60 degree field of view to NDC y = focal / 5; the orthographic
// rectangle [-2, 2] x [-1.5, 1.5] fills a 4:3 image exactly.
TEST(Camera, ProjectsWhereTheFormulasSay) {
  const View v = smallView(Camera::Kind::Perspective);
  const CameraMatrices p = cameraMatrices(v.camera, v.width, v.height, 0);
  const float focal = 1 / std::tan(30 * std::numbers::pi_v<float> / 180);
  Eigen::Vector4f c = p.viewProjection * Eigen::Vector4f(0, 1, 0, 1);
  EXPECT_NEAR(c.x() / c.w(), 0, 1e-6);
  EXPECT_NEAR(c.y() / c.w(), focal / 5, 1e-6);
  EXPECT_NEAR(p.pixelsPerUnit, 0.5f * 48 * focal, 1e-4);
  const View o = smallView(Camera::Kind::Orthographic);
  const CameraMatrices q = cameraMatrices(o.camera, o.width, o.height, 0);
  c = q.viewProjection * Eigen::Vector4f(2, -1.5f, 0, 1);
  EXPECT_NEAR(c.x() / c.w(), 1, 1e-6);
  EXPECT_NEAR(c.y() / c.w(), -1, 1e-6);
  EXPECT_NEAR(q.pixelsPerUnit, 48 / 3.0f, 1e-5);
}

// An orbit of 90 degrees/s about +y takes the eye from (0, 0, 5) to (5, 0, 0) in one second;
// the camera's right axis is then -z, so the world point (0, 0, 1) lies 1 m left of centre at
// depth 5: NDC x = -focal / (aspect * 5).
TEST(Camera, OrbitTurnsTheEyeAboutLookAt) {
  Camera c;
  c.position = {0, 0, 5};
  c.lookAt = {0, 0, 0};
  c.fovDegrees = 60;
  c.orbitDegreesPerSecond = 90;
  const float aspect = 64.0f / 48.0f, focal = 1 / std::tan(30 * float(M_PI) / 180);
  auto ndc = [&](double t) {
    Eigen::Vector4f clip =
        cameraMatrices(c, 64, 48, t).viewProjection * Eigen::Vector4f(0, 0, 1, 1);
    return Eigen::Vector2f(clip.x() / clip.w(), clip.y() / clip.w());
  };
  EXPECT_NEAR(ndc(0).x(), 0, 1e-6);
  EXPECT_NEAR(ndc(1).x(), -focal / (aspect * 5), 1e-5);
  EXPECT_NEAR(ndc(1).y(), 0, 1e-6);
  EXPECT_NEAR(ndc(4).x(), ndc(0).x(), 1e-5);  // a full turn later the view is the same
}

// visibleInTileOrder keeps exactly the points whose centres are inside -w..w on x, y and z (not
// those past a side, behind the camera, beyond the far plane, or not numbers), the small ones
// (at most kTentMaxPixels across) first, each group ordered by its 64x64 screen tile and in the
// given order within a tile; without culling and tiling, every point, small ones first, each
// group in the given order.
TEST(Pixels, VisiblePointsComeInTileOrder) {
  View v = smallView(Camera::Kind::Perspective);
  v.width = 256;  // 4 x 3 tiles
  v.height = 192;
  const CameraMatrices cam = cameraMatrices(v.camera, v.width, v.height, 0);
  const float nan = std::nanf("");
  const float s = 1e-3f, big = 1.0f;  // far under and far over 2 px across
  const std::vector<sim::PointVertex> points = {
      point(0.3f, 0.2f, 0, s, 1),    point(100, 0, 0, s, 2),         point(-1.5f, -1, 1, big, 3),
      point(0, 0, 9, s, 4),          point(0, 0, -1e7f, s, 5),       point(nan, 0, 0, s, 6),
      point(0.31f, 0.2f, 0, big, 7), point(0, -50, 0, s, 8),         point(-1.5f, 1, 0, s, 9),
      point(0.3f, 0.21f, 0, s, 10),  point(0.32f, 0.2f, 0, big, 12), point(0, 0, 5, s, 11)};
  // 11: at the eye
  TileOrder scratch;
  std::vector<sim::PointVertex> out;
  const std::size_t small = visibleInTileOrder(points, cam.viewProjection, cam.pixelsPerUnit,
                                               v.width, v.height, true, scratch, out);
  std::vector<int> kept;
  int lastTile = -1;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto& p = out[k];
    kept.push_back(p.r);
    EXPECT_EQ(k < small, p.size == s) << "point " << int(p.r);
    if (k == small) lastTile = -1;  // the large ones start over
    const Eigen::Vector4f c = cam.viewProjection * Eigen::Vector4f(p.x, p.y, p.z, 1);
    const int tile = int((c.y() / c.w() + 1) * 0.5f * v.height) / kPointTile * 4 +
                     int((c.x() / c.w() + 1) * 0.5f * v.width) / kPointTile;
    EXPECT_GE(tile, lastTile) << "point " << int(p.r);
    lastTile = tile;
  }
  EXPECT_EQ(small, 3u);  // 1, 9, 10
  std::vector<int> sorted = kept;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<int>{1, 3, 7, 9, 10, 12}));  // the inside ones, each once
  // 1 and 10, and 7 and 12, share a tile: they keep their order.
  const auto at = [&](int id) { return std::find(kept.begin(), kept.end(), id) - kept.begin(); };
  EXPECT_LT(at(1), at(10));
  EXPECT_LT(at(7), at(12));
  // Without culling: all twelve, the small ones first, each group as given. Behind the eye (4),
  // at it (11) and not a number (6) count as large: GL clips them in either group.
  EXPECT_EQ(visibleInTileOrder(points, cam.viewProjection, cam.pixelsPerUnit, v.width, v.height,
                               false, scratch, out),
            6u);
  std::vector<int> given;
  for (const auto& p : out) given.push_back(p.r);
  EXPECT_EQ(given, (std::vector<int>{1, 2, 5, 8, 9, 10, 3, 4, 6, 7, 12, 11}));
}

}  // namespace
}  // namespace flurry::render
