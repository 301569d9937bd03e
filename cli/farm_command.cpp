// `flurry farm slurm SCENE --chunks K -o OUT [--throttle N] [--partition P] [--time T]
//  [--every S] [--width W --height H --seed N --threads N] [--flurry PATH]`
// `flurry farm slurm --sweep SWEEP.toml -o OUT [--throttle N] [--partition P] [--time T]`
// `flurry farm status OUT`, `flurry farm gather OUT` (docs/farm.md)
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "base/plural.h"
#include "cli/commands.h"
#include "cli/exit_code.h"
#include "cli/validators.h"
#include "farm/plan.h"
#include "farm/scripts.h"
#include "farm/status.h"
#include "io/output_file.h"
#include "study/outputs.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;
using farm::farmFile;
using farm::FarmOptions;
using farm::FarmPlan;

// `flurry farm status` and `gather` when a job is not done yet (docs/farm.md): not an error of
// the input, which is 2 (BadInput), but work left for a resubmission.
constexpr int kNotDone = 1;

Status makeFolders(const FarmPlan& p) {
  std::error_code ec;
  for (const char* dir : {"", "logs", "status"}) {
    fs::create_directories(farmFile(p, dir), ec);
    if (ec)
      return badInput("cannot create " + farmFile(p, dir) + " (" + ec.message() +
                      "); give a folder you can write, -o OUT");
  }
  return {};
}

// The scripts, then farm.json: each through a temporary name, so a folder with a farm.json
// holds a complete plan.
Status writePlan(const FarmPlan& p) {
  if (Status ok = makeFolders(p); !ok) return ok;
  for (const farm::FarmScript& s : farm::farmScripts(p))
    if (Status ok = io::writeFileAtomically(
            farmFile(p, s.name), std::vector<unsigned char>(s.text.begin(), s.text.end()));
        !ok)
      return ok;
  const std::string json = farm::encodeFarmJson(p);
  return io::writeFileAtomically(farmFile(p, "farm.json"),
                                 std::vector<unsigned char>(json.begin(), json.end()));
}

int runSlurm(const FarmOptions& o) {
  if (o.scene.empty() == o.sweep.empty())
    return report(badInput("give a SCENE with --chunks K, or --sweep SWEEP.toml (one of them)"),
                  "flurry farm slurm");
  if (!o.sweep.empty() && (o.chunks > 0 || o.width > 0 || o.height > 0 || o.seed >= 0))
    return report(badInput("--sweep runs `flurry bench accuracy`: --chunks, --width, --height "
                           "and --seed are a clip's; give the seeds in the sweep file"),
                  "flurry farm slurm");
  Result<FarmPlan> plan = o.sweep.empty() ? farm::planClip(o) : farm::planSweep(o);
  if (!plan) return report(plan.error(), "flurry farm slurm");
  if (Status ok = writePlan(*plan); !ok) return report(ok.error(), "flurry farm slurm");
  const std::size_t tasks =
      plan->kind == FarmPlan::Kind::Clip ? plan->chunks.size() : plan->tasks.size();
  std::cerr << "flurry farm slurm: wrote " << farmFile(*plan, "farm.json") << " and its scripts ("
            << tasks
            << (plan->kind == FarmPlan::Kind::Clip ? " chunks of " + counted(plan->frames, "frame")
                                                   : std::string(" runs"))
            << "); submit the whole chain with:\n";
  std::cout << farm::submitCommand(*plan) << "\n";
  return kOk;
}

