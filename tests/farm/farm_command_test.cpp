// `flurry farm slurm` and `flurry farm status` without a cluster: the chunks split the clip,
// the scripts and farm.json are written, bad input is refused with its place, and the status of
// a folder no job has touched lists everything as missing with the line that submits it all.
// The runs through a real Slurm are clip_test.py and sweep_test.py beside this file (label farm).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "farm/plan.h"
#include "farm/scripts.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using flurry::test::runFlurry;
using flurry::test::runShell;

const std::string kClip = std::string(FLURRY_SOURCE_DIR) + "/tests/farm/small_clip.toml";

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with its first `from` replaced by `to`; fails the test when `from` is not there.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "no " << from << " in\n" << text;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// runFlurry under `timeout`: a read that hangs (a FIFO) fails the test with 124 instead of
// hanging it; 20 s is far past the 0.3 s a refusal takes.
flurry::test::Result runFlurryWithin20s(const std::string& args) {
  return runShell("timeout 20 " + std::string(FLURRY_BINARY) + " " + args + " 2>&1");
}

// A sweep file of the oscillator (no colliders, no emitters: bench accuracy takes it) with
// `rest` after its scenes and methods.
void writeSweep(const fs::path& file, const std::string& rest,
                const std::string& scene = std::string(FLURRY_SOURCE_DIR) +
                                           "/scenes/oscillator.toml") {
  std::ofstream(file) << "scenes = [\"" << scene << "\"]\nmethods = [\"rk4\"]\n" << rest;
}

TEST(FarmPlan, ChunksSplitTheFramesEvenlyAndCoverThemOnce) {
  const auto chunks = flurry::farm::splitFrames(10, 3);
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(chunks[0].first, 0);
  for (std::size_t i = 1; i < chunks.size(); ++i) EXPECT_EQ(chunks[i].first, chunks[i - 1].last);
  EXPECT_EQ(chunks.back().last, 10);
  for (const auto& c : chunks) EXPECT_GE(c.last - c.first, 3);  // 3, 3, 4: never 2 and 5
}

TEST(FarmPlan, ArrayListsJoinRunsAsSbatchTakesThem) {
  EXPECT_EQ(flurry::farm::arrayList({9, 1, 3, 2, 7, 10, 2}), "1-3,7,9-10");
  EXPECT_EQ(flurry::farm::arrayList({4}), "4");
}

TEST(FarmPlan, ShellQuotingSurvivesQuotes) {
  EXPECT_EQ(flurry::farm::shellQuote("it's"), "'it'\\''s'");
  const auto r = flurry::test::runShell("printf %s " + flurry::farm::shellQuote("a 'b' $c"));
  EXPECT_EQ(r.output, "a 'b' $c");
}

class FarmCommand : public flurry::test::TempDirTest {};

TEST_F(FarmCommand, WritesTheScriptsThePlanAndTheOneSubmitLine) {
  const fs::path out = dir_ / "out";
  auto r = runFlurry("farm slurm " + kClip + " --chunks 4 -o " + out.string() +
                     " --throttle 2 --width 160 --height 90 --partition debug --time 5");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sbatch '" + (out / "bake.sbatch").string() + "'"), std::string::npos);
  const std::string render = readText(out / "render.sbatch");
  EXPECT_NE(render.find("#SBATCH --array=0-3%2"), std::string::npos) << render;
  EXPECT_NE(render.find("#SBATCH --partition=debug"), std::string::npos);
  EXPECT_NE(render.find("#SBATCH --time=5"), std::string::npos);
  EXPECT_NE(render.find("3) range=36:48 ;;"), std::string::npos);  // 48 frames in 4 chunks
  EXPECT_NE(render.find("--width 160 --height 90"), std::string::npos);
  EXPECT_NE(readText(out / "bake.sbatch").find("--dependency=afterok:"), std::string::npos);
  auto plan = flurry::farm::readFarmJson(out.string());
  ASSERT_TRUE(plan) << plan.error().text();
  EXPECT_EQ(plan->frames, 48);
  ASSERT_EQ(plan->chunks.size(), 4u);
  EXPECT_EQ(plan->chunks[2].first, 24);
  EXPECT_TRUE(fs::path(plan->flurry).is_absolute());
}

