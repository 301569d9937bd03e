// `flurry bake SCENE --every S -o DIR [--seed N] [--threads N] [--method M] [--dt DT] [-q]`:
// simulates the clip `flurry render` would draw (t = 0 through the prewarm to prewarm +
// duration) once, and writes a checkpoint every S seconds of simulated time and at the clip's
// start, then DIR/manifest.json (cli/bake_manifest.h). `render --frame-range A:B --from DIR`
// starts a chunk of the clip from the latest checkpoint at or before frame A.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cli/bake_manifest.h"
#include "cli/checkpoint_file.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/model_overrides.h"
#include "cli/progress.h"
#include "cli/validators.h"
#include "io/output_file.h"
#include "json/fields.h"
#include "scene/scene_loader.h"
#include "sim/checkpoint.h"
#include "sim/clip_bounds.h"
#include "sim/method.h"
#include "sim/simulation.h"
#include "study/auto_method.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

struct BakeOptions {
  std::string scene, output, method;
  double every = 0, dt = 0;
  std::int64_t seed = -1;
  int threads = 0;
  bool quiet = false;
};

// The clip of the scene as `flurry render` draws it, and the steps to checkpoint at.
struct BakePlan {
  scene::Scene scene;
  std::int64_t frames = 0;
  std::vector<std::int64_t> steps;  // ascending, unique
};

// The folder exists (created if need be) and accepts a file.
Status prepareFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = fs::path(dir) / (".flurry-probe-" + std::to_string(::getpid()));
  std::FILE* f = ec ? nullptr : std::fopen(probe.c_str(), "wb");
  if (!f)
    return badInput("-o " + dir +
                    ": cannot write checkpoints into this folder; choose a writable -o DIR");
  std::fclose(f);
  fs::remove(probe, ec);
  return {};
}

// The checkpoints' steps (bakedSteps, which the manifest's reader checks against), at most
// kMaxCheckpoints of them.
Status chooseSteps(const BakeOptions& o, BakePlan& p) {
  const sim::Model& m = p.scene.model;
  const double end = m.prewarm + m.duration;
  const double count = checkpointCount(o.every, end);
  if (count > kMaxCheckpoints) {
    std::ostringstream why;
    why << "--every " << o.every << " s takes " << count << " checkpoints over the clip's " << end
        << " s, more than 1e5; give a larger --every";
    return badInput(why.str());
  }
  p.steps = bakedSteps(o.every, m.dt, m.prewarm, m.duration);
  return {};
}

// The scene with the options applied, method = "auto" resolved (cached in DIR/method.json) as
// render resolves it, and the folder ready.
Result<BakePlan> planBake(const BakeOptions& o) {
  scene::LoadOptions loadOptions;
  if (o.seed >= 0) loadOptions.seed = std::uint64_t(o.seed);
  scene::LoadResult loaded = scene::loadSceneFile(o.scene, loadOptions);
  if (!loaded) return loaded.error();
  BakePlan p;
  p.scene = std::move(*loaded);
  sim::Model& m = p.scene.model;
  if (Status ok = overrideMethod(o.method, m); !ok) return ok.error();
  if (Status ok = overrideDt(o.dt, m, "--dt", "--method", p.scene.at("method")); !ok)
    return ok.error();
  if (o.threads > 0) m.threads = o.threads;
  if (Status ok = sim::checkStepCount("prewarm + duration", m.prewarm + m.duration, m.dt); !ok)
    return ok.error();
  if (Status ok = prepareFolder(o.output); !ok) return ok.error();
  const std::string cache = (fs::path(o.output) / "method.json").string();
  if (Status ok = study::resolveAutoMethod(m, p.scene.at("method"), cache, o.quiet); !ok)
    return ok.error();
  p.frames = render::clipFrameCount(m.duration, p.scene.view.fps);
  if (Status ok = chooseSteps(o, p); !ok) return ok.error();
  return p;
}

// What the manifest says of the clip, before the checkpoints.
BakeManifest describeClip(const BakeOptions& o, const BakePlan& p) {
  const sim::Model& m = p.scene.model;
  BakeManifest manifest;
  manifest.scene = o.scene;
  manifest.sceneHash = sim::checkpointSceneHash(m);
  manifest.seed = m.seed;
  manifest.method = std::string(sim::methodName(m.method));
  manifest.dt = m.dt, manifest.fps = p.scene.view.fps, manifest.prewarm = m.prewarm;
  manifest.duration = m.duration, manifest.every = o.every, manifest.frames = p.frames;
  manifest.cameraFitted = !p.scene.view.cameraGiven;
  manifest.width = p.scene.view.width, manifest.height = p.scene.view.height;
  return manifest;
}

// Writes the checkpoint of the simulation's present step as the next one of the manifest.
Status checkpoint(const BakeOptions& o, const sim::Simulation& s, BakeManifest& manifest) {
  BakedCheckpoint c;
  c.file = checkpointName(manifest.checkpoints.size());
  c.step = s.stepCount(), c.time = s.time(), c.stateHash = s.stateHash();
  if (Status ok = saveCheckpointFile((fs::path(o.output) / c.file).string(), s); !ok)
    return badInput(ok.error().message + "; choose a writable -o DIR");
  manifest.checkpoints.push_back(c);
  return {};
}

