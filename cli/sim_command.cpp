// `flurry sim SCENE [--method M] [--dt H] [--steps N | --until T] [--every K] [--dump FILE.csv]
//  [--load-state FILE] [--save-state FILE]`
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "bake/checkpoint_file.h"
#include "base/plural.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/validators.h"
#include "io/output_file.h"
#include "pipeline/memory_limit.h"
#include "scene/model_overrides.h"
#include "scene/scene_loader.h"
#include "sim/memory.h"
#include "sim/simulation.h"
#include "study/auto_method.h"

namespace flurry::cli {
namespace {

struct SimOptions {
  std::string scene;
  std::string method;
  double dt = 0;
  std::int64_t steps = -1;
  double until = -1;
  std::int64_t every = 1;
  std::string dump, loadState, saveState, maxMemory;
  int threads = 0;
  bool quiet = false;
};

void writeRows(std::FILE* out, const sim::Simulation& s) {
  const std::int64_t step = s.stepCount();
  const double t = s.time();
  for (std::size_t i = 0; i < s.particleCount(); ++i) {
    if (!s.isAlive(i)) continue;  // empty emitter slots
    sim::Vec3 x = s.position(i), v = s.velocity(i);
    std::fprintf(out, "%" PRId64 ",%.17g,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", step, t, i,
                 x.x(), x.y(), x.z(), v.x(), v.y(), v.z());
  }
}

std::string cgText(const sim::Simulation& s, std::int64_t steps) {
  if (s.solverIterations() == 0 || steps == 0) return "";
  char text[64];
  std::snprintf(text, sizeof text, ", %.1f CG iterations per step",
                double(s.solverIterations()) / double(steps));
  return text;
}

// The options may ask for more steps than one run takes (sim::kMaxSteps); the scene's own span was
// checked when it loaded.
Status checkRunLength(const SimOptions& o, const sim::Model& model) {
  if (double(o.steps) > sim::kMaxSteps)
    return badInput("--steps " + std::to_string(o.steps) + " is more than one run takes (1e9)");
  if (o.until >= 0) return sim::checkStepCount("--until", o.until, model.dt);
  return sim::checkStepCount("duration", model.duration, model.dt);
}

int runSim(const SimOptions& o) {
  catchInterrupts();  // Ctrl-C ends the run cleanly: no dump or checkpoint half-written
  scene::LoadResult loaded = scene::loadSceneFile(o.scene);
  if (!loaded) return report(loaded.error(), "flurry sim");
  sim::Model model = std::move(loaded->model);
  if (Status ok = scene::overrideMethod(o.method, model); !ok)
    return report(ok.error(), "flurry sim");
  // Before the auto method's choice, as render, bake and regress do: --dt with method = "auto"
  // is refused, not run through the study and then silently replaced.
  if (Status ok = scene::overrideDt(o.dt, model, "--dt", "--method", loaded->at("method")); !ok)
    return report(ok.error(), "flurry sim");
  if (Status chosen = study::resolveAutoMethod(model, loaded->at("method"),
                                               o.dump.empty() ? "" : o.dump + ".method.json",
                                               o.quiet, interrupted);
      !chosen)
    return report(chosen.error(), "flurry sim");
  if (o.threads > 0) model.threads = o.threads;
  if (Status ok = checkRunLength(o, model); !ok) return report(ok.error(), "flurry sim");
  const sim::MemoryEstimate need = sim::estimateMemory(model, 0);
  if (Status ok = pipeline::checkMemory(
          pipeline::kSimProcessBytes + need.total(),
          o.maxMemory.empty() ? 0 : pipeline::parseByteSize(o.maxMemory), need.largest());
      !ok)
    return report(badInput(o.scene + ": " + ok.error().message), "flurry sim");
  const auto start = std::chrono::steady_clock::now();
  auto simulation = sim::Simulation::create(model);
  if (!o.loadState.empty()) {
    if (auto info = bake::loadCheckpointFile(o.loadState, *simulation); !info)
      return report(info.error(), "flurry sim");
  }
  // --until and the scene's duration are times from the simulation's start; --steps counts on
  // from the loaded state.
  const std::int64_t end = o.steps >= 0   ? simulation->stepCount() + o.steps
                           : o.until >= 0 ? sim::stepsToReach(o.until, model.dt)
                                          : sim::stepsToReach(model.duration, model.dt);
  // (--steps cannot end before it: a checkpoint's step is below 2^53, checkStateValues.)
  if (o.steps < 0 && end < simulation->stepCount()) {
    std::ostringstream why;
    why << "--until " << (o.until >= 0 ? o.until : model.duration)
        << " s is before the checkpoint's time, " << simulation->time()
        << " s; give a later --until";
    return report(badInput(why.str()), "flurry sim");
  }
  const std::int64_t steps = end - simulation->stepCount();

  std::unique_ptr<io::OutputFile> dump;
  if (!o.dump.empty()) {
    dump = std::make_unique<io::OutputFile>(o.dump);
    if (!dump->ok()) {
      std::cerr << "flurry sim: " << dump->error().message
                << "; choose a writable path for --dump\n";
      return kBadInput;
    }
    std::fputs("step,time,id,x,y,z,vx,vy,vz\n", dump->file());
  }

  if (dump) writeRows(dump->file(), *simulation);
  // To each dumped step (every K-th, and the last), or straight to the end without a dump.
  while (simulation->stepCount() < end) {
    const std::int64_t next =
        dump ? std::min(end, (simulation->stepCount() / o.every + 1) * o.every) : end;
    const Status reached = simulation->advanceTo(next, interrupted);
    if (!reached && reached.error().kind == ErrorKind::Interrupted) {
      // The dump's temporary is removed: a CSV cut short is not a result.
      std::fprintf(stderr,
                   "flurry sim: interrupted at step %" PRId64 " (t = %g s); nothing written\n",
                   simulation->stepCount(), simulation->time());
      return kInterruptedExit;
    }
    if (!reached) {
      std::cerr << o.scene << ": " << reached.error().message << "\n";
      return kBlowUp;  // the dump's temporary is removed, nothing lands under the target name
    }
    if (dump) writeRows(dump->file(), *simulation);
  }
  if (dump)
    if (Status written = dump->commit(); !written) return report(written.error(), "flurry sim");
  if (!o.saveState.empty()) {
    if (Status saved = bake::saveCheckpointFile(o.saveState, *simulation); !saved)
      return report(saved.error().kind == ErrorKind::Io
                        ? saved.error()
                        : badInput(saved.error().message + "; choose a writable --save-state"),
                    "flurry sim");
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    std::fprintf(stderr,
                 "flurry sim: %s of %s at dt = %g s to t = %g s, %s, "
                 "%.3f s wall%s; state hash %016" PRIx64 "%s%s%s%s\n",
                 counted(steps, "step").c_str(), std::string(sim::methodName(model.method)).c_str(),
                 model.dt, simulation->time(),
                 counted(std::int64_t(simulation->particleCount()), "particle").c_str(), wall,
                 cgText(*simulation, steps).c_str(), simulation->stateHash(),
                 dump ? "; wrote " : "", dump ? o.dump.c_str() : "",
                 o.saveState.empty() ? "" : "; saved the state to ", o.saveState.c_str());
  }
  return kOk;
}

}  // namespace

void addSimCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Simulate a scene without any graphics; dump CSV");
  cmd->add_option("scene", o->scene, "Scene file (.toml)")->required();
  cmd->add_option("--method", o->method, "Integrator, overrides the scene: " + sim::methodList())
      ->default_str("the scene's");
  cmd->add_option("--dt", o->dt, "Time step in s, overrides the scene")
      ->check(positiveNumber())
      ->default_str("the scene's");
  auto* steps = cmd->add_option("--steps", o->steps, "Number of steps to take")
                    ->check(nonNegativeNumber())
                    ->default_str("duration / dt");
  cmd->add_option("--until", o->until, "Simulate until this time in s")
      ->check(nonNegativeNumber())
      ->excludes(steps)
      ->default_str("the scene's duration");
  cmd->add_option("--every", o->every, "Dump every K-th step (step 0 and the last always)")
      ->check(positiveNumber())
      ->capture_default_str();
  cmd->add_option("--dump", o->dump, "Write the state as CSV: step,time,id,x,y,z,vx,vy,vz (%.17g)")
      ->check(fileNameEnding(".csv", "CSV") & replaceableOutput())
      ->default_str("no dump");
  cmd->add_option("--threads", o->threads, "Threads for per-particle forces (same results)")
      ->check(numberIn(1, 256))
      ->default_str("the scene's, 1");
  cmd->add_option("--load-state", o->loadState,
                  "Start from a checkpoint that --save-state wrote (same scene, seed and dt)")
      ->default_str("start at t = 0");
  cmd->add_option("--save-state", o->saveState,
                  "Write a checkpoint of the final state (binary; docs/commands.md)")
      ->check(replaceableOutput())
      ->default_str("none");
  cmd->add_option("--max-memory", o->maxMemory,
                  "Refuse a scene estimated to need more memory than this (512M, 4G)")
      ->check(byteSize())
      ->default_str("the machine's memory");
  cmd->add_flag("--quiet,-q", o->quiet, "No summary line on stderr");
  cmd->callback([o, exitCode] { *exitCode = runSim(*o); });
}

}  // namespace flurry::cli
