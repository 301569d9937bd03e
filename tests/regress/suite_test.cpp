// The suite file: what it reads and how it refuses bad input (file:line:col, what would be
// right), as the scene loader does.
#include "regress/suite.h"

#include <gtest/gtest.h>

namespace flurry::regress {
namespace {

Result<Suite> parse(const std::string& text) {
  return parseSuite(text, "suite.toml", "/s");
}

TEST(Suite, ReadsCasesOverTheDefaults) {
  auto s = parse(R"(
goldens = "g"
[defaults]
width = 160
height = 120
[defaults.thresholds]
fail = 0.1
mean = 0.002
reason = "llvmpipe rims"

[[case]]
name = "snow"
scene = "scenes/snow.toml"
times = [1.0, 2.5]
seed = 7
method = "rk4"
dt = 0.02

[[case]]
name = "points"
scene = "points.toml"
frames = [3]
width = 64
[case.thresholds]
ssim = 0.99
)");
  ASSERT_TRUE(s) << s.error().text();
  EXPECT_EQ(s->goldens, "/s/g");
  ASSERT_EQ(s->cases.size(), 2u);
  const Case& snow = s->cases[0];
  EXPECT_EQ(snow.scene, "/s/scenes/snow.toml");
  EXPECT_EQ(snow.times, (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(snow.seed, 7u);
  EXPECT_EQ(snow.method, "rk4");
  EXPECT_EQ(snow.dt, 0.02);
  EXPECT_EQ(snow.width, 160);
  EXPECT_EQ(snow.thresholds.compare.fail, 0.1);
  EXPECT_EQ(snow.thresholds.maxMean, 0.002);
  EXPECT_EQ(snow.thresholds.reason, "llvmpipe rims");
  EXPECT_EQ(snow.where.line, 11);
  const Case& points = s->cases[1];
  EXPECT_EQ(points.frames, (std::vector<std::int64_t>{3}));
  EXPECT_EQ(points.width, 64);
  EXPECT_EQ(points.height, 120);
  EXPECT_EQ(points.thresholds.minSsim, 0.99);
  EXPECT_EQ(points.thresholds.maxMean, 0.002);  // the default stays where the case is silent
}

// Each time, frame and dt knows where it is written: checked against the scene's clip when the
// case runs, an error points at the value (issue 29).
TEST(Suite, EachTimeFrameAndDtKnowsItsLineAndColumn) {
  auto s = parse(
      "[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0.5, 1e300]\n"
      "dt = 1e-300\n[[case]]\nname = \"b\"\nscene = \"a.toml\"\nframes = [3]\n");
  ASSERT_TRUE(s) << s.error().text();
  const Case& a = s->cases[0];
  ASSERT_EQ(a.timesAt.size(), 2u);
  EXPECT_EQ(a.timesAt[1].text(), "suite.toml:4:15");
  EXPECT_EQ(a.dtAt.text(), "suite.toml:5:6");
  ASSERT_EQ(s->cases[1].framesAt.size(), 1u);
  EXPECT_EQ(s->cases[1].framesAt[0].text(), "suite.toml:9:11");
}

TEST(Suite, DefaultGoldensFolderIsBesideTheSuite) {
  auto s = parse("[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0]\n");
  ASSERT_TRUE(s) << s.error().text();
  EXPECT_EQ(s->goldens, "/s/golden");
  EXPECT_EQ(s->cases[0].thresholds.compare.fail, media::CompareThresholds{}.fail);
}

TEST(Suite, UnknownKeyIsNamedAtItsLineWithTheNearestValidKey) {
  auto s = parse("[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0]\nsed = 3\n");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().text().substr(0, 15), "suite.toml:5:1:");
  EXPECT_NE(s.error().message.find("unknown key 'sed'"), std::string::npos) << s.error().text();
  EXPECT_NE(s.error().message.find("did you mean 'seed'"), std::string::npos) << s.error().text();
}

TEST(Suite, ThresholdOutOfRangeSaysTheRange) {
  auto s = parse(
      "[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0]\n[case.thresholds]\nfail = 2\n");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().where->line, 6);
  EXPECT_NE(s.error().message.find("'fail' must be >= 0 and <= 1"), std::string::npos)
      << s.error().text();
}

TEST(Suite, ACaseNeedsTimesOrFramesButNotBoth) {
  auto none = parse("[[case]]\nname = \"a\"\nscene = \"a.toml\"\n");
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("give one of 'times'"), std::string::npos);
  EXPECT_EQ(none.error().where->line, 1);
  auto both = parse("[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0]\nframes = [1]\n");
  EXPECT_FALSE(both);
  auto negative = parse("[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0, -1]\n");
  ASSERT_FALSE(negative);
  EXPECT_EQ(negative.error().where->line, 4);
  EXPECT_EQ(negative.error().where->column, 13);  // the element itself
}

TEST(Suite, NamesAreUniqueFileNames) {
  auto twice = parse(
      "[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0]\n"
      "[[case]]\nname = \"a\"\nscene = \"b.toml\"\ntimes = [0]\n");
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().where->line, 6);
  EXPECT_NE(twice.error().message.find("unique"), std::string::npos);
  auto slash = parse("[[case]]\nname = \"a/b\"\nscene = \"a.toml\"\ntimes = [0]\n");
  ASSERT_FALSE(slash);
  EXPECT_NE(slash.error().message.find("file name"), std::string::npos);
}

