// `flurry regress` end to end: three scenes against goldens the suite just made, then the same
// suite with the physics or the drawing changed; updates, variants, corrupt goldens and the
// reports read back. Runs the built binary, which makes its own GL context.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "json/json.h"
#include "media/image.h"
#include "regress/golden.h"
#include "support/read_png.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A 3D cloud of sprites (jittered by the seed, pushed by turbulence), a 2D throw, and the
// shipped spring pair: three scenes, each a few hundred steps at most.
const char* kCloud = R"(dimension = 3
duration = 1.0
dt = 0.01
seed = 3
[[grid]]
origin = [-1, 0, -1]
spacing = [0.5, 0.5, 0.5]
counts = [5, 3, 5]
jitter = 0.05
mass = 0.01
[[force]]
type = "gravity"
[[force]]
type = "turbulence"
amplitude = 1.0
coupling = 0.02
[render]
background_top = [0.05, 0.07, 0.15]
background_bottom = [0.25, 0.28, 0.35]
[render.camera]
position = [0, 1.5, 4]
look_at = [0, 0.3, 0]
[render.points]
size = POINT_SIZE
color = [1, 1, 1, 0.8]
)";

const char* kThrow = R"(dimension = 2
duration = 1.0
dt = 0.05
[[particle]]
position = [-2, 0]
velocity = [1, 3]
[[force]]
type = "gravity"
acceleration = [0, -5]
[render.points]
size = 0.2
color = COLOR
)";

// The suite's exit code for regressions (docs/commands.md): apart from a bad suite's 2.
constexpr int kRegressed = 5;

class RegressCommand : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    writeScenes(0.12, "[0.8, 0.2, 0.1, 1]");
    writeSuite("");
  }
  void writeScenes(double pointSize, const std::string& color) {
    std::string cloud = kCloud, thrown = kThrow;
    cloud.replace(cloud.find("POINT_SIZE"), 10, std::to_string(pointSize));
    thrown.replace(thrown.find("COLOR"), 5, color);
    std::ofstream(dir_ / "cloud.toml") << cloud;
    std::ofstream(dir_ / "throw.toml") << thrown;
    const fs::path spring = fs::path(FLURRY_SOURCE_DIR) / "scenes" / "seed_spring_pair.toml";
    fs::copy_file(spring, dir_ / "spring.toml", fs::copy_options::overwrite_existing);
  }
  // `cloudExtra` goes into the cloud's case (an override, thresholds).
  void writeSuite(const std::string& cloudExtra, const std::string& throwExtra = "") {
    std::ofstream(dir_ / "suite.toml")
        << "[defaults]\nwidth = 96\nheight = 64\n"
           "[[case]]\nname = \"cloud\"\nscene = \"cloud.toml\"\ntimes = [0.5]\n"
        << cloudExtra << "\n[[case]]\nname = \"throw\"\nscene = \"throw.toml\"\nframes = [5, 15]\n"
        << throwExtra << "\n[[case]]\nname = \"spring\"\nscene = \"spring.toml\"\ntimes = [1]\n";
  }
  test::Result regress(const std::string& args = "") {
    return test::runFlurry("regress " + (dir_ / "suite.toml").string() + " --report " +
                           (dir_ / "report").string() + " " + args);
  }
  json::Value results() {
    auto doc = json::parse(read(dir_ / "report" / "results.json"), "results.json");
    EXPECT_TRUE(doc) << doc.error().text();
    return doc ? *doc : json::Value{};
  }
  // The verdict of frame `name` in results.json.
  std::string verdict(const std::string& name) {
    const json::Value doc = results();  // kept: a temporary would die before the loop body
    for (const json::Value& f : doc.find("frames")->array)
      if (f.find("name")->string == name) return f.find("verdict")->string;
    return "absent";
  }
  std::vector<std::string> temporaries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path());
    return out;
  }
  void makeGoldens() {
    const test::Result made = regress("--update=missing");
    ASSERT_EQ(made.status, 0) << made.output;
  }
  fs::path golden(const std::string& name) const { return dir_ / "golden" / name; }
};

