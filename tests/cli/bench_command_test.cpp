// `flurry bench accuracy|stability` end to end: a CSV row for every (method, dt), JSON, and the
// plot script's charts at their stated size (1200 x 750 px).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "json/json.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using flurry::test::runFlurry;

const std::string kScenes = std::string(FLURRY_SOURCE_DIR) + "/scenes/";

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Width and height from a PNG's IHDR chunk (big-endian at bytes 16 and 20); 0 if not a PNG.
std::pair<int, int> pngSize(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), 24);
  if (in.gcount() < 24 || b[1] != 'P' || b[2] != 'N' || b[3] != 'G') return {0, 0};
  auto be = [&](int at) {
    return (b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3];
  };
  return {be(16), be(20)};
}

class BenchCommand : public flurry::test::TempDirTest {};

// The defaults were the sheets 64 and 128, more than 30 minutes without a word of how long;
// now 16 and 32 (64 s on the 2-core machine, 2026-12-22), the old ones behind --thorough, and
// every run's line says how far the study is and its ETA.
TEST_F(BenchCommand, ClothDefaultsAreSmallAndEveryRunSaysHowFarAndTheEta) {
  auto help = runFlurry("bench cloth --help");
  EXPECT_NE(help.output.find("--sizes INT:INT in [4 - 1024]=16,32"), std::string::npos)
      << help.output;
  EXPECT_NE(help.output.find("--thorough"), std::string::npos) << help.output;
  auto both = runFlurry("bench cloth --thorough --sizes 8 -o " + dir_.string());
  EXPECT_EQ(both.status, 2) << both.output;
  auto r = runFlurry("bench cloth --sizes 6 --until 0.05 --min-time 0 --no-plot -o " +
                     dir_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("6x6: 36 particles; the references first"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("from small dt  [1/28, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("from small dt  [28/28, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" so far, ETA 0:00]"), std::string::npos) << r.output;
}

// Two small sheets for a tenth of a second: a row for each of the 28 settings of each, every
// error finite, and the chart at its stated size.
TEST_F(BenchCommand, ClothWritesARowForEverySettingAndSizeAndTheChart) {
  auto r = runFlurry("bench cloth --sizes 6,8 --until 0.1 --min-time 0 -o " + dir_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto csv = lines(dir_ / "cloth.csv");
  ASSERT_EQ(csv.size(), 1u + 2 * 28) << r.output;
  EXPECT_EQ(csv[0].rfind("case,particles,setting,ms_per_step,time_vs_local_global_2,", 0), 0u);
  for (const char* setting :
       {",local_global_2,", ",chebyshev_20,", ",chebyshev_tol_1e-07,", ",newton_cg,", ",lbfgs_10,",
        ",lbfgs_tol_1e-07,", ",newton_1e-6,", ",multigrid_2,", ",multigrid_tol_1e-07,"})
    EXPECT_EQ(std::count_if(csv.begin(), csv.end(),
                            [&](const std::string& l) { return l.find(setting) != l.npos; }),
              2)
        << setting;
  for (const std::string& l : csv) EXPECT_EQ(l.find("nan"), l.npos) << l;
  EXPECT_TRUE(fs::exists(dir_ / "cloth.json"));
  // Each case names its cheapest setting within 1 mm: one of its rows, the fastest of those.
  std::ifstream in(dir_ / "cloth.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "\"cheapest_within_1mm\": \"";
  const auto at = json.find(key);
  ASSERT_NE(at, json.npos) << json;
  const std::string cheapest =
      json.substr(at + key.size(), json.find('"', at + key.size()) - at - key.size());
  double best = 1e300, named = -1;
  for (const std::string& l : csv) {
    if (l.rfind("6x6,", 0) != 0) continue;
    std::stringstream row(l);
    std::string cell[9];
    for (auto& c : cell) std::getline(row, c, ',');
    if (std::stod(cell[7]) > 1e-3) continue;
    best = std::min(best, std::stod(cell[3]));
    if (cell[2] == cheapest) named = std::stod(cell[3]);
  }
  EXPECT_EQ(named, best) << cheapest;
  EXPECT_EQ(pngSize(dir_ / "cloth_work_precision.png"), std::make_pair(1200, 750)) << r.output;
}

TEST_F(BenchCommand, AccuracyWritesARowForEveryMethodAndDtAndTheCharts) {
  // A scene path with a quote and a backslash in it: the JSON carries it escaped.
  const fs::path scene = dir_ / "spring \"pair\"\\1.toml";
  fs::copy_file(kScenes + "seed_spring_pair.toml", scene);
  auto r = runFlurry("bench accuracy '" + scene.string() +
                     "' --dts 0.5,0.25,0.125 --min-time 0.02 -o " + dir_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto csv = lines(dir_ / "accuracy.csv");
  ASSERT_EQ(csv.size(), 1u + 6 * 3) << r.output;
  EXPECT_EQ(csv[0],
            "method,dt,steps,force_evals,work,wall_s,repetitions,error_final,error_l2,blew_up");
  for (const char* method :
       {"euler,", "symplectic_euler,", "midpoint,", "rk4,", "verlet,", "implicit_euler,"})
    for (const char* dt : {"0.5,", "0.25,", "0.125,"}) {
      const std::string prefix = std::string(method) + dt;
      EXPECT_EQ(std::count_if(csv.begin(), csv.end(),
                              [&](const std::string& l) { return l.rfind(prefix, 0) == 0; }),
                1)
          << prefix;
    }
  std::ifstream json(dir_ / "accuracy.json");
  std::stringstream text;
  text << json.rdbuf();
  const flurry::Result<flurry::json::Value> parsed =
      flurry::json::parse(text.str(), "accuracy.json");
  ASSERT_TRUE(parsed) << parsed.error().text();
  ASSERT_NE(parsed->find("scene"), nullptr);
  EXPECT_EQ(parsed->find("scene")->string, scene.string());
  EXPECT_NE(text.str().find("\"cross_check\""), std::string::npos);
  EXPECT_NE(text.str().find("\"orders\""), std::string::npos);
  // Each order says which runs it was fitted over: RK4's three errors fall at its order.
  EXPECT_NE(text.str().find("\"rk4\": {\"order\": "), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"dt_min\": 0.125, \"dt_max\": 0.5, \"points\": 3"), std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("\"repetitions\": "), std::string::npos);
  for (const char* chart : {"work_precision.png", "convergence.png"}) {
    EXPECT_GT(fs::file_size(dir_ / chart), 10000u) << chart;
    EXPECT_EQ(pngSize(dir_ / chart), std::make_pair(1200, 750)) << chart;
  }
  EXPECT_GT(fs::file_size(dir_ / "work_precision.svg"), 1000u);
}

TEST_F(BenchCommand, StabilityWritesLimitsAndCharts) {
  auto r = runFlurry("bench stability " + kScenes +
                     "oscillator.toml --methods symplectic_euler,rk4,euler -o " + dir_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto csv = lines(dir_ / "stability.csv");
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[1].rfind("symplectic_euler,", 0), 0u);
  for (const char* chart : {"stability.png", "energy.png"}) {
    EXPECT_GT(fs::file_size(dir_ / chart), 10000u) << chart;
    EXPECT_EQ(pngSize(dir_ / chart), std::make_pair(1200, 750)) << chart;
  }
}

TEST_F(BenchCommand, BadInputIsRefused) {
  EXPECT_EQ(
      runFlurry("bench accuracy " + kScenes + "oscillator.toml --methods rk5 -o " + dir_.string())
          .status,
      2);
  std::ofstream(dir_ / "ground.toml")
      << "dimension = 2\n[[particle]]\nposition = [0, 1]\n[[collider]]\n";
  auto r = runFlurry("bench accuracy " + (dir_ / "ground.toml").string() + " -o " + dir_.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot follow contact constraints"), std::string::npos) << r.output;
  // A dt or span that gives no step, or more than one run takes, is no run (issue 29): once a
  // CSV row of 0 steps. seed_spring_pair.toml runs 10 s at dt = 0.01.
  const fs::path out = dir_ / "spans";
  for (const auto& [args, why] : std::vector<std::pair<std::string, std::string>>{
           {"--dts 1e-300",
            "--dts 1e-300: duration / dt = 10 s / 1e-300 s = 1e+301 steps, more "
            "than one run takes (1e+09)"},
           {"--dts 0.1,100",
            "--dts 100: duration / dt = 10 s / 100 s = 0.1 steps, less than one "
            "step"},
           {"--until 1e300",
            "seed_spring_pair.toml: --until / dt = 1e+300 s / 0.01 s = 1e+302 "
            "steps, more than one run takes"},
           {"--until 1 --dts 2", "--dts 2: --until / dt = 1 s / 2 s = 0.5 steps"}}) {
    r = runFlurry("bench accuracy " + kScenes + "seed_spring_pair.toml " + args + " --no-plot -o " +
                  out.string());
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << args << ": " << r.output;
    EXPECT_FALSE(fs::exists(out / "accuracy.csv")) << args;
  }
  r = runFlurry("bench cloth " + kScenes + "cloth_drape.toml -o " + dir_.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cloth_drape.toml: the converged reference (Newton) cannot follow"),
            std::string::npos)
      << r.output;
}

TEST_F(BenchCommand, AutoMethodIsChosenOnceThenCached) {
  std::ifstream in(kScenes + "seed_spring_pair.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string scene = text.str();
  scene.replace(scene.find("method = \"rk4\""), 14, "method = \"auto\"\ntolerance = 1e-4");
  std::ofstream(dir_ / "auto.toml") << scene;
  const std::string args =
      "sim " + (dir_ / "auto.toml").string() + " --dump " + (dir_ / "a.csv").string();
  auto first = runFlurry(args);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("method auto: "), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("least work"), std::string::npos) << first.output;
  EXPECT_TRUE(fs::exists(dir_ / "a.csv.method.json"));
  auto second = runFlurry(args);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("(cached in"), std::string::npos) << second.output;
  // The cache is JSON (its reason quoted as a JSON string); a damaged one is chosen again.
  std::ifstream cached(dir_ / "a.csv.method.json");
  std::stringstream json;
  json << cached.rdbuf();
  EXPECT_TRUE(flurry::json::parse(json.str(), "a.csv.method.json")) << json.str();
  std::ofstream(dir_ / "a.csv.method.json") << json.str().substr(0, json.str().size() / 2);
  auto third = runFlurry(args);
  ASSERT_EQ(third.status, 0) << third.output;
  EXPECT_NE(third.output.find("least work"), std::string::npos) << third.output;
}

}  // namespace
