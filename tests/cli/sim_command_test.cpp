// `flurry sim` end to end: outputs, exit codes, and nothing left half-written.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/run_flurry.h"
#include "support/temp_dir.h"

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

TEST_F(SimCommand, UnwritableDumpExitsTwo) {
  Result r = flurry("sim " + kScenes + "seed_projectile.toml --dump /nonexistent/dir/p.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
}

TEST_F(SimCommand, BlowUpExitsThreeNamingStepAndParticleAndLeavesNoDump) {
  // A stiff spring (w = 100 rad/s) with explicit Euler at dt = 0.1: energy x1e2 per step.
  fs::path scene = write("stiff.toml", R"(dimension = 2
duration = 100
dt = 0.1
method = "euler"
pinned = [0]
[[particle]]
position = [0, 0]
[[particle]]
position = [1, 0]
[[spring]]
a = 0
b = 1
stiffness = 10000
rest = 0.5
)");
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