TEST_F(FarmCommand, StatusOfAnUntouchedPlanResubmitsTheWholeChain) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(runFlurry("farm slurm " + kClip + " --chunks 3 -o " + out.string()).status, 0);
  auto r = runFlurry("farm status " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("chunk 2    missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sbatch '" + (out / "bake.sbatch").string() + "'"), std::string::npos);
}

// A script whose flurry failed leaves OUT/status/NAME.failed; the status names the chunk failed
// with the record's text (here without a bake, so the line resubmits the whole chain).
TEST_F(FarmCommand, AFailureRecordMakesTheChunkFailedWithItsText) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(runFlurry("farm slurm " + kClip + " --chunks 3 -o " + out.string()).status, 0);
  std::ofstream(out / "status" / "task_0001.failed") << "exit 2, job 7, log L: disk full\n";
  auto r = runFlurry("farm status " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("chunk 1    failed   frames 16:32"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exit 2, job 7, log L: disk full\n"), std::string::npos) << r.output;
}

// The plan's jobs run by hand (the commands its scripts run): everything done; then a chunk
// rendered again after the encode makes the clip out of date, and the status says to encode.
TEST_F(FarmCommand, AClipOlderThanAChunksFramesIsToBeEncodedAgain) {
  const fs::path out = dir_ / "out";
  const std::string o = out.string();
  ASSERT_EQ(
      runFlurry("farm slurm " + kClip + " --chunks 2 -o " + o + " --width 64 --height 36").status,
      0);
  ASSERT_EQ(runFlurry("bake " + kClip + " --every 1 -o " + o + "/bake -q").status, 0);
  for (const char* range : {"0:24", "24:48"})
    ASSERT_EQ(runFlurry("render " + kClip + " --frame-range " + range + " --from " + o +
                        "/bake --frames " + o + "/frames -q --width 64 --height 36")
                  .status,
              0);
  ASSERT_EQ(
      runFlurry("encode " + o + "/frames/frame_%05d.png -o " + o + "/clip.mp4 --fps 30 -q").status,
      0);
  auto r = runFlurry("farm status " + o);
  EXPECT_EQ(r.status, 0) << r.output;
  const fs::path record = out / "frames" / "chunk_24_48.json";
  fs::last_write_time(record, fs::last_write_time(out / "clip.mp4") + std::chrono::seconds(10));
  r = runFlurry("farm status " + o);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("older than chunk 1's frames: encode again"), std::string::npos)
      << r.output;
}

