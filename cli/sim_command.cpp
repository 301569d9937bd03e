// `flurry sim SCENE [--method M] [--dt H] [--steps N | --until T] [--every K] [--dump FILE.csv]`
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/auto_method.h"
#include "cli/commands.h"
#include "cli/scene_loader.h"
#include "render/output_file.h"
#include "sim/simulation.h"

namespace flurry::cli {
namespace {

struct SimOptions {
  std::string scene;
  std::string method;
  double dt = 0;
  std::int64_t steps = -1;
  double until = -1;
  std::int64_t every = 1;
  std::string dump;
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

int runSim(const SimOptions& o) {
  scene::LoadResult loaded = scene::loadSceneFile(o.scene);
  if (!loaded) {
    std::cerr << loaded.error << "\n";
    return kBadInput;
  }
  sim::Model model = std::move(*loaded.model);
  if (!o.method.empty()) {
    auto m = sim::parseMethod(o.method);
    if (!m) {
      std::cerr << "flurry sim: unknown --method '" << o.method << "'; valid: " << sim::methodList()
                << "\n";
      return kBadInput;
    }
    model.method = *m;
    model.autoMethod = false;
  }
  if (!resolveAutoMethod(model, o.scene, o.dump.empty() ? "" : o.dump + ".method.json", o.quiet))
    return kBadInput;
  if (o.dt > 0) model.dt = o.dt;
  if (o.threads > 0) model.threads = o.threads;
  const std::int64_t steps = o.steps >= 0   ? o.steps
                             : o.until >= 0 ? sim::stepsToReach(o.until, model.dt)
                                            : sim::stepsToReach(model.duration, model.dt);

  std::unique_ptr<render::OutputFile> dump;
  if (!o.dump.empty()) {
    dump = std::make_unique<render::OutputFile>(o.dump);
    if (!dump->ok()) {
      std::cerr << "flurry sim: " << dump->error() << "; choose a writable path for --dump\n";
      return kBadInput;
    }
    std::fputs("step,time,id,x,y,z,vx,vy,vz\n", dump->file());
  }

  const auto start = std::chrono::steady_clock::now();
  auto simulation = sim::Simulation::create(model);
  if (dump) writeRows(dump->file(), *simulation);
  for (std::int64_t i = 0; i < steps; ++i) {
    simulation->step();
    if (auto blowUp = simulation->findBlowUp()) {
      std::cerr << o.scene << ": " << sim::describeBlowUp(*blowUp, model) << "\n";
      return kBlowUp;  // the dump's temporary is removed, nothing lands under the target name
    }
    const bool last = i + 1 == steps;
    if (dump && (simulation->stepCount() % o.every == 0 || last))
      writeRows(dump->file(), *simulation);
  }
  if (dump && !dump->commit()) {
    std::cerr << "flurry sim: " << dump->error() << "\n";
    return kBadInput;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    std::fprintf(stderr,
                 "flurry sim: %" PRId64
                 " steps of %s at dt = %g s to t = %g s, %zu particles, "
                 "%.3f s wall%s; state hash %016" PRIx64 "%s%s\n",
                 steps, std::string(sim::methodName(model.method)).c_str(), model.dt,
                 simulation->time(), simulation->particleCount(), wall,
                 cgText(*simulation, steps).c_str(), simulation->stateHash(),
                 dump ? "; wrote " : "", dump ? o.dump.c_str() : "");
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
      ->check(CLI::PositiveNumber)
      ->default_str("the scene's");
  auto* steps = cmd->add_option("--steps", o->steps, "Number of steps to take")
                    ->check(CLI::NonNegativeNumber)
                    ->default_str("duration / dt");
  cmd->add_option("--until", o->until, "Simulate until this time in s")
      ->check(CLI::NonNegativeNumber)
      ->excludes(steps)
      ->default_str("the scene's duration");
  cmd->add_option("--every", o->every, "Dump every K-th step (step 0 and the last always)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--dump", o->dump, "Write the state as CSV: step,time,id,x,y,z,vx,vy,vz (%.17g)")
      ->default_str("no dump");
  cmd->add_option("--threads", o->threads, "Threads for per-particle forces (same results)")
      ->check(CLI::Range(1, 256))
      ->default_str("the scene's, 1");
  cmd->add_flag("--quiet,-q", o->quiet, "No summary line on stderr");
  cmd->callback([o, exitCode] { *exitCode = runSim(*o); });
}

}  // namespace flurry::cli
