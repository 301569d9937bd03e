// Verdicts, goldens' sidecars and variants (the reports and exit codes: report_test.cpp).
#include "regress/verdict.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "json/json.h"
#include "regress/golden.h"
#include "support/temp_dir.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;

media::CompareResult measured(double maxError, double mean, long long warnPixels,
                              long long failPixels, media::Verdict v) {
  media::CompareResult r;
  r.maxError = maxError, r.meanError = mean, r.warnPixels = warnPixels;
  r.failPixels = failPixels, r.pixels = 100, r.verdict = v;
  return r;
}

TEST(Judge, AnotherStateHashIsPhysicsChangedEvenWithEqualPixels) {
  std::string why;
  const auto same = measured(0, 0, 0, 0, media::Verdict::Pass);
  EXPECT_EQ(judge(1, 2, same, 1.0, Thresholds{}, why), Verdict::PhysicsChanged);
  EXPECT_NE(why.find("state hash"), std::string::npos) << why;
  EXPECT_NE(why.find("within the thresholds"), std::string::npos) << why;
}

TEST(Judge, SameStateOverThePixelThresholdsIsDrawingChanged) {
  std::string why;
  const auto over = measured(0.5, 0.01, 10, 10, media::Verdict::Fail);
  EXPECT_EQ(judge(7, 7, over, 0.9, Thresholds{}, why), Verdict::DrawingChanged);
  EXPECT_NE(why.find("above fail"), std::string::npos) << why;
}

TEST(Judge, MeanAndSsimThresholdsFailOnTheirOwn) {
  std::string why;
  Thresholds t;
  t.maxMean = 0.002;
  const auto quiet = measured(0.01, 0.003, 0, 0, media::Verdict::Pass);
  EXPECT_EQ(judge(7, 7, quiet, 1.0, t, why), Verdict::DrawingChanged);
  EXPECT_NE(why.find("mean error"), std::string::npos) << why;
  Thresholds s;
  s.minSsim = 0.99;
  EXPECT_EQ(judge(7, 7, measured(0, 0, 0, 0, media::Verdict::Pass), 0.98, s, why),
            Verdict::DrawingChanged);
  EXPECT_NE(why.find("SSIM"), std::string::npos) << why;
}

TEST(Judge, CompareWarningIsAWarningAndCleanIsAPass) {
  std::string why;
  EXPECT_EQ(judge(7, 7, measured(0.02, 0, 3, 0, media::Verdict::Warning), 1, {}, why),
            Verdict::Warning);
  EXPECT_EQ(judge(7, 7, measured(0, 0, 0, 0, media::Verdict::Pass), 1, {}, why), Verdict::Pass);
}

TEST(Golden, SidecarRoundTrips) {
  Sidecar s;
  s.stateHash = 0xfedcba9876543210ull;  // above 2^53: written as hex, never as a double
  s.flurryVersion = "0.1.0";
  s.glRenderer = "llvmpipe (LLVM 15.0.6, 256 bits)";
  s.glVersion = "4.5 (Compatibility Profile) Mesa 22.3.6";
  s.width = 160, s.height = 120, s.frame = 30, s.time = 1.0;
  s.thresholds.compare.fail = 0.1;
  s.thresholds.maxMean = 0.002;
  s.thresholds.reason = "a \"quoted\" reason";
  auto back = parseSidecar(toJson(s), "x.json");
  ASSERT_TRUE(back) << back.error().text();
  EXPECT_EQ(back->stateHash, s.stateHash);
  EXPECT_EQ(back->glRenderer, s.glRenderer);
  EXPECT_EQ(back->glVersion, s.glVersion);
  EXPECT_EQ(back->width, 160);
  EXPECT_EQ(back->frame, 30);
  EXPECT_EQ(back->thresholds.compare.fail, 0.1);
  EXPECT_EQ(back->thresholds.maxMean, 0.002);
  EXPECT_EQ(back->thresholds.reason, s.thresholds.reason);
  EXPECT_FALSE(parseSidecar("{\"state_hash\": 3}", "x.json"));
  EXPECT_FALSE(parseSidecar("{\"state_hash\": \"12\"", "x.json"));
}

