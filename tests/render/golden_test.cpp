// Golden images, one per drawing style (tests/render/scenes/*.toml at t = 0.5 s) and frames of
// the demo scenes, all at 160 x 120.
// Regenerate after an intended change with:
//   FLURRY_UPDATE_GOLDENS=1 ./flurry test -L pixels
// On failure the actual image and a heat map of the difference go to out/test-failures/.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "gl_fixture.h"
#include "media/compare.h"
#include "render/renderer.h"
#include "render/text.h"
#include "scene/scene_loader.h"
#include "sim/draw.h"
#include "sim/simulation.h"
#include "support/read_png.h"
#include "support/rendered_plan.h"

namespace flurry::render {
namespace {

namespace fs = std::filesystem;

// Thresholds: on the same Mesa build llvmpipe is exact and renders are identical (0 error).
// Another Mesa version may move a sprite's anti-aliased rim by a few 8-bit steps, so a single
// pixel may differ by up to 0.1 (~26 steps) while the mean over the frame stays below 0.002
// (what ~10% of the sprite-edge pixels changing by a few steps gives). A real regression
// (a missing primitive, a wrong colour or blend, a moved camera) breaks both by far.
constexpr double kMaxPixelError = 0.1;
constexpr double kMaxMeanError = 0.002;

// A golden: a scene file (under the source tree), the time of the frame, and its name.
struct GoldenCase {
  const char* name;
  const char* scene;
  double time;
};

void PrintTo(const GoldenCase& g, std::ostream* os) {
  *os << g.name;
}

// Renders the frame at `time` at 160 x 120 (the demo scenes' own size is 1280 x 720).
media::Image renderScene(const GoldenCase& g) {
  // As `flurry render --width 160 --height 120` frames it (a scene without a camera: on its
  // whole clip).
  pipeline::RenderPlan plan =
      flurry::test::renderedPlan(std::string(FLURRY_SOURCE_DIR) + "/" + g.scene, 160, 120);
  scene::Scene* loaded = &plan.scene;
  loaded->view = plan.view;
  auto sim = sim::Simulation::create(loaded->model);
  while (sim->time() + 1e-9 < g.time) sim->step();
  sim::DrawList list;
  sim::appendToDrawList(*sim, list);
  media::Image image = test::renderList(list, loaded->view, g.time);
  if (!loaded->view.overlays.empty()) {  // literal text: the goldens' scenes use no placeholders
    auto font = Font::load(kDefaultFontPath, kDefaultFontHash);
    EXPECT_TRUE(font) << font.error().message;
    if (!font) return {};
    for (const Overlay& o : loaded->view.overlays) drawText(image, **font, o.text, o);
  }
  return image;
}

class Golden : public testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesTheCommittedImage) {
  FLURRY_REQUIRE_GL();
  const std::string name = GetParam().name;
  const fs::path golden = fs::path(FLURRY_SOURCE_DIR) / "tests/render/golden" / (name + ".png");
  media::Image actual = renderScene(GetParam());
  ASSERT_GT(actual.width, 0);
  std::string error;
  if (std::getenv("FLURRY_UPDATE_GOLDENS")) {
    const Status written = media::writePng(actual, golden.string());
    ASSERT_TRUE(written) << written.error().message;
    std::printf("updated %s\n", golden.c_str());
    return;
  }
  media::Image expected;
  ASSERT_TRUE(flurry::test::readPng(golden.string(), expected, error))
      << error << " (regenerate with FLURRY_UPDATE_GOLDENS=1 ./flurry test -L pixels)";
  ASSERT_EQ(actual.width, expected.width);
  ASSERT_EQ(actual.height, expected.height);
  media::CompareResult r = media::compareImages(actual, expected, media::CompareThresholds{});
  const bool ok = r.maxError <= kMaxPixelError && r.meanError <= kMaxMeanError;
  if (!ok) {
    const fs::path dir = fs::path(FLURRY_SOURCE_DIR) / "out/test-failures";
    fs::create_directories(dir);
    (void)media::writePng(actual, (dir / (name + ".actual.png")).string());
    (void)media::writePng(media::errorHeatMap(actual, expected),
                          (dir / (name + ".diff.png")).string());
  }
  EXPECT_TRUE(ok) << name << ": max error " << r.maxError << " at (" << r.maxX << ", " << r.maxY
                  << "), mean " << r.meanError << "; actual and diff written to out/test-failures/";
}

// The three drawing styles, then a frame of every demo scene in scenes/ (snow 1 s into its
// clip, after the 30 s prewarm: ~2.9e5 flakes, 930 steps).
INSTANTIATE_TEST_SUITE_P(
    Styles, Golden,
    testing::Values(GoldenCase{"points", "tests/render/scenes/points.toml", 0.5},
                    GoldenCase{"lines", "tests/render/scenes/lines.toml", 0.5},
                    GoldenCase{"additive", "tests/render/scenes/additive.toml", 0.5},
                    GoldenCase{"text", "tests/render/scenes/text.toml", 0.5},
                    GoldenCase{"trail", "tests/render/scenes/trail.toml", 0.8},
                    GoldenCase{"fireworks", "scenes/fireworks.toml", 3.5},
                    GoldenCase{"cloth", "scenes/cloth.toml", 1.0},
                    GoldenCase{"pendulum_chain", "scenes/pendulum_chain.toml", 1.0},
                    GoldenCase{"snow", "scenes/snow.toml", 31.0},
                    GoldenCase{"cloth_drape", "scenes/cloth_drape.toml", 1.5},
                    GoldenCase{"cloth_small", "scenes/cloth_small.toml", 1.0},
                    GoldenCase{"demo_burst", "scenes/demo_burst.toml", 1.5},
                    GoldenCase{"oscillator", "scenes/oscillator.toml", 3.0},
                    GoldenCase{"seed_projectile", "scenes/seed_projectile.toml", 0.5},
                    GoldenCase{"seed_spring_pair", "scenes/seed_spring_pair.toml", 1.0}),
    [](const auto& info) { return std::string(info.param.name); });

// scenes/snow.toml and the draw list of its clip's first frame (after the prewarm).
scene::LoadResult snowFirstFrame(sim::DrawList& list) {
  scene::LoadResult loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  if (!loaded) return loaded;
  const sim::Model& model = loaded->model;
  auto sim = sim::Simulation::create(model);
  while (sim->stepCount() < sim::stepAtOrBefore(model.prewarm, model.dt)) sim->step();
  sim::appendToDrawList(*sim, list);
  return loaded;
}

// The snow scene's promise: at least 1e5 flakes on screen in the first frame of the clip, i.e.
// alive and drawn, with their centre inside the camera's view volume at 1280 x 720.
TEST(SnowScene, AtLeast1e5FlakesOnScreen) {
  sim::DrawList list;
  scene::LoadResult loaded = snowFirstFrame(list);
  ASSERT_TRUE(loaded) << loaded.error().text();
  const sim::Model& model = loaded->model;
  const CameraMatrices cam =
      cameraMatrices(loaded->view.camera, loaded->view.width, loaded->view.height, model.prewarm);
  std::size_t onScreen = 0;
  for (const sim::PointVertex& p : list.points) {  // live and settled alike
    const Eigen::Vector4f c = cam.viewProjection * Eigen::Vector4f(p.x, p.y, p.z, 1);
    if (c.w() > 0 && std::abs(c.x()) <= c.w() && std::abs(c.y()) <= c.w() && p.a > 0) ++onScreen;
  }
  const std::size_t drawn = list.points.size();
  EXPECT_GE(onScreen, 100000u) << "of " << drawn << " drawn";
  std::printf("snow: %zu of %zu flakes on screen\n", onScreen, drawn);
}

// The first frame's settled flakes, counted by view depth (from `nearest` m in bands of `band`
// m) and by their place across the image (`columns`), as flakes per m² of ground: a cell's
// ground is its depths times the width its columns see there, which grows with depth.
struct Carpet {
  std::vector<std::vector<double>> density;  // [band][column]
};
Carpet settledCarpet(const scene::LoadResult& loaded, const sim::DrawList& list, double nearest,
                     double band, int bands, int columns) {
  const View& view = loaded->view;
  const CameraMatrices cam =
      cameraMatrices(view.camera, view.width, view.height, loaded->model.prewarm);
  Carpet carpet{std::vector<std::vector<double>>(std::size_t(bands),
                                                 std::vector<double>(std::size_t(columns)))};
  for (const sim::SettledPoint& s : list.settled) {
    const sim::PointVertex& p = list.points[s.point];
    const Eigen::Vector4f c = cam.viewProjection * Eigen::Vector4f(p.x, p.y, p.z, 1);
    const double across = c.x() / c.w(), depth = c.w();  // w: the depth along the view
    const int b = int(std::floor((depth - nearest) / band));
    if (p.a == 0 || depth <= 0 || std::abs(across) >= 1 || b < 0 || b >= bands) continue;
    carpet.density[std::size_t(b)][std::size_t((across + 1) / 2 * columns)] += 1;
  }
  const double halfWidth = std::tan(0.5 * view.camera.fovDegrees * M_PI / 180) * view.width /
                           view.height;  // per metre of depth
  for (int b = 0; b < bands; ++b) {
    const double d0 = nearest + b * band, d1 = d0 + band;
    for (double& n : carpet.density[std::size_t(b)])
      n /= (d1 * d1 - d0 * d0) / 2 * (2 * halfWidth / columns);
  }
  return carpet;
}

// The view depth of the ground that the image's bottom row sees (at its centre: for a camera
// without roll the row sees a line across the view at one depth).
double bottomRowDepth(const View& view) {
  const Camera& c = view.camera;
  const Eigen::Vector3f forward = (c.lookAt - c.position).normalized();
  const Eigen::Vector3f up = (c.up - c.up.dot(forward) * forward).normalized();
  const float halfFov = 0.5f * c.fovDegrees * float(M_PI) / 180;
  const Eigen::Vector3f ray = forward - std::tan(halfFov) * up;  // forward component 1
  return c.position.y() / -ray.y();                              // to the ground y = 0
}

// Issue 30: the field of the front emitter showed as a brighter trapezoid (8.8 flakes per m² and
// s there, half and a quarter of that in the rings around it). Now the emitters lay one density
// over the whole ground in view: the first frame's carpet, in 4 m bands from the bottom row's
// ground to 31 m deep (the fog's 32 m hides the rest) by 8 columns, holds every cell within
// kSpread of the mean density. A cell holds at least ~730 flakes, so its Poisson noise is under
// 3.7%; 20% is 5.4 of those. Measured: 0.88 to 1.06 of the mean; the old layout's cells ranged
// from 0.37 to 1.46.
TEST(SnowScene, TheSettledCarpetIsEvenAcrossTheView) {
  constexpr int kBands = 7, kColumns = 8;
  constexpr double kBand = 4, kSpread = 0.20;
  sim::DrawList list;
  scene::LoadResult loaded = snowFirstFrame(list);
  ASSERT_TRUE(loaded) << loaded.error().text();
  const Carpet carpet =
      settledCarpet(loaded, list, bottomRowDepth(loaded->view), kBand, kBands, kColumns);
  double mean = 0, lo = 1e30, hi = 0;
  for (const auto& band : carpet.density)
    for (double d : band)
      mean += d / (kBands * kColumns), lo = std::min(lo, d), hi = std::max(hi, d);
  for (int b = 0; b < kBands; ++b)
    for (int col = 0; col < kColumns; ++col)
      EXPECT_NEAR(carpet.density[b][col], mean, kSpread * mean)
          << "band " << b << ", column " << col;
  EXPECT_GT(mean, 80.0);  // flakes per m²: a covered field
  std::printf("snow carpet: %.0f flakes per m^2 on average, cells from %.3f to %.3f of it\n", mean,
              lo / mean, hi / mean);
}

// Issue 30: the carpet stopped ~4 m before the camera, leaving the bottom rows bare. Now the
// ground the last ~45 rows see (0.5 m of depth beyond the bottom row's, at 1280x720) is as densely
// covered as the rest: in each quarter of the width at least kLeast of the carpet's mean (each
// quarter holds ~120 flakes there, noise 9%, so 0.7 is 3.3 of those). Measured: 0.90 to 1.04;
// the old carpet gave 0.21 to 0.43.
TEST(SnowScene, TheCarpetReachesTheBottomOfTheFrame) {
  constexpr double kLeast = 0.7;
  sim::DrawList list;
  scene::LoadResult loaded = snowFirstFrame(list);
  ASSERT_TRUE(loaded) << loaded.error().text();
  const double bottom = bottomRowDepth(loaded->view);
  const Carpet strip = settledCarpet(loaded, list, bottom, 0.5, 1, 4);
  const Carpet field = settledCarpet(loaded, list, bottom + 0.5, 28, 1, 1);
  const double mean = field.density[0][0];
  for (int col = 0; col < 4; ++col)
    EXPECT_GE(strip.density[0][col], kLeast * mean) << "quarter " << col;
  std::printf("snow carpet at the bottom rows (%.2f m deep): %.2f %.2f %.2f %.2f of the mean\n",
              bottom, strip.density[0][0] / mean, strip.density[0][1] / mean,
              strip.density[0][2] / mean, strip.density[0][3] / mean);
}

// The tile order of drawPoints (visibleInTileOrder) only changes which of two overlapping flakes
// from different screen tiles is blended first: the snow's first frame stays within 1e-3 mean
// error of drawing the flakes as given.
TEST(SnowScene, TileOrderLooksTheSame) {
  FLURRY_REQUIRE_GL();
  sim::DrawList list;
  scene::LoadResult loaded = snowFirstFrame(list);
  ASSERT_TRUE(loaded) << loaded.error().text();
  const sim::Model& model = loaded->model;
  View v = loaded->view;
  v.width = 640;
  v.height = 360;
  auto created = Renderer::create(*test::sharedContext(), v.width, v.height, v.msaa);
  ASSERT_TRUE(created) << created.error().text();
  std::unique_ptr<Renderer> renderer = std::move(*created);
  media::Image ordered, given;
  renderer->render(list, v, model.prewarm, ordered);
  renderer->setPointOrdering(false);
  renderer->render(list, v, model.prewarm, given);
  const media::CompareResult r = media::compareImages(ordered, given, media::CompareThresholds{});
  std::printf("snow, tile order against as given: mean error %.2e, max %.3f\n", r.meanError,
              r.maxError);
  EXPECT_LT(r.meanError, 1e-3);
}

}  // namespace
}  // namespace flurry::render
