// `flurry render SCENE --frames DIR [--width W --height H --fps F --duration S --frame-range A:B
//  --seed N --gl osmesa|egl|auto --no-msaa]`
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/auto_method.h"
#include "cli/commands.h"
#include "cli/scene_loader.h"
#include "render/context.h"
#include "render/renderer.h"
#include "sim/draw_list.h"
#include "sim/simulation.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string scene, frames, frameRange, gl = "auto";
  int width = 0, height = 0, threads = 0;
  double fps = 0, duration = 0, prewarm = -1;
  std::int64_t seed = -1;
  bool noMsaa = false, quiet = false;
};

// "A:B" is the half-open range of frame indices [A, B); either side may be empty.
bool parseRange(const std::string& text, std::int64_t count, std::int64_t& first,
                std::int64_t& last) {
  first = 0;
  last = count;
  if (text.empty()) return true;
  const auto colon = text.find(':');
  if (colon == std::string::npos) return false;
  try {
    if (colon > 0) first = std::stoll(text.substr(0, colon));
    if (colon + 1 < text.size()) last = std::stoll(text.substr(colon + 1));
  } catch (const std::exception&) {
    return false;
  }
  return first >= 0 && first <= last && last <= count;
}

std::string framePath(const std::string& dir, std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05" PRId64 ".png", frame);
  return (fs::path(dir) / name).string();
}

// The output folder exists (created if need be) and accepts a file.
bool prepareFolder(const std::string& dir, std::string& error) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = fs::path(dir) / (".flurry-probe-" + std::to_string(::getpid()));
  std::FILE* f = ec ? nullptr : std::fopen(probe.c_str(), "wb");
  if (!f) {
    error = dir + ": cannot write frames into this folder; choose a writable --frames DIR";
    return false;
  }
  std::fclose(f);
  fs::remove(probe, ec);
  return true;
}

int runRender(const RenderOptions& o) {
  scene::LoadOptions loadOptions;
  if (o.seed >= 0) loadOptions.seed = std::uint64_t(o.seed);
  scene::LoadResult loaded = scene::loadSceneFile(o.scene, loadOptions);
  if (!loaded) {
    std::cerr << loaded.error << "\n";
    return kBadInput;
  }
  sim::Model& model = *loaded.model;
  render::View view = loaded.view;
  if (o.width > 0) view.width = o.width;
  if (o.height > 0) view.height = o.height;
  if (o.fps > 0) view.fps = o.fps;
  if (o.noMsaa) view.msaa = false;
  const double duration = o.duration > 0 ? o.duration : model.duration;
  if (o.prewarm >= 0) model.prewarm = o.prewarm;
  if (o.threads > 0) model.threads = o.threads;
  const std::int64_t frameCount = std::max<std::int64_t>(1, std::llround(duration * view.fps));
  std::int64_t first = 0, last = frameCount;
  if (!parseRange(o.frameRange, frameCount, first, last)) {
    std::cerr << "flurry render: --frame-range '" << o.frameRange
              << "' must be A:B with 0 <= A <= B <= " << frameCount
              << " (the clip's frame count)\n";
    return kBadInput;
  }
  std::string error;
  if (!prepareFolder(o.frames, error)) {
    std::cerr << "flurry render: " << error << "\n";
    return kBadInput;
  }
  if (!resolveAutoMethod(model, o.scene, (fs::path(o.frames) / "method.json").string(), o.quiet))
    return kBadInput;
  const render::Backend backend = o.gl == "osmesa" ? render::Backend::OSMesa
                                  : o.gl == "egl"  ? render::Backend::Egl
                                                   : render::Backend::Auto;
  render::ContextResult context = render::createContext(backend);
  if (!context.context) {
    std::cerr << "flurry render: no GL context (--gl " << o.gl << "): " << context.error << "\n";
    return kNoGl;
  }
  auto renderer =
      render::Renderer::create(*context.context, view.width, view.height, view.msaa, error);
  if (!renderer) {
    std::cerr << "flurry render: " << error << "\n";
    return error.find("image size") != std::string::npos ? kBadInput : kNoGl;
  }

  const auto start = std::chrono::steady_clock::now();
  auto simulation = sim::Simulation::create(model);
  sim::DrawList list;
  render::Image image;
  for (std::int64_t frame = 0; frame < last; ++frame) {
    // Simulate at dt; draw the last state at or before the frame's time.
    const double t = model.prewarm + double(frame) / view.fps;  // the clip starts at prewarm
    const std::int64_t target = sim::stepAtOrBefore(t, model.dt);
    while (simulation->stepCount() < target) {
      simulation->step();
      if (auto blowUp = simulation->findBlowUp()) {
        std::cerr << o.scene << ": " << sim::describeBlowUp(*blowUp, model) << " (before frame "
                  << frame << ", which is not written)\n";
        return kBlowUp;
      }
    }
    if (frame < first) continue;
    list.clear();
    sim::appendToDrawList(*simulation, list);
    renderer->render(list, view, t, image);
    if (!render::writePng(image, framePath(o.frames, frame), error)) {
      std::cerr << "flurry render: " << error << "\n";
      return kBadInput;
    }
    if (!o.quiet && (frame + 1 == last || (frame - first) % 30 == 29))
      std::fprintf(stderr, "flurry render: frame %" PRId64 "/%" PRId64 "\n", frame + 1, last);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet)
    std::fprintf(stderr, "flurry render: wrote %" PRId64 " frames %dx%d to %s (%s) in %.2f s\n",
                 last - first, view.width, view.height, o.frames.c_str(),
                 context.context->backendName().c_str(), wall);
  return kOk;
}

}  // namespace

void addRenderCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Simulate a scene and render its frames to PNG");
  cmd->add_option("scene", o->scene, "Scene file (.toml)")->required();
  cmd->add_option("--frames", o->frames, "Folder for frame_00000.png ...")->required();
  cmd->add_option("--width", o->width, "Image width in px")
      ->check(CLI::Range(1, 16384))
      ->default_str("the scene's, 1280");
  cmd->add_option("--height", o->height, "Image height in px")
      ->check(CLI::Range(1, 16384))
      ->default_str("the scene's, 720");
  cmd->add_option("--fps", o->fps, "Frames per second of simulated time")
      ->check(CLI::PositiveNumber)
      ->default_str("the scene's, 30");
  cmd->add_option("--duration", o->duration, "Clip length in s")
      ->check(CLI::PositiveNumber)
      ->default_str("the scene's");
  cmd->add_option("--prewarm", o->prewarm, "Seconds simulated before the first frame")
      ->check(CLI::NonNegativeNumber)
      ->default_str("the scene's, 0");
  cmd->add_option("--frame-range", o->frameRange, "Frames A:B to write, half-open [A, B)")
      ->default_str("all");
  cmd->add_option("--seed", o->seed, "Seed for every random choice, replaces the scene's")
      ->check(CLI::NonNegativeNumber)
      ->default_str("the scene's");
  cmd->add_option("--gl", o->gl, "GL backend")
      ->check(CLI::IsMember({"auto", "osmesa", "egl"}))
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Threads for per-particle forces (same frames)")
      ->check(CLI::Range(1, 256))
      ->default_str("the scene's, 1");
  cmd->add_flag("--no-msaa", o->noMsaa, "Turn off 4x multisample anti-aliasing");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress lines");
  cmd->callback([o, exitCode] { *exitCode = runRender(*o); });
}

}  // namespace flurry::cli