TEST_F(FarmCommand, GatherRefusesWhileARunHasNoResults) {
  std::ofstream(dir_ / "sweep.toml") << "scenes = [\"" << FLURRY_SOURCE_DIR
                                     << "/scenes/oscillator.toml\"]\nmethods = [\"rk4\"]\n"
                                        "dts = [0.01, 0.02]\n";
  const fs::path out = dir_ / "o";
  ASSERT_EQ(
      runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " + out.string())
          .status,
      0);
  auto r = runFlurry("farm gather " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("runs 0-1 have no accuracy.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--array=0-1 "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
}

TEST_F(FarmCommand, MoreChunksThanFramesAreRefused) {
  auto r = runFlurry("farm slurm " + kClip + " --chunks 49 -o " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("more than the clip's 48 frames"), std::string::npos) << r.output;
}

TEST_F(FarmCommand, ASweepKeyThatIsUnknownIsNamedWithItsPlace) {
  std::ofstream(dir_ / "sweep.toml") << "scenes = [\"" << FLURRY_SOURCE_DIR
                                     << "/scenes/oscillator.toml\"]\nmethods = [\"rk4\"]\n"
                                        "dts = [0.01]\nseed = [1]\n";
  auto r = runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " +
                     (dir_ / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("sweep.toml:4:1: unknown key 'seed' (did you mean 'seeds'?)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "farm.json"));
}

TEST_F(FarmCommand, ASweepIsOneTaskAPointOfTheGrid) {
  std::ofstream(dir_ / "sweep.toml") << "scenes = [\"" << FLURRY_SOURCE_DIR
                                     << "/scenes/oscillator.toml\"]\nmethods = [\"rk4\", "
                                        "\"euler\"]\ndts = [0.01, 0.02, 0.04]\nseeds = [1, 2]\n";
  const fs::path out = dir_ / "o";
  auto r = runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " +
                     out.string() + " --throttle 3");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("--array=0-11%3"), std::string::npos) << r.output;
  auto plan = flurry::farm::readFarmJson(out.string());
  ASSERT_TRUE(plan) << plan.error().text();
  ASSERT_EQ(plan->tasks.size(), 12u);  // 1 scene x 2 methods x 3 dts x 2 seeds
  EXPECT_EQ(plan->tasks[11].method, "euler");
  EXPECT_EQ(plan->tasks[11].dt, 0.04);
  EXPECT_EQ(plan->tasks[11].seed, 2);
}

// Issue 29: an empty list in farm.json crashed the status (chunks.front()) and let gather exit 0
// with an empty sweep.csv and a matplotlib traceback. Both are exit 2, naming the file.
TEST_F(FarmCommand, AnEmptyChunkOrTaskListIsExitTwoNamingThePlan) {
  const fs::path clip = dir_ / "clip", sweep = dir_ / "sweep";
  ASSERT_EQ(runFlurry("farm slurm " + kClip + " --chunks 3 -o " + clip.string()).status, 0);
  const std::string json = readText(clip / "farm.json");
  std::ofstream(clip / "farm.json")
      << json.substr(0, json.find("\"chunks\": [") + 11) + json.substr(json.find("\n  ],"));
  auto r = runFlurry("farm status " + clip.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((clip / "farm.json").string() + ": 'chunks' holds 0 chunks"),
            std::string::npos)
      << r.output;
  writeSweep(dir_ / "sweep.toml", "dts = [0.01]\n");
  ASSERT_EQ(
      runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " + sweep.string())
          .status,
      0);
  const std::string plan = readText(sweep / "farm.json");
  std::ofstream(sweep / "farm.json")
      << plan.substr(0, plan.find("\"tasks\": [") + 10) + plan.substr(plan.find("\n  ],"));
  for (const char* command : {"farm gather ", "farm status "}) {
    r = runFlurry(command + sweep.string());
    EXPECT_EQ(r.status, 2) << command << r.output;
    EXPECT_NE(r.output.find((sweep / "farm.json").string() + ": 'tasks' holds 0 runs"),
              std::string::npos)
        << r.output;
  }
  EXPECT_FALSE(fs::exists(sweep / "sweep.csv"));
}

// Each field of a clip's plan is checked against what it vouches for; every edit below was
// accepted before (the status ran on, exit 1) and is now exit 2 naming the field.
TEST_F(FarmCommand, EveryFieldOfAClipsPlanIsCheckedAgainstWhatItVouchesFor) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(runFlurry("farm slurm " + kClip + " --chunks 3 -o " + out.string()).status, 0);
  const std::string good = readText(out / "farm.json");
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> edits = {
      {{"\"first\": 16", "\"first\": 10"}, "chunks[1]: starts at frame 10, not at 16"},
      {{"\"last\": 48", "\"last\": 40"},
       "chunks[2]: the last chunk ends at frame 40, not at the clip's 48"},
      {{"\"index\": 2", "\"index\": 7"}, "chunks[2]: 'index' is 7, not a whole number from 2"},
      {{"\"throttle\": 0", "\"throttle\": -3"}, "'throttle' is -3, not a whole number from 0"},
      {{"\"frames\": 48", "\"frames\": 48.5"}, "'frames' is 48.5, not a whole number from 1"},
      {{"\"fps\": 30", "\"fps\": 1e999"}, "'fps' is inf, not a number > 0"},
      {{"\"kind\": \"clip\"", "\"kind\": \"clap\""}, "'kind' is \"clap\", not \"clip\""},
      {{"\"version\": 1", "\"version\": 2"}, "'version' is 2, not a whole number from 1 to 1"},
      {{"\"width\": 0", "\"width\": 1e6"}, "'width' is 1e+06, not a whole number from 0"},
      {{"\"seed\": -1", "\"seed\": -2"}, "'seed' is -2, not a whole number from -1"},
      {{"\"partition\": \"\"", "\"partition\": \"a#b\""}, "'partition' a#b: '#' cannot be"},
  };
  for (const auto& [edit, message] : edits) {
    std::ofstream(out / "farm.json") << replaced(good, edit.first, edit.second);
    auto r = runFlurry("farm status " + out.string());
    EXPECT_EQ(r.status, 2) << edit.second << ": " << r.output;
    EXPECT_NE(r.output.find((out / "farm.json").string() + ": " + message), std::string::npos)
        << edit.second << ": " << r.output;
  }
}

// A sweep's runs: the folder of each is its own under OUT (gather reads it), the method and
// seed ones bench takes.
TEST_F(FarmCommand, EveryFieldOfASweepsRunIsCheckedAgainstWhatItVouchesFor) {
  writeSweep(dir_ / "sweep.toml", "dts = [0.01]\n");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(
      runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " + out.string())
          .status,
      0);
  const std::string good = readText(out / "farm.json");
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> edits = {
      {{"\"sweep/task_0000\"", "\"../../x\""}, "tasks[0]: 'dir' ../../x is not the run's folder"},
      {{"\"rk4\"", "\"rk5\""}, "tasks[0]: 'method' rk5 is no integrator"},
      {{"\"seed\": 0", "\"seed\": -1"}, "tasks[0]: 'seed' is -1, not a whole number from 0"},
      {{"\"dt\": 0.01", "\"dt\": 0"}, "tasks[0]: 'dt' is 0, not a number > 0"},
      {{"\"until\": 0", "\"until\": -1"}, "'until' is -1, not a number >= 0"},
  };
  for (const auto& [edit, message] : edits) {
    std::ofstream(out / "farm.json") << replaced(good, edit.first, edit.second);
    auto r = runFlurry("farm gather " + out.string());
    EXPECT_EQ(r.status, 2) << edit.second << ": " << r.output;
    EXPECT_NE(r.output.find((out / "farm.json").string() + ": " + message), std::string::npos)
        << edit.second << ": " << r.output;
  }
}

// Issue 29: sbatch reads an unquoted '#' on an #SBATCH line as a comment and '\' as an escape:
// with -o s#1 the logs went outside OUT, with s\2 the bake failed before its script ran. They,
// and the other characters an #SBATCH line cannot carry, are refused, and nothing is written.
TEST_F(FarmCommand, TextAnSbatchLineCannotCarryIsRefusedNamingTheCharacter) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"-o '" + (dir_ / "s#1").string() + "'", "s#1: '#' cannot be in a script's #SBATCH line"},
      {"-o '" + (dir_ / "s\\2").string() + "'", "s\\2: '\\' cannot be in a script's #SBATCH"},
      {"-o '" + (dir_ / "s\n3").string() + "'", "s\\x0a3: \\x0a cannot be in"},
      {"-o " + (dir_ / "o").string() + " --partition 'a#b'", "--partition a#b: '#' cannot be"},
      {"-o " + (dir_ / "o").string() + " --time '1\\0'", "--time 1\\0: '\\' cannot be"},
      {"-o " + (dir_ / "o").string() + " --time \"$(printf '1\\t')\"", "--time 1\\x09: \\x09"},
  };
  for (const auto& [args, message] : cases) {
    auto r = runFlurry("farm slurm " + kClip + " --chunks 2 " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
  }
  // A seed farm.json (JSON doubles) could not keep: written, then refused by every status.
  auto r = runFlurry("farm slurm " + kClip + " --chunks 2 -o " + (dir_ / "o").string() +
                     " --seed 9007199254740993");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--seed 9007199254740993 is past 2^53"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir_));  // no OUT was made, no script, no farm.json
}