// Names whose goldens could be one file: the same name in another case (a case-insensitive
// file system), a frame of a case of several frames (NAME-fK.png), a renderer's variant
// (NAME.RENDERER.png). Each is refused at the later case's table.
TEST(Suite, NamesWhoseGoldensCouldBeOneFileAreRefused) {
  const std::string a = "[[case]]\nname = \"snow\"\nscene = \"a.toml\"\ntimes = [0, 1]\n";
  for (const auto& [other, says] : std::vector<std::pair<std::string, std::string>>{
           {"Snow", "a file system that ignores case"},
           {"snow-f30", "a frame of case 'snow'"},
           {"snow.llvmpipe", "a renderer's variant of case 'snow'"}}) {
    auto both = parse(a + "[[case]]\nname = \"" + other + "\"\nscene = \"b.toml\"\ntimes = [0]\n");
    ASSERT_FALSE(both) << other;
    EXPECT_NE(both.error().message.find("case '" + other + "': "), std::string::npos)
        << both.error().message;
    EXPECT_NE(both.error().message.find(says), std::string::npos) << both.error().message;
    EXPECT_EQ(both.error().where->line, 5) << other;
  }
  // A case of one frame has no -fK goldens; names that only look alike are fine.
  EXPECT_TRUE(
      parse("[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0]\n"
            "[[case]]\nname = \"a-f1\"\nscene = \"a.toml\"\ntimes = [0]\n"
            "[[case]]\nname = \"a-fx\"\nscene = \"a.toml\"\ntimes = [0]\n"));
}

TEST(Suite, UnknownMethodListsTheValidOnes) {
  auto s = parse("[[case]]\nname = \"a\"\nscene = \"a.toml\"\ntimes = [0]\nmethod = \"rk5\"\n");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().where->line, 5);
  EXPECT_NE(s.error().message.find("valid: euler"), std::string::npos) << s.error().text();
}

TEST(Suite, TomlSyntaxErrorHasItsPlace) {
  auto s = parse("[[case]]\nname = \"a\nscene = 1\n");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().where->file, "suite.toml");
  EXPECT_EQ(s.error().where->line, 2);
}

TEST(Suite, EmptySuiteSaysHowToAddACase) {
  auto s = parse("goldens = \"g\"\n");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("[[case]]"), std::string::npos);
}

TEST(Suite, FilterIsAShellGlob) {
  EXPECT_TRUE(matchesFilter("cloth_small", "cloth*"));
  EXPECT_FALSE(matchesFilter("snow", "cloth*"));
  EXPECT_TRUE(matchesFilter("snow", ""));
}

}  // namespace
}  // namespace flurry::regress
