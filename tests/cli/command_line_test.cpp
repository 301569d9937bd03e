// The command line as a new user meets it: a typo gets the nearest valid name, a bad number is
// told in words, and NaN, infinity or a span no run can take are refused before anything runs.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using flurry::test::runFlurry;

const std::string kScenes = std::string(FLURRY_SOURCE_DIR) + "/scenes/";

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class CommandLine : public flurry::test::TempDirTest {};

TEST_F(CommandLine, AMistypedCommandGetsTheNearestOne) {
  auto r = runFlurry("rendr " + kScenes + "snow.toml");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "unknown command 'rendr' (did you mean 'render'?)")) << r.output;
  EXPECT_TRUE(has(r.output, "commands: sim, render, encode, compare, bench")) << r.output;
}

TEST_F(CommandLine, AMistypedOptionGetsTheNearestOneAndNothingElse) {
  auto r =
      runFlurry("render --qualty draft " + kScenes + "snow.toml -o " + (dir_ / "x.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "flurry render: unknown option '--qualty' (did you mean '--quality'?)"))
      << r.output;
  // The scene file is left over only because "draft" took its place: not worth a line.
  EXPECT_FALSE(has(r.output, "unexpected argument")) << r.output;
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(CommandLine, ANumberOutOfRangeIsToldInWords) {
  auto r = runFlurry("render --fps 0 " + kScenes + "snow.toml");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "--fps: 0 is not a positive number")) << r.output;
  // CLI11's own check printed its upper bound, DBL_MAX, to 309 digits.
  EXPECT_LT(r.output.size(), 200u) << r.output;
}

TEST_F(CommandLine, NanAndInfinityAreRefusedByEveryTimeOption) {
  const std::string scene = kScenes + "seed_projectile.toml";
  for (const std::string value : {"nan", "inf", "-nan"}) {
    for (const std::string line : {"render --fps ", "render --duration ", "render --prewarm ",
                                   "sim --dt ", "sim --until "}) {
      auto r = runFlurry(line + value + " " + scene + " -q");
      EXPECT_EQ(r.status, 2) << line << value << ": " << r.output;
      EXPECT_TRUE(has(r.output, "'" + value + "' is not a finite number")) << line << r.output;
    }
  }
}

TEST_F(CommandLine, SpansNoRunCanTakeAreRefusedWithTheirFigures) {
  const std::string scene = kScenes + "seed_projectile.toml";
  struct Case {
    std::string args, says;
  };
  const std::string clip = " -o " + (dir_ / "x.mp4").string();
  for (const Case& c :
       {Case{"sim --dt 1e-300", "duration / dt"}, Case{"sim --until 1e12", "--until / dt"},
        Case{"sim --steps 10000000000", "--steps 10000000000 is more than"},
        Case{"render --prewarm 1e300" + clip, "prewarm / dt"},
        Case{"render --fps 1e6 --duration 1e9" + clip, "more than one run takes"},
        Case{"render --fps 1e6 --duration 100" + clip, "frames, more than one clip has"}}) {
    auto r = runFlurry(c.args + " " + scene + " -q");
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.output;
    EXPECT_TRUE(has(r.output, c.says)) << c.args << ": " << r.output;
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