// Issue 29: without 'seeds' every run was given --seed -1, which bench accuracy refuses. The
// runs take each scene's own seed (docs/farm.md), written into the plan and the script.
TEST_F(FarmCommand, ASweepWithoutSeedsRunsEachScenesOwnSeed) {
  std::ofstream(dir_ / "seeded.toml")
      << replaced(readText(std::string(FLURRY_SOURCE_DIR) + "/scenes/oscillator.toml"),
                  "duration = 100.0", "duration = 2.0\nseed = 42");
  writeSweep(dir_ / "sweep.toml", "dts = [0.01, 0.02]\n", (dir_ / "seeded.toml").string());
  const fs::path out = dir_ / "out";
  auto r =
      runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto plan = flurry::farm::readFarmJson(out.string());
  ASSERT_TRUE(plan) << plan.error().text();
  ASSERT_EQ(plan->tasks.size(), 2u);
  for (const auto& t : plan->tasks) EXPECT_EQ(t.seed, 42);
  const std::string script = readText(out / "sweep.sbatch");
  EXPECT_NE(script.find("dt=0.02 seed=42 dir="), std::string::npos) << script;
  EXPECT_EQ(script.find("seed=-1"), std::string::npos) << script;
}

// Issue 29: bench accuracy's reference solver refuses colliders and emitters; a sweep of such a
// scene was submitted and every run failed. It is refused at plan time, naming scene and why.
TEST_F(FarmCommand, ASweepSceneBenchAccuracyRefusesIsRefusedAtPlanTime) {
  const std::string fireworks = std::string(FLURRY_SOURCE_DIR) + "/scenes/fireworks.toml";
  for (const auto& [scene, why] :
       {std::pair{kClip, "[[collider]] tables"}, std::pair{fireworks, "[[emitter]] tables"}}) {
    writeSweep(dir_ / "sweep.toml", "dts = [0.01]\n", scene);
    auto r = runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " +
                       (dir_ / "o").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("sweep.toml:1:11: scene " + scene + " has " + why), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "o"));
  }
}

