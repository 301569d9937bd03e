// The command line as a new user meets it: a typo gets the nearest valid name, a bad number is
// told in words, and NaN, infinity or a span no run can take are refused before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "cli/exit_code.h"
#include "regress/verdict.h"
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

// A scene without a camera is simulated once before the first frame to frame the whole clip;
// a Ctrl-C during that pass ends it there (it was noticed only after the pass, minutes later
// for a long clip). 90,000 particles for 6000 s: the pass alone would take ~4 minutes; the INT
// comes at 2 s, and the outer timeout's KILL (status 137) marks a pass that was not stopped.
TEST_F(CommandLine, ACtrlCDuringTheFramingPassStopsAtOnce) {
  std::ofstream(dir_ / "long.toml") << "dimension = 2\nduration = 6000\n[[grid]]\n"
                                       "origin = [0, 0]\nspacing = [0.01, 0.01]\n"
                                       "counts = [300, 300]\n[[force]]\ntype = \"gravity\"\n";
  const fs::path clip = dir_ / "long.mp4";
  auto r = flurry::test::runShell(
      "timeout -s KILL 60 timeout --foreground --preserve-status -s "
      "INT 2 " +
      std::string(FLURRY_BINARY) + " render " + (dir_ / "long.toml").string() + " -o " +
      clip.string() + " 2>&1");
  EXPECT_EQ(r.status, 130) << r.output;
  EXPECT_NE(r.output.find("interrupted before the first frame"), std::string::npos) << r.output;
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().extension(), ".toml") << e.path();  // no clip, no temporary
}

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

// Memory is estimated from the scene before anything of its size is allocated: a scene past
// --max-memory (or the machine's memory) is refused with the figure, exit 2, nothing written.
TEST_F(CommandLine, AScenePastTheMemoryLimitIsRefusedWithTheFigure) {
  std::ofstream(dir_ / "trail.toml") << "dimension = 3\nduration = 1\n[[emitter]]\n"
                                        "rate = 9950000\nlifetime = 2\ntrail = 64\n";
  // 1.99e7 slots with 64 trail samples each: the trail alone is 15 GB (it aborted with
  // std::bad_alloc, exit 134), and each of the render's two draw lists 41 GB more.
  auto r = runFlurry("render " + (dir_ / "trail.toml").string() + " -q --max-memory 16G -o " +
                     (dir_ / "x.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "needs about 103")) << r.output;
  EXPECT_TRUE(has(r.output, "most of it the draw lists")) << r.output;
  EXPECT_TRUE(has(r.output, "more than --max-memory, 17.2 GB")) << r.output;
  // --compare runs a simulation a tile: two tiles need twice the draw lists.
  r = runFlurry("render " + (dir_ / "trail.toml").string() +
                " -q --compare euler,rk4 --max-memory 16G -o " + (dir_ / "x.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "most of it the draw lists, 167 GB")) << r.output;
  r = runFlurry("sim " + (dir_ / "trail.toml").string() + " -q --max-memory 8G");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "most of it the trails, 15 GB")) << r.output;
  r = runFlurry("render " + kScenes +
                "snow.toml -q --width 16384 --height 16384 --no-msaa "
                "--max-memory 4G -o " +
                (dir_ / "x.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "most of it the frames")) << r.output;
  EXPECT_EQ(runFlurry("render " + kScenes + "snow.toml -q --max-memory 12Q").status, 2);
  fs::remove(dir_ / "trail.toml");
  EXPECT_TRUE(fs::is_empty(dir_));
  // The estimate lets a scene that fits through.
  EXPECT_EQ(runFlurry("sim " + kScenes + "seed_projectile.toml -q --max-memory 1G").status, 0);
}

#if !FLURRY_SANITIZED
// A failed allocation the estimate did not foresee (here: address space capped by ulimit -v,
// the estimate skipped by a huge --max-memory) is exit 2 with a message, never an abort (134).
// The cap is 1 GB: the command's libraries (llvmpipe, FFmpeg's codecs) map over 400 MB before
// main() runs; the grid's 8e6 particles and 2.4e7 springs need several GB.
// Not in sanitizer builds: ASan reserves terabytes of address space at start.
TEST_F(CommandLine, AFailedAllocationIsExitTwoWithAMessage) {
  std::ofstream(dir_ / "grid.toml") << "dimension = 3\n[[grid]]\ncounts = [200, 200, 200]\n"
                                       "spacing = [0.1, 0.1, 0.1]\nstructural = 1\n";
  auto r = runFlurry("sim " + (dir_ / "grid.toml").string() + " -q --max-memory 1T",
                     "ulimit -v 1000000 &&");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "out of memory")) << r.output;
}
#endif

// --frames with a video's name made a folder called fw.mp4 and no video, without a word.
TEST_F(CommandLine, FramesNamingAVideoIsRefusedWithTheOptionMeant) {
  const fs::path video = dir_ / "fw.mp4";
  auto r = runFlurry("render " + kScenes + "seed_projectile.toml --frames " + video.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(
      has(r.output, "flurry render: --frames: " + video.string() +
                        " names a .mp4 file, but --frames writes a folder of PNGs; give -o " +
                        video.string() + " for a video"))
      << r.output;
  EXPECT_TRUE(fs::is_empty(dir_));
}

// A folder given as the scene: said to be a folder (io::readTextFile's check), with one remedy
// and the scenes in it, where it gave two remedies ("give the path of a regular file; give the
// path of a .toml scene") and none of the files that were there.
TEST_F(CommandLine, AFolderGivenAsTheSceneIsCalledAFolderWithItsScenes) {
  std::ofstream(dir_ / "a.toml") << "";
  auto r = runFlurry("render " + dir_.string() + " -o " + (dir_ / "x.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, "flurry render: " + dir_.string() +
                                ": is a folder, not a scene file; give a .toml scene from it (" +
                                (dir_ / "a.toml").string() + ")"))
      << r.output;
  EXPECT_FALSE(has(r.output, "no particles")) << r.output;
  // Not a regular file either (a device): one remedy, the scene's.
  auto device = runFlurry("sim /dev/null -q");
  EXPECT_EQ(device.status, 2) << device.output;
  EXPECT_TRUE(has(device.output, "/dev/null: is a character device, not a scene file; give the "
                                 "path of a .toml scene, e.g. scenes/seed_projectile.toml\n"))
      << device.output;
}

// `fps = 60` above every table was "unknown key 'fps'" and the top's keys; it is [render]'s.
TEST_F(CommandLine, ATopLevelKeyOfATableNamesTheTable) {
  const fs::path scene = dir_ / "fps.toml";
  std::ofstream(scene) << "dimension = 2\nfps = 60\n[[particle]]\nposition = [0, 0]\n";
  auto r = runFlurry("sim " + scene.string() + " -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, scene.string() +
                                ":2:1: unknown key 'fps' at the top level; it belongs in the "
                                "[render] table: put it on a line under [render]"))
      << r.output;
}

// method = "auto" with a collider said "remove the [[collider]] tables for an accuracy study"
// to someone rendering, who wants the method to give instead.
TEST_F(CommandLine, AutoMethodWithAColliderSaysToGiveAMethod) {
  const fs::path scene = dir_ / "auto.toml";
  std::ofstream(scene)
      << "dimension = 2\nmethod = \"auto\"\ntolerance = 1e-3\n[[particle]]\nposition = [0, 1]\n"
         "[[collider]]\ntype = \"plane\"\npoint = [0, 0]\nnormal = [0, 1]\n";
  auto r = runFlurry("render " + scene.string() + " -q -o " + (dir_ / "x.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(has(r.output, scene.string() +
                                ":2:10: method = \"auto\" chooses by an accuracy study, which "
                                "cannot follow contact with a [[collider]]: give the method and "
                                "dt, e.g. method = \"symplectic_euler\""))
      << r.output;
  EXPECT_FALSE(has(r.output, "remove the")) << r.output;
}

// CLI11's own errors were "scene is required" then "Run with --help for more information.";
// now "flurry CMD: what; see `flurry CMD --help`", as the commands' own errors start.
TEST_F(CommandLine, ParseErrorsNameTheCommandAndWhereHelpIs) {
  auto r = runFlurry("render");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output, "flurry render: scene is required; see `flurry render --help`\n");
  r = runFlurry("bench");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output,
            "flurry bench: a subcommand is required: accuracy, stability, cloth; see `flurry "
            "bench --help`\n");
  r = runFlurry("render --qualty draft " + kScenes + "snow.toml");
  EXPECT_EQ(r.output,
            "flurry render: unknown option '--qualty' (did you mean '--quality'?); see `flurry "
            "render --help`\n");
  r = runFlurry("render " + kScenes + "snow.toml --fps 0");
  EXPECT_TRUE(has(r.output, "flurry render: --fps: 0 is not a positive number")) << r.output;
  EXPECT_FALSE(has(r.output, "Run with --help")) << r.output;
}