void addSlurmCommand(CLI::App* farm, int* exitCode) {
  auto o = std::make_shared<FarmOptions>();
  CLI::App* cmd = farm->add_subcommand(
      "slurm", "Write Slurm batch scripts: bake, render chunks as an array, encode (or a sweep)");
  cmd->add_option("scene", o->scene, "Scene file (.toml)");
  cmd->add_option("--sweep", o->sweep, "A sweep file (.toml): scenes, methods, dts, seeds");
  cmd->add_option("-o,--output,--out", o->out, "Folder for the scripts, farm.json and every output")
      ->required();
  cmd->add_option("--chunks", o->chunks, "Render tasks, each an even share of the frames")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--throttle", o->throttle, "At most N array tasks running at once")
      ->check(CLI::Range(1, 100000))
      ->default_str("no limit");
  cmd->add_option("--partition", o->partition, "Slurm partition of every job")
      ->default_str("the cluster's default");
  cmd->add_option("--time", o->time, "Time limit of each job, as sbatch takes it (1:00:00)")
      ->default_str("the partition's");
  cmd->add_option("--every", o->every, "Seconds of simulated time between the bake's checkpoints")
      ->check(positiveNumber())
      ->capture_default_str();
  cmd->add_option("--width", o->width, "Image width in px, passed to every render")
      ->check(numberIn(1, 16384))
      ->default_str("the scene's");
  cmd->add_option("--height", o->height, "Image height in px, passed to every render")
      ->check(numberIn(1, 16384))
      ->default_str("the scene's");
  cmd->add_option("--seed", o->seed, "Seed for every random choice, replaces the scene's")
      ->check(nonNegativeNumber())
      ->default_str("the scene's");
  cmd->add_option("--threads", o->threads, "Threads of each job (--cpus-per-task, --threads)")
      ->check(numberIn(1, 256))
      ->default_str("1");
  cmd->add_option("--flurry", o->flurry, "The flurry binary the jobs run (on the nodes' path)")
      ->default_str("this one");
  cmd->callback([o, exitCode] { *exitCode = runSlurm(*o); });
}

// The table, then the line that resubmits what is not done.
int runStatus(const std::string& out) {
  Result<farm::FarmStatus> status = farm::farmStatus(out);
  if (!status) return report(status.error(), "flurry farm status");
  for (const farm::TaskStatus& t : status->tasks)
    std::printf("%-10s %-8s %s\n", t.name.c_str(), farm::stateName(t.state), t.detail.c_str());
  if (status->resubmit.empty()) {
    std::printf("all %d done\n", status->done);
    return kOk;
  }
  std::printf("%d of %zu done; resubmit the rest with:\n%s\n", status->done, status->tasks.size(),
              status->resubmit.c_str());
  return kNotDone;
}

int runGather(const std::string& out) {
  Result<farm::Gathered> g = farm::gatherSweep(out);
  if (!g) return report(g.error(), "flurry farm gather");
  if (!g->missing.empty()) {
    std::cerr << "flurry farm gather: runs " << farm::arrayList(g->missing)
              << " have no accuracy.csv (or one without results); run them again with:\n"
              << farm::resubmitCommand(g->plan, g->missing) << "\n";
    return kNotDone;
  }
  if (const study::ChartRun chart = study::drawCharts("sweep", g->plan.out); !chart.drawn)
    std::cerr << "flurry farm gather: the chart was not drawn (" << chart.command
              << " failed; is python3-matplotlib installed?); sweep.csv is complete\n";
  std::cerr << "flurry farm gather: " << g->plan.tasks.size() << " runs into " << g->csv << "\n";
  return kOk;
}

}  // namespace

void addFarmCommand(CLI::App& app, int* exitCode) {
  CLI::App* farm =
      app.add_subcommand("farm", "Past one machine: Slurm batch scripts, their status and retries");
  farm->require_subcommand(1);
  addSlurmCommand(farm, exitCode);
  auto out = std::make_shared<std::string>();
  CLI::App* status = farm->add_subcommand(
      "status", "Which chunks are done, missing or failed; the sbatch line that resubmits them");
  status->add_option("out", *out, "The folder `flurry farm slurm -o` wrote")->required();
  status->callback([out, exitCode] { *exitCode = runStatus(*out); });
  CLI::App* gather = farm->add_subcommand(
      "gather", "A sweep's runs into OUT/sweep.csv and one chart (the gather job runs it)");
  gather->add_option("out", *out, "The folder `flurry farm slurm --sweep -o` wrote")->required();
  gather->callback([out, exitCode] { *exitCode = runGather(*out); });
}

}  // namespace flurry::cli
