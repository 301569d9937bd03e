// `flurry regress` against rendering the same frames alone: a suite of 20 cases at 320x180 (every
// demo and style scene, five of them at a second frame), in the same run:
//   regress: `flurry regress SUITE -q` (a child process: GL context, simulation, drawing, the
//            goldens read, compare and SSIM, the report's images and files written);
//   alone:   the same frames simulated and drawn here on one context, each scene simulated once
//            through its frames, nothing compared or written.
// Goal (issue 17): regress within 1.5x of alone.
//
//   ./build/bench/regress_suite
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "pipeline/render_plan.h"
#include "ratio_reporter.h"
#include "render/context.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"
#include "sim/draw.h"
#include "sim/simulation.h"

namespace {

namespace fs = std::filesystem;
using namespace flurry;
using Clock = std::chrono::steady_clock;
constexpr int kWidth = 320, kHeight = 180;

struct BenchCase {
  const char* scene;  // under the source tree
  double time;        // s into the clip
};
// 20 cases: 15 scenes, 5 of them at a second frame.
const std::vector<BenchCase> kCases = {
    {"tests/render/scenes/points.toml", 0.5},
    {"tests/render/scenes/lines.toml", 0.5},
    {"tests/render/scenes/additive.toml", 0.5},
    {"tests/render/scenes/text.toml", 0.5},
    {"scenes/fireworks.toml", 1.5},
    {"scenes/fireworks.toml", 2.5},
    {"scenes/cloth.toml", 1.0},
    {"scenes/pendulum_chain.toml", 1.0},
    {"scenes/snow.toml", 1.0},
    {"scenes/cloth_drape.toml", 1.5},
    {"scenes/cloth_small.toml", 1.0},
    {"scenes/demo_burst.toml", 1.5},
    {"scenes/oscillator.toml", 3.0},
    {"scenes/seed_projectile.toml", 0.5},
    {"scenes/seed_spring_pair.toml", 1.0},
    {"scenes/course/orbit.toml", 1.0},
    {"scenes/oscillator.toml", 6.0},
    {"scenes/seed_spring_pair.toml", 2.0},
    {"scenes/demo_burst.toml", 2.5},
    {"tests/render/scenes/points.toml", 0.9},
};

fs::path benchDir() {
  return fs::temp_directory_path() / ("flurry-bench-regress-" + std::to_string(getpid()));
}

// The suite file of kCases, and its goldens made once (not timed).
fs::path writeSuite() {
  const fs::path dir = benchDir();
  fs::create_directories(dir);
  std::ofstream suite(dir / "suite.toml");
  suite << "[defaults]\nwidth = " << kWidth << "\nheight = " << kHeight << "\n";
  for (std::size_t i = 0; i < kCases.size(); ++i)
    suite << "[[case]]\nname = \"c" << i << "\"\nscene = \"" << FLURRY_SOURCE_DIR << "/"
          << kCases[i].scene << "\"\ntimes = [" << kCases[i].time << "]\n";
  suite.close();
  const std::string update = std::string(FLURRY_BINARY) + " regress " +
                             (dir / "suite.toml").string() + " --report " +
                             (dir / "report").string() + " --update=all -q";
  if (std::system(update.c_str()) != 0) std::fprintf(stderr, "could not make the goldens\n");
  return dir / "suite.toml";
}

void BM_FlurryRegress(benchmark::State& state) {
  const fs::path suite = writeSuite();
  const std::string command = std::string(FLURRY_BINARY) + " regress " + suite.string() +
                              " --report " + (suite.parent_path() / "report").string() + " -q";
  for (auto _ : state) {
    const auto start = Clock::now();
    const int rc = std::system(command.c_str());
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
    if (rc != 0) state.SkipWithError("flurry regress did not pass");
  }
  fs::remove_all(suite.parent_path());
}

// One scene's frames at the given times, simulated once, drawn on `gl`.
void renderScene(render::GlContext& gl, const std::string& scene, std::vector<double> times) {
  // The scene and camera as `flurry render --width W --height H` has them.
  pipeline::RenderOptions o;
  o.scene = std::string(FLURRY_SOURCE_DIR) + "/" + scene;
  o.width = kWidth, o.height = kHeight, o.quiet = true;
  auto plan = pipeline::planRender(o);
  if (!plan || !pipeline::prepareRender(o, *plan, {})) std::exit(1);
  scene::Scene* loaded = &plan->scene;
  loaded->view = plan->view;
  auto renderer = render::Renderer::create(gl, kWidth, kHeight, loaded->view.msaa);
  if (!renderer) std::exit(1);
  auto sim = sim::Simulation::create(loaded->model);
  sim::DrawList list;
  media::Image image;
  std::sort(times.begin(), times.end());
  for (double t : times) {
    const double at = loaded->model.prewarm + t;
    while (sim->stepCount() < sim::stepAtOrBefore(at, loaded->model.dt)) sim->step();
    list.clear();
    sim::appendToDrawList(*sim, list);
    (*renderer)->render(list, loaded->view, at, image);
  }
}

void BM_RenderFramesAlone(benchmark::State& state) {
  std::map<std::string, std::vector<double>> byScene;
  for (const BenchCase& c : kCases) byScene[c.scene].push_back(c.time);
  for (auto _ : state) {
    const auto start = Clock::now();
    auto gl = render::createContext(render::Backend::Auto, render::Raster::Threads);
    if (!gl) std::exit(1);
    for (const auto& [scene, times] : byScene) renderScene(**gl, scene, times);
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
}

BENCHMARK(BM_FlurryRegress)->Iterations(3)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_RenderFramesAlone)->Iterations(3)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  flurry::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto* regress = reporter.find("BM_FlurryRegress");
  const auto* alone = reporter.find("BM_RenderFramesAlone");
  if (regress && alone && alone->realTimeNs > 0)
    std::printf("regress / alone wall time: %.2fx (goal <= 1.5x)\n",
                regress->realTimeNs / alone->realTimeNs);
  benchmark::Shutdown();
  return 0;
}