// Each number of a sidecar is whole where it is a count and in range before it becomes an int
// or is compared (issue 29): 1e300 once wrapped, -1 and 2.5 were frames.
TEST(Golden, SidecarNumbersAreWholeAndInRange) {
  Sidecar s;
  s.width = 160, s.height = 120, s.frame = 30, s.time = 1.0;
  const std::string good = toJson(s);
  ASSERT_TRUE(parseSidecar(good, "x.json"));
  const struct {
    const char *from, *to, *why;
  } bad[] = {
      {"\"frame\": 30", "\"frame\": 1e300", "x.json: 'frame' must be a whole number 0 to 1"},
      {"\"frame\": 30", "\"frame\": -1", "'frame' must be"},
      {"\"frame\": 30", "\"frame\": 2.5", "'frame' must be"},
      {"\"width\": 160", "\"width\": 4294967456", "'width' must be a whole number 1 to 16384"},
      {"\"height\": 120", "\"height\": 0", "'height' must be"},
      {"\"time\": 1", "\"time\": 1e999", "'time' must be"},
      {"\"warn\": ", "\"warn\": 7", "'warn' must be a number 0 to 1"},
      {"\"state_hash\": \"0000000000000000\"", "\"state_hash\": \"00000000000000000\"",
       "'state_hash' is not 16 hex digits"},
      {"\"state_hash\": \"0000000000000000\"", "\"state_hash\": \"000000000000000g\"",
       "'state_hash' is not 16 hex digits"},
  };
  for (const auto& b : bad) {
    std::string text = good;
    ASSERT_NE(text.find(b.from), std::string::npos) << b.from;
    text.replace(text.find(b.from), std::string(b.from).size(), b.to);
    auto r = parseSidecar(text, "x.json");
    ASSERT_FALSE(r) << b.to;
    EXPECT_NE(r.error().text().find(b.why), std::string::npos) << r.error().text();
  }
}

TEST(Golden, RendererSlugIsAFileName) {
  EXPECT_EQ(rendererSlug("llvmpipe (LLVM 15.0.6, 256 bits)"), "llvmpipe-llvm-15.0.6-256-bits");
  EXPECT_EQ(rendererSlug("NVIDIA H100/PCIe/SSE2"), "nvidia-h100-pcie-sse2");
}

class GoldenFiles : public test::TempDirTest {
 protected:
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  }
};

TEST_F(GoldenFiles, TheRenderersVariantIsPreferred) {
  const std::string slug = "llvmpipe-llvm-15.0.6-256-bits";
  std::ofstream(dir_ / "a.png") << "x";
  EXPECT_EQ(findGolden(dir_, "a", slug).png, (dir_ / "a.png").string());
  EXPECT_FALSE(findGolden(dir_, "a", slug).variant);
  std::ofstream(dir_ / ("a." + slug + ".png")) << "x";
  const GoldenPaths p = findGolden(dir_, "a", slug);
  EXPECT_TRUE(p.variant);
  EXPECT_EQ(p.png, (dir_ / ("a." + slug + ".png")).string());
  EXPECT_EQ(p.sidecar, (dir_ / ("a." + slug + ".json")).string());
  EXPECT_FALSE(findGolden(dir_, "a", "other-gpu").variant);
  EXPECT_FALSE(findGolden(dir_, "b", slug).exists);
}

TEST_F(GoldenFiles, WrittenPairReadsBackAndLeavesNoTemporaries) {
  media::Image image(3, 2);
  image.rgba[0] = 200;
  Sidecar s;
  s.stateHash = 42;
  s.width = 3, s.height = 2;
  const GoldenPaths p = findGolden(dir_, "a", "");
  ASSERT_TRUE(writeGolden(image, s, p));
  EXPECT_EQ(files(), (std::vector<std::string>{"a.json", "a.png"}));
  auto back = readGolden(findGolden(dir_, "a", ""));
  ASSERT_TRUE(back) << back.error().text();
  EXPECT_EQ(back->image.rgba, image.rgba);
  EXPECT_EQ(back->sidecar.stateHash, 42u);
}

TEST_F(GoldenFiles, AFailedWriteLeavesNothing) {
  media::Image image(3, 2);
  GoldenPaths p = findGolden(dir_, "a", "");
  p.sidecar = (dir_ / "missing-folder" / "a.json").string();  // cannot be written
  EXPECT_FALSE(writeGolden(image, Sidecar{}, p));
  EXPECT_EQ(files(), std::vector<std::string>{});
}

TEST_F(GoldenFiles, CorruptGoldenIsUnreadableNamingIt) {
  std::ofstream(dir_ / "a.png") << "not a png";
  std::ofstream(dir_ / "a.json") << "{}";
  auto g = readGolden(findGolden(dir_, "a", ""));
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().kind, ErrorKind::Unreadable);
  EXPECT_NE(g.error().message.find("a.png"), std::string::npos) << g.error().message;
}

}  // namespace
}  // namespace flurry::regress