// A scene that cannot be read is told with the command's name by every command: bench's
// three printed the message alone.
TEST_F(CommandLine, AMissingSceneIsToldWithTheCommandByEveryCommand) {
  const std::string missing = (dir_ / "nope.toml").string();
  for (const std::string command :
       {"sim", "render", "bench accuracy", "bench stability", "bench cloth"}) {
    auto r = runFlurry(command + " " + missing);
    EXPECT_EQ(r.status, 2) << command << ": " << r.output;
    const std::string prefix = command.starts_with("bench") ? "bench" : command;
    EXPECT_EQ(r.output.rfind("flurry " + prefix + ": " + missing + ": cannot read", 0), 0u)
        << command << ": " << r.output;
  }
}

// "1 steps of euler ..., 1 particles": the counts take the singular at 1.
TEST_F(CommandLine, OneParticleAndOneStepAreSingular) {
  auto r = runFlurry("sim " + kScenes + "seed_projectile.toml --steps 1");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "flurry sim: 1 step of euler at dt = 0.5 s to t = 0.5 s, 1 particle, "))
      << r.output;
}

// docs/commands.md's one table of exit codes holds what cli/exit_code.h gives each kind of
// error, and no code that none gives but compare's verdicts (1 warning, 2 failure, 3 sizes) and
// regress's (regress/verdict.h: 1 warnings with --strict, 4 could not run, 5 regressions).
TEST(ExitCodes, TheTableHasARowForEveryErrorKind) {
  std::ifstream in(kScenes + "../docs/commands.md");
  std::string line;
  bool inSection = false;
  std::set<int> documented;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) inSection = line == "## Exit codes";
    if (!inSection || line.rfind("| ", 0) != 0) continue;
    const std::string first = line.substr(2, line.find(" |", 2) - 2);
    if (!first.empty() && first.find_first_not_of("0123456789") == std::string::npos)
      documented.insert(std::stoi(first));
  }
  std::set<int> given{0, 1, 2, 3};  // done, and compare's verdicts
  for (int code : {flurry::regress::kSuitePassed, flurry::regress::kSuiteWarnings,
                   flurry::regress::kSuiteCouldNotRun, flurry::regress::kSuiteRegressed})
    given.insert(code);
  for (flurry::ErrorKind kind : flurry::cli::kErrorKinds) given.insert(flurry::cli::exitCode(kind));
  EXPECT_EQ(documented, given);
}

}  // namespace
