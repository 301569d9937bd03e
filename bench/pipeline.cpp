// End to end: scenes/snow.toml at 1280x720, 30 fps, 10 s (300 frames) to MP4 with x264 veryfast.
//   flurry:       `flurry render SCENE -o clip.mp4 --preset veryfast --crf 23` (a child process:
//                 simulate -> draw -> encode in-process, drawing overlapped with encoding);
//   conventional: the same frames simulated and drawn here, written as PNGs with
//                 stb_image_write's defaults, then `ffmpeg -framerate 30 -i frame_%05d.png
//                 -c:v libx264 -preset veryfast` encoding them.
// Reports wall seconds, output frames per second, peak resident memory and CPU seconds of each,
// and the ratios conventional / flurry from the same run. Goal: >= 3x, and flurry >= 30 frames/s.
//
//   ./build/bench/pipeline [--benchmark_filter=...]
//   FLURRY_PIPELINE_SECONDS=2 ./build/bench/pipeline     (a shorter clip, for a quick look)
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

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

const std::string kScene = std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml";

double clipSeconds() {
  const char* s = std::getenv("FLURRY_PIPELINE_SECONDS");
  return s ? std::atof(s) : 10.0;
}

fs::path workDir() {
  fs::path dir = fs::temp_directory_path() / ("flurry-pipeline-" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

double cpuSeconds(const rusage& u) {
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Runs argv as a child; returns its exit status and sets its peak RSS in MiB and its CPU seconds
// (user + system, all threads).
int runChild(const std::vector<std::string>& args, double& peakMiB, double& cpu) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  peakMiB = double(usage.ru_maxrss) / 1024;
  cpu = cpuSeconds(usage);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// cpu: CPU seconds of every thread and child, steadier than wall time on a shared machine.
void report(benchmark::State& state, double seconds, double frames, double peakMiB, double cpu) {
  state.SetIterationTime(seconds);
  state.counters["frames_per_s"] = frames / seconds;
  state.counters["peak_MiB"] = peakMiB;
  state.counters["cpu_s"] = cpu;
}

void BM_FlurryRender(benchmark::State& state) {
  const fs::path dir = workDir();
  const double seconds = clipSeconds();
  for (auto _ : state) {
    double peak = 0, cpu = 0;
    const auto start = Clock::now();
    const int rc =
        runChild({FLURRY_BINARY, "render", kScene, "-o", (dir / "clip.mp4").string(), "--preset",
                  "veryfast", "--crf", "23", "--duration", std::to_string(seconds), "-q"},
                 peak, cpu);
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (rc != 0) state.SkipWithError("flurry render failed");
    report(state, wall, std::round(seconds * 30), peak, cpu);
  }
  fs::remove_all(dir);
}

void BM_ConventionalPngThenFfmpeg(benchmark::State& state) {
  const fs::path dir = workDir();
  const double seconds = clipSeconds();
  for (auto _ : state) {
    const auto start = Clock::now();
    rusage before{};
    getrusage(RUSAGE_SELF, &before);
    scene::LoadResult loaded = scene::loadSceneFile(kScene, {});
    render::ContextResult context =
        render::createContext(render::Backend::Auto, render::rasterFor(loaded->view.msaa));
    std::unique_ptr<render::Renderer> renderer;
    if (context)
      if (auto created = render::Renderer::create(**context, 1280, 720, loaded->view.msaa))
        renderer = std::move(*created);
    if (!loaded || !renderer) {
      state.SkipWithError("no scene or no GL");
      break;
    }
    const sim::Model& model = loaded->model;
    auto simulation = sim::Simulation::create(model);
    sim::DrawList list;
    media::Image image;
    const std::int64_t frames = std::llround(seconds * 30);
    for (std::int64_t frame = 0; frame < frames; ++frame) {
      const double t = model.prewarm + double(frame) / 30;
      while (simulation->stepCount() < sim::stepAtOrBefore(t, model.dt)) simulation->step();
      list.clear();
      sim::appendToDrawList(*simulation, list);
      renderer->render(list, loaded->view, t, image);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05" PRId64 ".png", frame);
      stbi_write_png((dir / name).c_str(), image.width, image.height, 4, image.rgba.data(),
                     4 * image.width);
    }
    double ffmpegPeak = 0, ffmpegCpu = 0;
    const int rc = runChild(
        {"ffmpeg", "-v", "error", "-y", "-framerate", "30", "-i", (dir / "frame_%05d.png").string(),
         "-c:v", "libx264", "-preset", "veryfast", (dir / "conventional.mp4").string()},
        ffmpegPeak, ffmpegCpu);
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (rc != 0) state.SkipWithError("ffmpeg failed (is the ffmpeg package installed?)");
    rusage self{};
    getrusage(RUSAGE_SELF, &self);
    report(state, wall, double(frames), std::max(ffmpegPeak, double(self.ru_maxrss) / 1024),
           cpuSeconds(self) - cpuSeconds(before) + ffmpegCpu);
  }
  fs::remove_all(dir);
}

BENCHMARK(BM_FlurryRender)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_ConventionalPngThenFfmpeg)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  flurry::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto* ours = reporter.find("BM_FlurryRender");
  const auto* theirs = reporter.find("BM_ConventionalPngThenFfmpeg");
  if (ours && theirs && ours->realTimeNs > 0)
    std::printf(
        "conventional / flurry wall time: %.2fx (goal >= 3x); flurry %.1f frames/s "
        "(goal >= 30)\n",
        theirs->realTimeNs / ours->realTimeNs,
        1e9 * std::round(clipSeconds() * 30) / ours->realTimeNs);
  if (ours && theirs && ours->counters.count("cpu_s") && theirs->counters.count("cpu_s"))
    std::printf("CPU seconds (every thread and child): conventional %.1f, flurry %.1f: %.2fx\n",
                theirs->counters.at("cpu_s"), ours->counters.at("cpu_s"),
                theirs->counters.at("cpu_s") / ours->counters.at("cpu_s"));
  benchmark::Shutdown();
  return 0;
}
