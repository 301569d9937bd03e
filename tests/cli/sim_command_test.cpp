// `flurry sim` end to end: outputs, exit codes, and nothing left half-written.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/run_flurry.h"
#include "support/temp_dir.h"
#include "support/tiny_scenes.h"

namespace {

namespace fs = std::filesystem;

using flurry::test::Result;

Result flurry(const std::string& args) {
  return flurry::test::runFlurry(args);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SimCommand : public flurry::test::TempDirTest {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // Nothing but the files named may exist in the folder (no temporaries left behind).
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  }
};

const std::string kScenes = std::string(FLURRY_SOURCE_DIR) + "/scenes/";

TEST_F(SimCommand, ProjectileDumpIsTheLectureAnswer) {
  fs::path csv = dir_ / "p.csv";
  Result r = flurry("sim " + kScenes + "seed_projectile.toml --dump " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read(csv),
            "step,time,id,x,y,z,vx,vy,vz\n"
            "0,0,0,-2,0,0,0,3,0\n"
            "1,0.5,0,-2,1.5,0,0,0.5,0\n"
            "2,1,0,-2,1.75,0,0,-2,0\n");
}

TEST_F(SimCommand, OverridesAndEveryPickTheDumpedSteps) {
  fs::path csv = dir_ / "p.csv";
  Result r = flurry("sim " + kScenes +
                    "seed_projectile.toml --method rk4 --dt 0.1 --until 1 --every 4 --dump " +
                    csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::string text = read(csv);
  // steps 0, 4, 8 and the last (10); rk4 is exact for constant gravity: y(1) = 3 - 2.5 = 0.5
  EXPECT_NE(text.find("\n0,0,0,"), std::string::npos);
  EXPECT_NE(text.find("\n4,0.40000000000000002,0,"), std::string::npos) << text;
  EXPECT_NE(text.find("\n8,"), std::string::npos);
  EXPECT_NE(text.find("\n10,1,0,-2,0.5"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
}

TEST_F(SimCommand, BadSceneExitsTwoWithLocationAndWritesNothing) {
  fs::path scene = write("bad.toml", "dimension = 2\n[[particle]]\nposition = [0, 0]\nmas = 2\n");
  Result r = flurry("sim " + scene.string() + " --dump " + (dir_ / "out.csv").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(scene.string() + ":4:1: unknown key 'mas'"), std::string::npos)
      << r.output;
  EXPECT_EQ(files(), std::vector<std::string>{"bad.toml"});
}

TEST_F(SimCommand, MissingSceneAndUnknownOptionsExitTwo) {
  EXPECT_EQ(flurry("sim " + (dir_ / "none.toml").string()).status, 2);
  Result r = flurry("sim " + kScenes + "seed_projectile.toml --method leapfrog");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("valid: euler, symplectic_euler, midpoint, rk4, verlet, implicit_euler"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(flurry("sim " + kScenes + "seed_projectile.toml --bogus").status, 2);
  EXPECT_EQ(flurry("sim " + kScenes + "seed_projectile.toml --dt -1").status, 2);
  EXPECT_EQ(flurry("frobnicate").status, 2);
}

TEST_F(SimCommand, ADumpNamedAsAnotherFormatIsRefused) {
  Result r = flurry("sim " + kScenes + "seed_projectile.toml --dump " + (dir_ / "p.json").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("p.json: writes CSV; give a name ending in .csv"), std::string::npos)
      << r.output;
  EXPECT_TRUE(files().empty());
}

TEST_F(SimCommand, UnwritableDumpExitsTwo) {
  Result r = flurry("sim " + kScenes + "seed_projectile.toml --dump /nonexistent/dir/p.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
}

TEST_F(SimCommand, BlowUpExitsThreeNamingStepAndParticleAndLeavesNoDump) {
  fs::path scene = write("stiff.toml", flurry::test::kBlowUp);
  Result r = flurry("sim " + scene.string() + " --dump " + (dir_ / "out.csv").string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("numerical blow-up at step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("smaller dt"), std::string::npos) << r.output;
  EXPECT_EQ(files(), std::vector<std::string>{"stiff.toml"});
  // The same scene is stable with implicit Euler.
  EXPECT_EQ(flurry("sim " + scene.string() + " --method implicit_euler -q").status, 0);
}

TEST_F(SimCommand, HelpListsEveryOptionWithItsDefault) {
  Result r = flurry("sim --help");
  EXPECT_EQ(r.status, 0);
  for (const char* option :
       {"--method", "--dt", "--steps", "--until", "--every", "--dump", "--quiet"})
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  EXPECT_NE(r.output.find("--every INT:POSITIVE=1"), std::string::npos) << r.output;
  Result top = flurry("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.output.find("sim"), std::string::npos);
}

}  // namespace

namespace {

// "state hash 0123456789abcdef" from flurry sim's summary line.
std::string hashIn(const std::string& output) {
  const auto at = output.find("state hash ");
  return at == std::string::npos ? "" : output.substr(at + 11, 16);
}

TEST_F(SimCommand, SaveThenLoadStateContinuesAsOneRun) {
  const std::string ck = (dir_ / "cloth.ck").string();
  for (const char* threads : {"1", "2"}) {
    const std::string scene = kScenes + "cloth.toml --threads " + threads;
    Result whole = flurry("sim " + scene + " --until 0.5");
    ASSERT_EQ(whole.status, 0) << whole.output;
    Result first = flurry("sim " + scene + " --until 0.25 --save-state " + ck);
    ASSERT_EQ(first.status, 0) << first.output;
    const fs::path dump = dir_ / "rest.csv";
    Result rest = flurry("sim " + scene + " --load-state " + ck + " --until 0.5 --dump " +
                         dump.string() + " --every 1000");
    ASSERT_EQ(rest.status, 0) << rest.output;
    EXPECT_EQ(hashIn(rest.output), hashIn(whole.output)) << rest.output;
    EXPECT_NE(hashIn(whole.output), "");
    EXPECT_NE(rest.output.find("15 steps"), std::string::npos) << rest.output;  // 0.25 s on
    // The dump starts at the checkpoint's step (15), not at 0.
    const std::string csv = read(dump);
    EXPECT_EQ(csv.substr(0, csv.find('\n') + 4), "step,time,id,x,y,z,vx,vy,vz\n15,")
        << csv.substr(0, 80);
    EXPECT_EQ(csv.find("\n0,"), std::string::npos);
  }
  // --steps counts on from the checkpoint.
  Result more = flurry("sim " + kScenes + "cloth.toml --load-state " + ck + " --steps 15");
  EXPECT_EQ(hashIn(more.output),
            hashIn(flurry("sim " + kScenes + "cloth.toml --until 0.5").output));
}

TEST_F(SimCommand, ABadCheckpointExitsTwoSaysWhichAndWritesNothing) {
  const std::string ck = (dir_ / "a.ck").string();
  ASSERT_EQ(flurry("sim " + kScenes + "cloth.toml --until 0.1 --save-state " + ck).status, 0);
  std::string bytes = read(ck);
  auto writeBytes = [&](const std::string& name, const std::string& b) {
    std::ofstream(dir_ / name, std::ios::binary) << b;
    return (dir_ / name).string();
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = char(flipped[bytes.size() / 2] ^ 0x40);
  std::string version = bytes;
  version[8] = 7;
  const std::pair<std::string, std::string> cases[] = {
      {"sim " + kScenes + "pendulum_chain.toml --load-state " + ck, "another scene"},
      {"sim " + kScenes + "cloth.toml --dt 0.01 --load-state " + ck, "pass --dt"},
      {"sim " + kScenes + "cloth.toml --load-state " + writeBytes("t.ck", bytes.substr(0, 999)),
       "truncated"},
      {"sim " + kScenes + "cloth.toml --load-state " + writeBytes("f.ck", flipped), "corrupted"},
      {"sim " + kScenes + "cloth.toml --load-state " + writeBytes("v.ck", version),
       "format version 7"},
      {"sim " + kScenes + "cloth.toml --load-state " + writeBytes("n.ck", "not one"),
       "not a flurry checkpoint"},
      {"sim " + kScenes + "cloth.toml --load-state " + (dir_ / "missing.ck").string(),
       "cannot read"},
      {"sim " + kScenes + "cloth.toml --load-state " + ck + " --until 0.05",
       "before the checkpoint"},
  };
  const std::vector<std::string> before = files();
  for (const auto& [args, says] : cases) {
    Result r = flurry(args + " --dump " + (dir_ / "out.csv").string() + " --save-state " +
                      (dir_ / "out.ck").string());
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(files(), before) << args;  // no dump, no checkpoint, no temporary
  }
}

}  // namespace

namespace {

// One particle, method = "auto" on line 4 (column 10 is its value).
const std::string kAutoParticle = R"(dimension = 2
duration = 1.0
dt = 0.5
method = "auto"
tolerance = 1e-3

[[particle]]
position = [-2, 0]
velocity = [0, 3]
mass = 1
)";

// An error found after loading that stems from a scene key names that key's line: here
// method = "auto" on a scene the accuracy study cannot follow (contact), found by the study.
TEST_F(SimCommand, AnErrorAfterLoadingNamesTheKeysLine) {
  const fs::path scene = write("auto.toml", kAutoParticle + R"(
[[collider]]
type = "plane"
point = [0, -1]
normal = [0, 1]
)");
  Result r = flurry("sim " + scene.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(scene.string() +
                          ":4:10: method = \"auto\" chooses by an accuracy study, which "
                          "cannot follow contact with a [[collider]]: give the method and dt"),
            std::string::npos)
      << r.output;
}

// `sim --dt` with method = "auto" is refused as render, bake and regress refuse it. It ran the
// study, chose a dt, and then replaced the choice with --dt without a word.
TEST_F(SimCommand, ADtWithTheAutoMethodIsRefusedAtTheMethodKey) {
  const fs::path scene = write("auto.toml", kAutoParticle);
  Result r = flurry("sim " + scene.string() + " --dt 0.01");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(scene.string() +
                          ":4:10: --dt with method = \"auto\" in the scene: give --method too"),
            std::string::npos)
      << r.output;
}

// Every input is checked to be a regular file of a plausible size before it is read: a FIFO with
// no writer hung the read (and Ctrl-C on it said "Interrupted system call"), /dev/zero was read
// until memory ran out, a 4 GiB sparse file that is no checkpoint took 108 s and 4.3 GB before
// its missing magic number was noticed.
TEST_F(SimCommand, InputsThatAreNoRegularFileOrTooLargeAreRefusedAtOnce) {
  const std::string fifo = (dir_ / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string scene = kScenes + "seed_projectile.toml";
  {
    std::ofstream sparse(dir_ / "sparse.ck");
    sparse.seekp((std::streamoff(1) << 32) - 1);  // 4 GiB, a hole but for the last byte
    sparse.put('x');
  }
  std::string huge = "FLURRYCK";
  huge.resize(1 << 20, '\0');  // a checkpoint's magic, then far more than this scene's state
  const std::string hugeCk = write("huge.ck", huge).string();
  const std::pair<std::string, std::string> cases[] = {
      {"sim " + fifo, fifo + ": is a FIFO (named pipe), not a scene file"},
      {"sim /dev/zero", "/dev/zero: is a character device, not a scene file"},
      {"sim " + dir_.string(), dir_.string() + ": is a folder, not a scene file"},
      {"sim " + scene + " --load-state " + fifo,
       fifo + ": is a FIFO (named pipe), not a checkpoint"},
      {"sim " + scene + " --load-state /dev/zero", "is a character device, not a checkpoint"},
      {"sim " + scene + " --load-state " + (dir_ / "sparse.ck").string(),
       "not a flurry checkpoint"},
      {"sim " + scene + " --load-state " + hugeCk, "1048576 bytes, where a checkpoint of this"},
  };
  for (const auto& [args, says] : cases) {
    const auto start = std::chrono::steady_clock::now();
    Result r = flurry(args + " -q");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << args << "\n" << r.output;
    // Not a timing goal: a guard against reading the 4 GiB (108 s) or waiting on the FIFO.
    EXPECT_LT(seconds, 20) << args;
  }
}

// An output may replace a regular file only. A rename over a FIFO, a device or a symbolic link
// made it a regular file: as root, `--save-state /dev/null` would have replaced /dev/null.
TEST_F(SimCommand, AnOutputThatExistsAndIsNoRegularFileIsRefusedAndKept) {
  const std::string fifo = (dir_ / "fifo.ck").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const fs::path link = dir_ / "null.csv";
  fs::create_symlink("/dev/null", link);
  const std::string scene = kScenes + "seed_projectile.toml";
  const std::pair<std::string, std::string> cases[] = {
      {"sim " + scene + " --save-state " + fifo, fifo + ": exists and is a FIFO (named pipe)"},
      {"sim " + scene + " --dump " + link.string(), "null.csv: exists and is a symbolic link"},
      {"sim " + scene + " --save-state " + dir_.string(), ": exists and is a folder"},
  };
  for (const auto& [args, says] : cases) {
    Result r = flurry(args + " -q");
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << args << "\n" << r.output;
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(files(), (std::vector<std::string>{"fifo.ck", "null.csv"}));
}

}  // namespace
