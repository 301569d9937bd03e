// `flurry bake SCENE --every S -o DIR [--seed N] [--threads N] [--method M] [--dt DT] [-q]`:
// simulates the clip `flurry render` would draw (t = 0 through the prewarm to prewarm +
// duration) once, and writes a checkpoint every S seconds of simulated time and at the clip's
// start, then DIR/manifest.json. The run is bake/bake.h's; this file parses the options, shows the
// progress and reports.
#include <chrono>
#include <cstdio>
#include <memory>

#include "bake/bake.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/validators.h"
#include "pipeline/progress.h"
#include "sim/method.h"

namespace flurry::cli {
namespace {

void printSummary(const bake::BakeOptions& o, const bake::BakeManifest& m, double wall) {
  if (o.quiet) return;
  const bake::BakedCheckpoint& last = m.checkpoints.back();
  std::fprintf(stderr,
               "flurry bake: %zu checkpoints of %s (t = 0 .. %.6g s, every %g s; %s at dt = %g s)"
               " in %s, %.2f s wall; %s\n",
               m.checkpoints.size(), o.scene.c_str(), last.time, o.every, m.method.c_str(), m.dt,
               o.output.c_str(), wall, bake::manifestPath(o.output).c_str());
}

int runBakeCommand(const bake::BakeOptions& o) {
  catchInterrupts();  // Ctrl-C: checkpoints so far stay whole, and no manifest is written
  const auto start = std::chrono::steady_clock::now();
  Result<bake::BakePlan> planned = bake::planBake(o);
  if (!planned) return report(planned.error(), "flurry bake");
  pipeline::Progress progress("flurry bake", planned->frames,
                              o.quiet);  // the clip's frames simulated
  std::size_t written = 0;
  Result<bake::BakeManifest> baked = bake::runBake(
      o, *planned, [&](std::int64_t k) { progress.update(k); }, interrupted, &written);
  progress.end();
  if (!baked) {
    if (baked.error().kind == ErrorKind::Interrupted) {
      std::fprintf(stderr, "flurry bake: interrupted; %zu checkpoints written, no manifest\n",
                   written);
      return kInterruptedExit;
    }
    return report(baked.error(), "flurry bake");
  }
  printSummary(o, *baked,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return kOk;
}

}  // namespace

void addBakeCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<bake::BakeOptions>();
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
  cmd->callback([o, exitCode] { *exitCode = runBakeCommand(*o); });
}

}  // namespace flurry::cli
