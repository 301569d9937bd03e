// Golden images, one per demo style, rendered from tests/render/scenes/*.toml at t = 0.5 s.
// Regenerate after an intended change with:
//   FLURRY_UPDATE_GOLDENS=1 ./flurry test -L pixels
// On failure the actual image and a heat map of the difference go to out/test-failures/.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "cli/scene_loader.h"
#include "gl_fixture.h"
#include "render/compare.h"
#include "sim/simulation.h"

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

Image renderScene(const std::string& name) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/tests/render/scenes/" + name + ".toml");
  EXPECT_TRUE(loaded) << loaded.error;
  if (!loaded) return {};
  auto sim = sim::Simulation::create(*loaded.model);
  const double t = 0.5;
  while (sim->time() + 1e-9 < t) sim->step();
  sim::DrawList list;
  sim::appendToDrawList(*sim, list);
  return test::renderList(list, loaded.view, t);
}

class Golden : public testing::TestWithParam<const char*> {};

TEST_P(Golden, MatchesTheCommittedImage) {
  FLURRY_REQUIRE_GL();
  const std::string name = GetParam();
  const fs::path golden = fs::path(FLURRY_SOURCE_DIR) / "tests/render/golden" / (name + ".png");
  Image actual = renderScene(name);
  ASSERT_GT(actual.width, 0);
  std::string error;
  if (std::getenv("FLURRY_UPDATE_GOLDENS")) {
    ASSERT_TRUE(writePng(actual, golden.string(), error)) << error;
    std::printf("updated %s\n", golden.c_str());
    return;
  }
  Image expected;
  ASSERT_TRUE(readImage(golden.string(), expected, error))
      << error << " (regenerate with FLURRY_UPDATE_GOLDENS=1 ./flurry test -L pixels)";
  ASSERT_EQ(actual.width, expected.width);
  ASSERT_EQ(actual.height, expected.height);
  CompareResult r = compareImages(actual, expected, CompareThresholds{});
  const bool ok = r.maxError <= kMaxPixelError && r.meanError <= kMaxMeanError;
  if (!ok) {
    const fs::path dir = fs::path(FLURRY_SOURCE_DIR) / "out/test-failures";
    fs::create_directories(dir);
    writePng(actual, (dir / (name + ".actual.png")).string(), error);
    writePng(errorHeatMap(actual, expected), (dir / (name + ".diff.png")).string(), error);
  }
  EXPECT_TRUE(ok) << name << ": max error " << r.maxError << " at (" << r.maxX << ", " << r.maxY
                  << "), mean " << r.meanError << "; actual and diff written to out/test-failures/";
}

INSTANTIATE_TEST_SUITE_P(Styles, Golden, testing::Values("points", "lines", "additive"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace flurry::render