// A run of no step, or of more than one run takes (1e9 steps), is refused with its figures at
// the dt's place; so is a seed that farm.json (JSON doubles) could not keep.
TEST_F(FarmCommand, ASweepsStepCountsAndSeedsAreCheckedWithTheirFigures) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"dts = [1e-300]\n",
       "sweep.toml:3:8: duration / dt = 100 s / 1e-300 s = 1e+302 steps, "
       "more than one run takes (1e+09)"},
      {"dts = [0.01]\nuntil = 1e300\n",
       "sweep.toml:3:8: until / dt = 1e+300 s / 0.01 s = 1e+302 steps, more than one run takes"},
      {"dts = [0.01, 1000]\n",
       "sweep.toml:3:14: duration / dt = 100 s / 1000 s = 0.1 steps, "
       "less than one step; give a smaller dt or a longer duration"},
      {"dts = [0.01]\nseeds = [9007199254740993]\n",
       "sweep.toml:4:10: 'seeds' holds whole "
       "numbers from 0 to 2^53"},
  };
  for (const auto& [rest, message] : cases) {
    writeSweep(dir_ / "sweep.toml", rest);
    auto r = runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " +
                       (dir_ / "o").string());
    EXPECT_EQ(r.status, 2) << rest << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << rest << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "o"));
  }
}

// Issue 29: a folder given as the sweep file said "missing key 'scenes'", a FIFO hung. Every
// input of the farm is checked by stat() before it is opened.
TEST_F(FarmCommand, AFolderOrAFifoIsRefusedAsNoSweepFileOrPlanAndNeverHangs) {
  fs::create_directories(dir_ / "folder");
  ASSERT_EQ(mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  for (const auto& [input, message] : {std::pair{"folder", "folder: is a folder, not a sweep file"},
                                       std::pair{"fifo", "fifo: is a FIFO (named pipe), not a"}}) {
    auto r = runFlurryWithin20s("farm slurm --sweep " + (dir_ / input).string() + " -o " +
                                (dir_ / "o").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
  const fs::path out = dir_ / "out";
  ASSERT_EQ(runFlurry("farm slurm " + kClip + " --chunks 2 -o " + out.string()).status, 0);
  ASSERT_EQ(mkfifo((out / "status" / "bake.failed").c_str(), 0600), 0);
  auto r = runFlurryWithin20s("farm status " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;  // not 124: the record is told, never opened
  EXPECT_NE(r.output.find("bake.failed: is a FIFO (named pipe), not a failure record"),
            std::string::npos)
      << r.output;
  fs::remove(out / "farm.json");
  ASSERT_EQ(mkfifo((out / "farm.json").c_str(), 0600), 0);
  r = runFlurryWithin20s("farm status " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("farm.json: is a FIFO (named pipe), not a plan"), std::string::npos)
      << r.output;
  fs::remove(out / "farm.json");
  fs::create_directories(out / "farm.json");
  r = runFlurry("farm status " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("farm.json: is a folder, not a plan"), std::string::npos) << r.output;
}

// A run whose accuracy.csv is there but holds no result (a header only) is not gathered into
// an empty sweep.csv: gather names it and exits 1, as for a missing one.
TEST_F(FarmCommand, GatherRefusesARunWhoseCsvHoldsNoResults) {
  writeSweep(dir_ / "sweep.toml", "dts = [0.01]\n");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(
      runFlurry("farm slurm --sweep " + (dir_ / "sweep.toml").string() + " -o " + out.string())
          .status,
      0);
  fs::create_directories(out / "sweep" / "task_0000");
  std::ofstream(out / "sweep" / "task_0000" / "accuracy.csv") << "method,dt,steps\n";
  auto r = runFlurry("farm gather " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("runs 0 have no accuracy.csv (or one without results)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
}

}  // namespace