TEST_F(RegressCommand, PassesAgainstGoldensItJustMade) {
  makeGoldens();
  for (const char* f : {"cloud.png", "cloud.json", "throw-f5.png", "throw-f15.json", "spring.png"})
    EXPECT_TRUE(fs::exists(golden(f))) << f;
  const test::Result r = regress();
  EXPECT_EQ(r.status, 0) << r.output;
  const json::Value doc = results();
  ASSERT_EQ(doc.find("frames")->array.size(), 4u);
  for (const json::Value& f : doc.find("frames")->array) {
    EXPECT_EQ(f.find("verdict")->string, "pass") << f.find("name")->string;
    EXPECT_EQ(f.find("metrics")->find("ssim")->number, 1.0);
  }
  // Progress as it goes: each scene's group done, with the time left (issue 31: a long suite
  // said nothing until its end); -q keeps quiet.
  EXPECT_NE(r.output.find("flurry regress: scene 1/"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" so far, ETA "), std::string::npos) << r.output;
  EXPECT_EQ(regress("-q").output.find("ETA"), std::string::npos);
  auto sidecar = parseSidecar(read(golden("throw-f15.json")), "throw-f15.json");
  ASSERT_TRUE(sidecar) << sidecar.error().text();
  EXPECT_EQ(sidecar->frame, 15);
  EXPECT_EQ(sidecar->width, 96);
  EXPECT_EQ(sidecar->glRenderer, doc.find("gl_renderer")->string);
  EXPECT_FALSE(sidecar->glVersion.empty());
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

TEST_F(RegressCommand, ChangedDtOrSeedIsPhysicsChanged) {
  makeGoldens();
  writeSuite("dt = 0.005");
  const test::Result r = regress();
  EXPECT_EQ(r.status, kRegressed) << r.output;
  EXPECT_EQ(verdict("cloud"), "physics changed");
  EXPECT_EQ(verdict("spring"), "pass");
  EXPECT_NE(r.output.find("physics changed"), std::string::npos) << r.output;
  writeSuite("seed = 4");
  EXPECT_EQ(regress().status, kRegressed);
  EXPECT_EQ(verdict("cloud"), "physics changed");
}

TEST_F(RegressCommand, ChangedPointSizeOrColourIsDrawingChanged) {
  makeGoldens();
  writeScenes(0.3, "[0.1, 0.2, 0.8, 1]");
  const test::Result r = regress();
  EXPECT_EQ(r.status, kRegressed) << r.output;
  EXPECT_EQ(verdict("cloud"), "drawing changed");
  EXPECT_EQ(verdict("throw-f5"), "drawing changed");
  EXPECT_EQ(verdict("spring"), "pass");
}

// A warning passes the suite (it was exit 1, failing most CI jobs, while junit.xml showed a
// pass); with --strict it fails it, with a code of its own.
TEST_F(RegressCommand, SmallChangeUnderFailIsAWarningExit0Or1WithStrict) {
  makeGoldens();
  writeScenes(0.12, "[0.82, 0.2, 0.1, 1]");  // ~5 8-bit steps of red: over warn, under fail
  const test::Result r = regress();
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(verdict("throw-f5"), "warning");
  const std::string xml = read(dir_ / "report" / "junit.xml");
  EXPECT_NE(xml.find("<property name=\"warning throw-f5\" value=\""), std::string::npos) << xml;
  const test::Result strict = regress("--strict");
  EXPECT_EQ(strict.status, 1) << strict.output;
  EXPECT_TRUE(results().find("strict")->boolean);
  EXPECT_NE(read(dir_ / "report" / "junit.xml").find("<failure type=\"warning\""),
            std::string::npos);
}

TEST_F(RegressCommand, UpdateMissingWritesOnlyTheMissing) {
  makeGoldens();
  writeScenes(0.3, "[0.8, 0.2, 0.1, 1]");  // the cloud's drawing changes
  const std::string cloud = read(golden("cloud.png")), spring = read(golden("spring.png"));
  fs::remove(golden("spring.png"));
  fs::remove(golden("spring.json"));
  const test::Result r = regress("--update=missing");
  EXPECT_EQ(r.status, kRegressed) << r.output;  // the cloud is still compared, and fails
  EXPECT_EQ(verdict("spring"), "updated");
  EXPECT_EQ(verdict("cloud"), "drawing changed");
  EXPECT_TRUE(read(golden("cloud.png")) == cloud);  // == : a failure must not print the PNGs
  EXPECT_TRUE(read(golden("spring.png")) == spring);
  EXPECT_TRUE(fs::exists(golden("spring.json")));
  EXPECT_EQ(regress("--update").status, 0);  // --update alone rewrites all
  EXPECT_FALSE(read(golden("cloud.png")) == cloud);
  EXPECT_EQ(regress().status, 0);
}

TEST_F(RegressCommand, MissingGoldenFailsAndSaysHowToWriteIt) {
  const test::Result r = regress();
  EXPECT_EQ(r.status, kRegressed) << r.output;
  EXPECT_EQ(verdict("cloud"), "missing golden");
  EXPECT_NE(r.output.find("--update=missing"), std::string::npos) << r.output;
}

TEST_F(RegressCommand, CorruptGoldenIsExit4NamingIt) {
  makeGoldens();
  std::ofstream(golden("spring.png"), std::ios::trunc) << "not a png";
  const test::Result r = regress();
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("case 'spring' could not run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("spring.png"), std::string::npos) << r.output;
  EXPECT_EQ(verdict("spring"), "could not run");
  EXPECT_EQ(verdict("cloud"), "pass");  // the other cases still ran
}

TEST_F(RegressCommand, SceneThatCannotLoadIsExit4NamingTheCase) {
  makeGoldens();
  std::ofstream(dir_ / "throw.toml", std::ios::trunc) << "dimension = 5\n";
  const test::Result r = regress();
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("case 'throw' could not run"), std::string::npos) << r.output;
}

// A case of the cloud's group (same scene and size) asks for a frame past the clip: it alone
// cannot run; the cloud is still drawn from the group's one simulation.
TEST_F(RegressCommand, FramePastTheClipStopsOnlyItsCase) {
  makeGoldens();
  std::ofstream(dir_ / "suite.toml", std::ios::app)
      << "[[case]]\nname = \"late\"\nscene = \"cloud.toml\"\ntimes = [5]\n";
  const test::Result r = regress();
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("case 'late' could not run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("past the clip's last frame, 29"), std::string::npos) << r.output;
  EXPECT_EQ(verdict("late"), "could not run");
  EXPECT_EQ(verdict("cloud"), "pass");
}

TEST_F(RegressCommand, RenderersVariantIsPreferred) {
  makeGoldens();
  const std::string slug = rendererSlug(results().find("gl_renderer")->string);
  fs::copy_file(golden("spring.png"), golden("spring." + slug + ".png"));
  fs::copy_file(golden("spring.json"), golden("spring." + slug + ".json"));
  fs::copy_file(golden("cloud.png"), golden("spring.png"), fs::copy_options::overwrite_existing);
  const test::Result r = regress();
  EXPECT_EQ(r.status, 0) << r.output;  // the base golden is wrong, the variant right
  const json::Value doc = results();
  for (const json::Value& f : doc.find("frames")->array) {
    if (f.find("name")->string == "spring") {
      EXPECT_EQ(f.find("golden")->string, golden("spring." + slug + ".png").string());
    }
  }
}

TEST_F(RegressCommand, FilterRunsTheMatchingCases) {
  makeGoldens();
  EXPECT_EQ(regress("--filter 'sp*'").status, 0);
  EXPECT_EQ(results().find("frames")->array.size(), 1u);
  const test::Result none = regress("--filter 'zz*'");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.output.find("matches none"), std::string::npos) << none.output;
}

TEST_F(RegressCommand, BadSuiteIsExit2WithFileLineColumn) {
  std::ofstream(dir_ / "suite.toml", std::ios::trunc)
      << "[[case]]\nname = \"a\"\nscene = \"cloud.toml\"\ntimes = [0.5]\nwidht = 3\n";
  const test::Result r = regress();
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("suite.toml:5:1: unknown key 'widht'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "report" / "results.json"));
}

// Ctrl-C 3 s in, while a storm of 2e6 particles simulates (8 s of it in a release build on 2
// cores; snow's 18 s took under a second on a quiet machine, and under ASan a 1 s interrupt
// could land before main had caught it): exit 130, the goldens written so far are whole pairs,
// no report of half the suite and no temporary anywhere.
TEST_F(RegressCommand, CtrlCLeavesWholeGoldensAndNoReport) {
  std::ofstream(dir_ / "storm.toml")
      << "dimension = 3\nduration = 20.0\ndt = 0.0333333333333333\n[[emitter]]\nrate = 200000\n"
         "lifetime = 10.0\nbox_min = [-5, 0, -5]\nbox_max = [5, 5, 5]\n[[force]]\n"
         "type = \"gravity\"\n"
         // A camera: without one the clip is simulated once more first, to frame it.
         "[render.camera]\nposition = [0, 2, 20]\nlook_at = [0, 2, 0]\n";
  std::ofstream(dir_ / "suite.toml", std::ios::app)
      << "[[case]]\nname = \"storm\"\nscene = \"storm.toml\"\ntimes = [19.9]\n";
  const test::Result r = test::runFlurry("regress " + (dir_ / "suite.toml").string() +
                                             " --update=all --report " + (dir_ / "report").string(),
                                         "timeout --foreground --preserve-status -s INT 3");
  // --foreground: one SIGINT. Without it timeout signals the child and then its whole process
  // group, and a second SIGINT arriving after the handler ran is flurry's "stop now": it died
  // of the signal (status 130, no message) under load: twice on 2026-12-16, plain and ASan.
  EXPECT_EQ(r.status, 130) << r.output;
  EXPECT_NE(r.output.find("interrupted after"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "report" / "results.json"));
  EXPECT_FALSE(fs::exists(golden("storm.png")));
  std::error_code ec;  // every golden written is a whole pair: a PNG with its sidecar
  for (const auto& e : fs::directory_iterator(dir_ / "golden", ec)) {
    const bool png = e.path().extension() == ".png";
    EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(png ? ".json" : ".png")))
        << e.path();
  }
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

TEST_F(RegressCommand, UnwritableReportIsExit2BeforeAnythingRuns) {
  std::ofstream(dir_ / "file") << "x";
  const test::Result r =
      test::runFlurry("regress " + (dir_ / "suite.toml").string() + " --update=all --report " +
                      (dir_ / "file" / "r").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("choose a writable --report DIR"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "golden"));  // nothing was written
}

TEST_F(RegressCommand, ReportsListFailuresFirstWithTheirImages) {
  makeGoldens();
  writeScenes(0.12, "[0.1, 0.2, 0.8, 1]");  // the throw's two frames fail
  EXPECT_EQ(regress().status, kRegressed);
  const std::string page = read(dir_ / "report" / "report.html");
  const std::regex row("<tr class=\"[a-z]+\" data-verdict=\"([a-z ]+)\"><td[^>]*><b>([a-z0-9-]+)<");
  std::vector<std::string> order;
  for (std::sregex_iterator it(page.begin(), page.end(), row), end; it != end; ++it)
    order.push_back((*it)[2].str() + ":" + (*it)[1].str());
  EXPECT_EQ(order,
            (std::vector<std::string>{"throw-f5:drawing changed", "throw-f15:drawing changed",
                                      "cloud:pass", "spring:pass"}));
  for (const char* f : {"throw-f5.new.png", "throw-f5.golden.png", "throw-f5.diff.png"})
    EXPECT_TRUE(fs::exists(dir_ / "report" / f)) << f;
  const std::string xml = read(dir_ / "report" / "junit.xml");
  EXPECT_NE(xml.find("<testsuite name=\"throw\" package=\"suite\" id=\"0\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("tests=\"2\" failures=\"2\" errors=\"0\""), std::string::npos) << xml;
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

// --jobs 3 simulates the three scenes at once on threads of their own and draws them in order:
// the goldens it writes are --jobs 1's byte for byte, and the verdicts the same.
TEST_F(RegressCommand, JobsWriteTheSameGoldensAndVerdicts) {
  makeGoldens();
  std::map<std::string, std::string> one;
  for (const auto& e : fs::directory_iterator(dir_ / "golden"))
    one[e.path().filename().string()] = read(e.path());
  ASSERT_EQ(one.size(), 8u);  // 4 frames: a PNG and a sidecar each
  const test::Result made = regress("--jobs 3 --update=all");
  ASSERT_EQ(made.status, 0) << made.output;
  for (const auto& [name, bytes] : one) EXPECT_EQ(read(golden(name)), bytes) << name;
  writeScenes(0.12, "[0.1, 0.2, 0.8, 1]");  // the throw's two frames fail
  EXPECT_EQ(regress("--jobs 3").status, kRegressed);
  EXPECT_EQ(verdict("throw-f5"), "drawing changed");
  EXPECT_EQ(verdict("cloud"), "pass");
  EXPECT_EQ(verdict("spring"), "pass");
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
}

// A case's times and dt are checked against its scene's clip as `flurry render` checks --at and
// --dt (cli/validators.h), at the value's line and column (issue 29): times = [1e300] once
// wrapped to frame -9223372036854775808 and dt = 1e-300 drew frame 0 as frame 1, both written
// as goldens with exit 0. Each case alone cannot run; no golden is written for it.
TEST_F(RegressCommand, ACasesTimesAndDtAreCheckedAsRenderChecksThem) {
  std::ofstream(dir_ / "suite.toml", std::ios::app)
      << "[[case]]\nname = \"far\"\nscene = \"cloud.toml\"\ntimes = [0.5, 1e300]\n"
         "[[case]]\nname = \"fine\"\nscene = \"throw.toml\"\nframes = [1]\ndt = 1e-300\n";
  const test::Result r = regress("--update=missing");
  EXPECT_EQ(r.status, 4) << r.output;
  const std::string suite = (dir_ / "suite.toml").string();
  EXPECT_NE(r.output.find(suite + ":21:15: case 'far': time 1e+300 s is past the clip's last "
                                  "frame, 29 (at "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(suite + ":26:6: case 'fine': 'dt' duration / dt = 1 s / 1e-300 s = "
                                  "1e+300 steps, more than one run takes (1e+09)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(verdict("far"), "could not run");
  EXPECT_EQ(verdict("fine"), "could not run");
  EXPECT_EQ(verdict("cloud"), "updated");  // the group's other case still ran
  for (const auto& e : fs::directory_iterator(dir_ / "golden")) {
    EXPECT_NE(e.path().filename().string().rfind("far", 0), 0u) << e.path();
    EXPECT_NE(e.path().filename().string().rfind("fine", 0), 0u) << e.path();
  }
}

// Every field of a golden's sidecar is checked against what it vouches for (issue 29): its
// frame and size whole numbers in range, the frame the one the case draws, the size its PNG's,
// the hash 16 hex digits. Each edit makes the frame one that could not run, naming the field.
TEST_F(RegressCommand, ASidecarsFieldsAreCheckedAgainstTheFrameAndThePng) {
  makeGoldens();
  const std::string good = read(golden("spring.json"));
  const std::regex frameField("\"frame\": ([0-9]+)");
  std::smatch frame;
  ASSERT_TRUE(std::regex_search(good, frame, frameField)) << good;
  const std::string other = std::to_string(std::stoll(frame[1].str()) + 1);
  const std::string hash = good.substr(good.find("\"state_hash\": \"") + 15, 16);
  const struct {
    std::string from, to, why;
  } edits[] = {
      {frame[0].str(), "\"frame\": -9223372036854775808", "'frame' must be a whole number 0 to"},
      {frame[0].str(), "\"frame\": 1e300", "'frame' must be a whole number 0 to"},
      {frame[0].str(), "\"frame\": 2.5", "'frame' must be a whole number 0 to"},
      {frame[0].str(), "\"frame\": " + other,
       "the golden is of frame " + other + ", this case draws frame " + frame[1].str()},
      {"\"width\": 96", "\"width\": 97", "its golden is 97x64, where"},
      {"\"width\": 96", "\"width\": 1e300", "'width' must be a whole number 1 to 16384"},
      {"\"height\": 64", "\"height\": 0", "'height' must be a whole number 1 to 16384"},
      {hash, hash + "0", "'state_hash' is not 16 hex digits"},
      {"\"time\": ", "\"time\": -", "'time' must be a number 0 to"},
  };
  for (const auto& e : edits) {
    std::string text = good;
    text.replace(text.find(e.from), e.from.size(), e.to);
    std::ofstream(golden("spring.json"), std::ios::trunc) << text;
    const test::Result r = regress();
    EXPECT_EQ(r.status, 4) << e.to << ": " << r.output;
    EXPECT_NE(r.output.find("spring.json"), std::string::npos) << e.to << ": " << r.output;
    EXPECT_NE(r.output.find(e.why), std::string::npos) << e.to << ": " << r.output;
    EXPECT_EQ(verdict("spring"), "could not run") << e.to;
    EXPECT_EQ(verdict("cloud"), "pass") << e.to;
  }
}

// Two runs into one --report folder at once (issue 29): the folder is locked (flock on its
// .flurry-regress.lock) by the run that gets it first, and the other is refused at once with
// exit 2, before it writes anything there; so the report is one run's verdicts with that run's
// images. Before, both exited 0 and the report showed one suite's verdicts with the other's
// images. Each suite draws a case "x" of its own scene, slow enough (200,000 particles at 1 s:
// seconds of simulation) that the two runs overlap.
TEST_F(RegressCommand, TwoRunsIntoOneReportFolderAreOneRunsReport) {
  const std::string slow =
      "dimension = 3\nduration = 2.0\ndt = 0.0333333333333333\n[[emitter]]\nrate = 200000\n"
      "lifetime = 10.0\nbox_min = [-5, 0, -5]\nbox_max = [5, 5, 5]\n[[force]]\n"
      "type = \"gravity\"\n[render.camera]\nposition = [0, 2, 20]\nlook_at = [0, 2, 0]\n"
      "[render.points]\ncolor = COLOR\n";
  for (const char* run : {"a", "b"}) {
    std::string scene = slow;
    scene.replace(scene.find("COLOR"), 5, run[0] == 'a' ? "[1, 0, 0, 1]" : "[0, 0, 1, 1]");
    std::ofstream(dir_ / (std::string(run) + ".toml")) << scene;
    std::ofstream(dir_ / (std::string(run) + "-suite.toml"))
        << "goldens = \"golden-" << run << "\"\n[defaults]\nwidth = 96\nheight = 64\n"
        << "[[case]]\nname = \"x\"\nscene = \"" << run << ".toml\"\ntimes = [1]\n";
  }
  const fs::path report = dir_ / "report";
  const auto command = [&](const char* run) {
    std::ostringstream line;  // (flurry regress SUITE ... > run.log 2>&1; echo $? > run.rc)
    line << "(" << FLURRY_BINARY << " regress " << (dir_ / run).string() << "-suite.toml"
         << " --update=all --report " << report.string() << " > " << (dir_ / run).string()
         << ".log 2>&1; echo $? > " << (dir_ / run).string() << ".rc)";
    return line.str();
  };
  ASSERT_EQ(test::runShell(command("a") + " & " + command("b") + " & wait").status, 0);
  const int a = std::stoi(read(dir_ / "a.rc")), b = std::stoi(read(dir_ / "b.rc"));
  ASSERT_EQ(std::min(a, b), 0) << read(dir_ / "a.log") << read(dir_ / "b.log");
  ASSERT_EQ(std::max(a, b), 2) << "both ran: " << read(dir_ / "a.log") << read(dir_ / "b.log");
  const std::string winner = a == 0 ? "a" : "b", loser = a == 0 ? "b" : "a";
  EXPECT_NE(read(dir_ / (loser + ".log")).find(report.string() + ": another flurry regress (pid "),
            std::string::npos)
      << read(dir_ / (loser + ".log"));
  EXPECT_FALSE(fs::exists(dir_ / ("golden-" + loser))) << "the refused run wrote nothing";
  EXPECT_EQ(results().find("suite")->string, (dir_ / (winner + "-suite.toml")).string());
  EXPECT_EQ(read(report / "x.new.png"), read(dir_ / ("golden-" + winner) / "x.png"));
  // The lock goes with the run: the next run into the folder is this one's report.
  ASSERT_EQ(test::runFlurry("regress " + (dir_ / (loser + "-suite.toml")).string() +
                            " --update=all --report " + report.string())
                .status,
            0);
  EXPECT_EQ(results().find("suite")->string, (dir_ / (loser + "-suite.toml")).string());
  EXPECT_EQ(read(report / "x.new.png"), read(dir_ / ("golden-" + loser) / "x.png"));
}

// junit.xml of a run with every kind of frame (failures, a case that could not run, passes) is
// valid against the JUnit schema, and its attachment lines name images that exist.
TEST_F(RegressCommand, JunitOfARealRunIsValidJUnitWithItsImagesAttached) {
  makeGoldens();
  writeScenes(0.12, "[0.1, 0.2, 0.8, 1]");  // the throw's two frames fail
  std::ofstream(dir_ / "suite.toml", std::ios::app)
      << "[[case]]\nname = \"late\"\nscene = \"cloud.toml\"\ntimes = [5]\n";
  EXPECT_EQ(regress().status, 4);
  const fs::path xml = dir_ / "report" / "junit.xml";
  const std::string schema = std::string(FLURRY_SOURCE_DIR) + "/tests/regress/JUnit.xsd";
  const test::Result lint =
      test::runShell("xmllint --noout --schema '" + schema + "' '" + xml.string() + "' 2>&1");
  EXPECT_EQ(lint.status, 0) << lint.output << read(xml);
  const std::string text = read(xml);
  const std::regex attachment("\\[\\[ATTACHMENT\\|([^\\]]+)\\]\\]\n");
  std::set<std::string> attached;
  for (std::sregex_iterator it(text.begin(), text.end(), attachment), end; it != end; ++it) {
    attached.insert(fs::path((*it)[1].str()).filename());
    EXPECT_TRUE(fs::exists((*it)[1].str())) << (*it)[1];
  }
  EXPECT_EQ(attached.count("throw-f5.diff.png"), 1u) << text;
  EXPECT_EQ(attached.count("throw-f15.new.png"), 1u) << text;
  EXPECT_EQ(attached.count("cloud.new.png"), 0u) << "a pass attaches nothing";
}

// Each frame's reproduce command (results.json), pasted into a shell, draws that frame's pixels
// exactly: the same renderer, scene, size, overrides and time as the suite's run.
TEST_F(RegressCommand, TheReproduceCommandDrawsTheFramesPixels) {
  makeGoldens();
  const json::Value doc = results();
  const fs::path here = dir_ / "again";
  fs::create_directories(here);
  for (const json::Value& f : doc.find("frames")->array) {
    const std::string name = f.find("name")->string, command = f.find("reproduce")->string;
    ASSERT_EQ(command.rfind("flurry render ", 0), 0u) << command;
    const test::Result r = test::runShell("cd '" + here.string() + "' && " FLURRY_BINARY " " +
                                          command.substr(7) + " -q 2>&1");
    ASSERT_EQ(r.status, 0) << command << "\n" << r.output;
    media::Image again, drawn;
    std::string error;
    ASSERT_TRUE(flurry::test::readPng((here / (name + ".png")).string(), again, error)) << error;
    ASSERT_TRUE(
        flurry::test::readPng((dir_ / "report" / (name + ".new.png")).string(), drawn, error))
        << error;
    EXPECT_TRUE(again.rgba == drawn.rgba) << command;  // == : a failure must not print pixels
  }
}

// A case's update command rewrites that case's goldens and no other's.
TEST_F(RegressCommand, TheUpdateCommandRewritesItsCase) {
  makeGoldens();
  const std::string cloud = read(golden("cloud.png"));
  writeScenes(0.3, "[0.1, 0.2, 0.8, 1]");  // the cloud's and the throw's drawing change
  EXPECT_EQ(regress().status, kRegressed);
  std::string update;
  const json::Value doc = results();  // kept: a temporary would die before the loop body
  for (const json::Value& c : doc.find("cases")->array)
    if (c.find("name")->string == "throw") update = c.find("update")->string;
  ASSERT_EQ(update.rfind("flurry regress ", 0), 0u) << update;
  const test::Result r =
      test::runFlurry(update.substr(7) + " --report " + (dir_ / "update-report").string());
  EXPECT_EQ(r.status, 0) << update << "\n" << r.output;
  EXPECT_TRUE(read(golden("cloud.png")) == cloud);
  EXPECT_EQ(regress().status, kRegressed);
  EXPECT_EQ(verdict("throw-f5"), "pass");
  EXPECT_EQ(verdict("cloud"), "drawing changed");
}

// The report as its reader sees it: opened in headless Chromium (Debian's chromium, which the
// wrapper installs), its screenshot is not blank, and the page's DOM, after its script has run,
// lists one row per frame with the failures first.
constexpr double kInkedShare = 0.02;  // of the screenshot away from the page's background
constexpr int kPageColours = 50;      // text, tints and the frames' images: far more than 50

std::string chromium(const fs::path& profile) {
  return "chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
         "--hide-scrollbars --user-data-dir=" +
         profile.string();
}

TEST_F(RegressCommand, TheReportRendersInHeadlessChromium) {
  makeGoldens();
  writeScenes(0.12, "[0.1, 0.2, 0.8, 1]");  // the throw's two frames fail
  EXPECT_EQ(regress().status, kRegressed);
  const std::string page = "file://" + (dir_ / "report" / "report.html").string();
  const fs::path shot = dir_ / "shot.png";
  const std::string browser = chromium(dir_ / "chromium");
  ASSERT_EQ(std::system((browser + " --window-size=1200,800 --screenshot=" + shot.string() + " " +
                         page + " >/dev/null 2>&1")
                            .c_str()),
            0)
      << "chromium (Debian's chromium package) did not run";
  media::Image image;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng(shot.string(), image, error)) << error;
  const std::uint8_t* background = image.pixel(image.width - 1, image.height - 1);
  std::set<std::uint32_t> colours;
  std::size_t inked = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* c = image.pixel(x, y);
      inked += std::memcmp(c, background, 3) != 0;
      colours.insert(std::uint32_t(c[0]) << 16 | std::uint32_t(c[1]) << 8 | c[2]);
    }
  EXPECT_GT(double(inked), kInkedShare * image.width * image.height);
  EXPECT_GT(int(colours.size()), kPageColours);
  const test::Result dom = test::runShell(browser + " --dump-dom " + page + " 2>/dev/null");
  ASSERT_EQ(dom.status, 0);
  const std::regex row("<tr class=\"[a-z]+\" data-verdict=\"([a-z ]+)\"><td[^>]*><b>([a-z0-9-]+)<");
  std::vector<std::string> order;
  for (std::sregex_iterator it(dom.output.begin(), dom.output.end(), row), end; it != end; ++it)
    order.push_back((*it)[2].str() + ":" + (*it)[1].str());
  EXPECT_EQ(order,
            (std::vector<std::string>{"throw-f5:drawing changed", "throw-f15:drawing changed",
                                      "cloud:pass", "spring:pass"}))
      << dom.output;
}

// A 4-pixel change is visible in the report at a 1200 px window, and the page fits that window
// (its metrics ran off it beside the frames). The 2x2 block of the golden turned green is a
// saturated, white, error in the heat map: the diff shows it at 3x (a 96 px frame), the zoom on
// the largest error at 8x, so the screenshot has at least 4 * 8 * 8 white pixels (nothing else
// on the page is pure white: its background is #fafafa). Old report: 4, the diff at its own size.
constexpr int kFourPixelsZoomed = 4 * 8 * 8;
constexpr int kWindow = 1200;  // px: a laptop's browser window

// Pixels of the screenshot `shot` that are pure white.
int whitePixels(const fs::path& shot) {
  media::Image image;
  std::string error;
  EXPECT_TRUE(flurry::test::readPng(shot.string(), image, error)) << error;
  int white = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* c = image.pixel(x, y);
      white += c[0] == 255 && c[1] == 255 && c[2] == 255;
    }
  return white;
}

// The page's own width as `browser` lays it out, measured by the browser: a copy of the page
// beside it that writes its scroll width into the DOM (-1: not read).
int pageWidth(const std::string& browser, const fs::path& html) {
  std::string page = read(html);
  page.insert(page.rfind("</body>"),
              "<script>document.body.dataset.scrollWidth="
              "document.documentElement.scrollWidth;</script>");
  const fs::path measured = fs::path(html).replace_filename("measured.html");
  std::ofstream(measured) << page;
  const test::Result dom =
      test::runShell(browser + "--dump-dom file://" + measured.string() + " 2>/dev/null");
  std::smatch m;
  if (!std::regex_search(dom.output, m, std::regex("data-scroll-width=\"([0-9]+)\""))) return -1;
  return std::stoi(m[1]);
}

TEST_F(RegressCommand, TheReportShowsAFourPixelChangeAndFitsA1200PxWindow) {
  writeSuite("", "[case.thresholds]\nreason = \"" + std::string(30, 'x') +
                     std::string(" a long reason for these thresholds, written on one line") +
                     std::string(120, 'y') + "\"\n");
  makeGoldens();
  media::Image golden5;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng(golden("throw-f5.png").string(), golden5, error)) << error;
  for (int y = 31; y < 33; ++y)  // the middle of the 96x64 frame
    for (int x = 47; x < 49; ++x) {
      std::uint8_t* p = golden5.pixel(x, y);
      p[0] = 0, p[1] = 255, p[2] = 0, p[3] = 255;
    }
  ASSERT_TRUE(media::writePng(golden5, golden("throw-f5.png").string()));
  EXPECT_EQ(regress("--filter throw").status, kRegressed);
  EXPECT_EQ(verdict("throw-f5"), "drawing changed");
  const fs::path folder = dir_ / "report", shot = dir_ / "shot.png";
  const std::string browser = chromium(dir_ / "chromium"),
                    size = " --window-size=" + std::to_string(kWindow) + ",900 ";
  ASSERT_EQ(std::system((browser + size + "--screenshot=" + shot.string() + " file://" +
                         (folder / "report.html").string() + " >/dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_GE(whitePixels(shot), kFourPixelsZoomed);
  const int width = pageWidth(browser + size, folder / "report.html");
  EXPECT_GT(width, 0) << "the browser did not measure the page";
  EXPECT_LE(width, kWindow);
}

}  // namespace
}  // namespace flurry::regress
