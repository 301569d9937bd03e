// Golden images, one per drawing style (tests/render/scenes/*.toml at t = 0.5 s) and frames of
// the demo scenes, all at 160 x 120.
// Regenerate after an intended change with:
//   FLURRY_UPDATE_GOLDENS=1 ./flurry test -L pixels
// On failure the actual image and a heat map of the difference go to out/test-failures/.
#include <cmath>
#include <cstdlib>
#include <filesystem>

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

// The settled carpet thins out with distance and never ends in an edge inside the view. The
// first frame's settled flakes are binned by view depth (4 m bands from 5 to 45 m) and by their
// place across the image (8 columns); each cell holds them at least kMinRatio as densely per m²
// of ground as the cell in front of it and the one nearer the image's centre. The scene's rings
// step the density by half (0.5 where a cell straddles the step, flake noise ~3%); a field that
// ends inside the view (the old 18 x 17 m one ended 21 m away) leaves empty cells beside full.
TEST(SnowScene, TheSettledCarpetHasNoEdgeInTheView) {
  constexpr int kBands = 10, kColumns = 8;
  constexpr double kNear = 5, kBandDepth = 4, kMinRatio = 0.4;
  sim::DrawList list;
  scene::LoadResult loaded = snowFirstFrame(list);
  ASSERT_TRUE(loaded) << loaded.error().text();
  const View& view = loaded->view;
  const CameraMatrices cam =
      cameraMatrices(view.camera, view.width, view.height, loaded->model.prewarm);
  double count[kBands][kColumns] = {};
  for (const sim::SettledPoint& s : list.settled) {
    const sim::PointVertex& p = list.points[s.point];
    const Eigen::Vector4f c = cam.viewProjection * Eigen::Vector4f(p.x, p.y, p.z, 1);
    const double across = c.x() / c.w(), depth = c.w();  // w: the depth along the view
    const int band = int(std::floor((depth - kNear) / kBandDepth));
    if (p.a == 0 || depth <= 0 || std::abs(across) >= 1 || band < 0 || band >= kBands) continue;
    count[band][int((across + 1) / 2 * kColumns)] += 1;
  }
  // A cell's ground: its depths times the width its columns see there, which grows with depth.
  const double halfWidth = std::tan(0.5 * view.camera.fovDegrees * M_PI / 180) * view.width /
                           view.height;  // per metre of depth
  auto density = [&](int band, int col) {
    const double d0 = kNear + band * kBandDepth, d1 = d0 + kBandDepth;
    return count[band][col] / ((d1 * d1 - d0 * d0) / 2 * (2 * halfWidth / kColumns));
  };
  for (int band = 0; band < kBands; ++band)
    for (int col = 0; col < kColumns; ++col) {
      const double here = density(band, col);
      if (band > 0) {
        EXPECT_GE(here, kMinRatio * density(band - 1, col)) << band << ", " << col;
      }
      const int inner = col < kColumns / 2 ? col + 1 : col - 1;  // towards the centre
      if (col != kColumns / 2 - 1 && col != kColumns / 2) {
        EXPECT_GE(here, kMinRatio * density(band, inner)) << band << ", " << col;
      }
    }
  EXPECT_GT(density(0, kColumns / 2), 100.0);  // flakes per m² in front of the camera
  std::printf("snow carpet: %.0f flakes per m^2 at 5-9 m, %.0f at 41-45 m (centre)\n",
              density(0, kColumns / 2), density(kBands - 1, kColumns / 2));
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