// One pass from t = 0: a checkpoint at each chosen step and, for a scene without a camera, the
// box of every frame's drawn points at the frame times that frameWholeClip boxes (the same
// stepAtOrBefore(prewarm + f / fps)), so that the camera is the one a full render fits.
Status simulateClip(const BakeOptions& o, const BakePlan& p, BakeManifest& manifest) {
  const sim::Model& m = p.scene.model;
  auto s = sim::Simulation::create(m);
  const auto frameStep = [&](std::int64_t f) {
    return sim::stepAtOrBefore(m.prewarm + double(f) / manifest.fps, m.dt);
  };
  const std::int64_t lastStep = std::max(p.steps.back(), frameStep(p.frames - 1));
  Progress progress("flurry bake", p.frames, o.quiet);  // the clip's frames simulated through
  sim::DrawList scratch;
  std::size_t next = 0;
  std::int64_t frame = 0;
  for (;;) {
    for (; frame < p.frames && frameStep(frame) == s->stepCount(); ++frame) {
      if (manifest.cameraFitted) manifest.bounds.add(sim::drawnBox(*s, scratch));
      progress.update(frame + 1);
    }
    for (; next < p.steps.size() && p.steps[next] == s->stepCount(); ++next)
      if (Status ok = checkpoint(o, *s, manifest); !ok) return ok;
    if (s->stepCount() >= lastStep) break;
    // On to the next frame or checkpoint, whichever comes first.
    std::int64_t target = lastStep;
    if (frame < p.frames) target = std::min(target, frameStep(frame));
    if (next < p.steps.size()) target = std::min(target, p.steps[next]);
    if (Status reached = s->advanceTo(target, interrupted); !reached) {
      if (reached.error().kind == ErrorKind::Interrupted) return reached;
      return Error{ErrorKind::BlowUp, o.scene + ": " + reached.error().message, {}};
    }
  }
  progress.end();
  return {};
}

void printSummary(const BakeOptions& o, const BakeManifest& m, double wall) {
  if (o.quiet) return;
  const BakedCheckpoint& last = m.checkpoints.back();
  std::fprintf(stderr,
               "flurry bake: %zu checkpoints of %s (t = 0 .. %.6g s, every %g s; %s at dt = %g s)"
               " in %s, %.2f s wall; %s\n",
               m.checkpoints.size(), o.scene.c_str(), last.time, o.every, m.method.c_str(), m.dt,
               o.output.c_str(), wall, manifestPath(o.output).c_str());
}

int runBake(const BakeOptions& o) {
  catchInterrupts();  // Ctrl-C: checkpoints so far stay whole, and no manifest is written
  const auto start = std::chrono::steady_clock::now();
  Result<BakePlan> planned = planBake(o);
  if (!planned) return report(planned.error(), "flurry bake");
  BakeManifest manifest = describeClip(o, *planned);
  // An old manifest would describe checkpoint files that this bake overwrites.
  std::error_code ec;
  fs::remove(manifestPath(o.output), ec);
  if (Status ok = simulateClip(o, *planned, manifest); !ok) {
    if (ok.error().kind == ErrorKind::Interrupted) {
      std::fprintf(stderr, "flurry bake: interrupted; %zu checkpoints written, no manifest\n",
                   manifest.checkpoints.size());
      return kInterruptedExit;
    }
    return report(ok.error(), "flurry bake");
  }
  if (manifest.cameraFitted && !manifest.bounds.empty())
    manifest.camera =
        scene::fitCamera(manifest.bounds.lo, manifest.bounds.hi, planned->scene.model.dimension,
                         float(manifest.width) / float(manifest.height));
  const std::string text = encodeManifest(manifest);
  if (Status ok = io::writeFileAtomically(manifestPath(o.output),
                                          std::vector<unsigned char>(text.begin(), text.end()));
      !ok)
    return report(ok.error(), "flurry bake");
  printSummary(o, manifest,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return kOk;
}

}  // namespace

void addBakeCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<BakeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bake", "Simulate a scene's clip once and write checkpoints every S s, for chunked renders");
  cmd->add_option("scene", o->scene, "Scene file (.toml)")->required();
  cmd->add_option("--every", o->every, "Simulated seconds between checkpoints")
      ->check(positiveNumber())
      ->required();
  cmd->add_option("-o,--output", o->output,
                  "Folder for state_000000.flck ... and manifest.json (docs/commands.md)")
      ->required();
  cmd->add_option("--seed", o->seed, "Seed for every random choice, replaces the scene's")
      ->check(nonNegativeNumber())
      ->default_str("the scene's");
  cmd->add_option("--threads", o->threads, "Threads for per-particle forces (same checkpoints)")
      ->check(numberIn(1, 256))
      ->default_str("the scene's, 1");
  cmd->add_option("--method", o->method, "Integrator, overrides the scene: " + sim::methodList())
      ->default_str("the scene's");
  cmd->add_option("--dt", o->dt, "Time step in s, overrides the scene")
      ->check(positiveNumber())
      ->default_str("the scene's");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress or summary lines");
  cmd->callback([o, exitCode] { *exitCode = runBake(*o); });
}

}  // namespace flurry::cli
