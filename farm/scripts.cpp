#include "farm/scripts.h"

#include <cstdio>

#include "json/json.h"

namespace flurry::farm {
namespace {

const char* arrayScript(const FarmPlan& p) {
  return p.kind == FarmPlan::Kind::Clip ? "render.sbatch" : "sweep.sbatch";
}
const char* finalScript(const FarmPlan& p) {
  return p.kind == FarmPlan::Kind::Clip ? "encode.sbatch" : "gather.sbatch";
}

// "%N" for --throttle N: at most N tasks of the array run at once.
std::string throttle(const FarmPlan& p) {
  if (p.throttle <= 0) return {};
  std::string s(1, '%');  // appended: GCC 12 warns falsely (-Wrestrict) on "%" + string
  return s.append(std::to_string(p.throttle));
}

// The #SBATCH lines every script shares, its log under OUT/logs/, and the variables the body
// uses. `log` is Slurm's file name pattern: %j the job, %A_%a an array's job and task.
std::string header(const FarmPlan& p, const std::string& job, const std::string& log,
                   const std::string& what) {
  std::string s = "#!/bin/bash\n# " + what +
                  "\n# Written by `flurry farm slurm` (docs/farm.md); OUT/farm.json is its plan.\n";
  s += "#SBATCH --job-name=flurry-" + job + "\n";
  s += "#SBATCH --output=" + p.out + "/logs/" + log + "\n";
  if (!p.partition.empty()) s += "#SBATCH --partition=" + p.partition + "\n";
  if (!p.time.empty()) s += "#SBATCH --time=" + p.time + "\n";
  if (p.threads > 0) s += "#SBATCH --cpus-per-task=" + std::to_string(p.threads) + "\n";
  return s;
}

// The body's start: strict mode, the paths, and record_failure, which leaves
// OUT/status/NAME.failed (exit status, job, log and the log's last line: flurry's error) for
// `flurry farm status`; it is written to a temporary name and renamed, as every output is. The
// files stay the truth: a chunk with a failure record whose frames are complete (a later run)
// is done.
std::string prologue(const FarmPlan& p) {
  return "set -euo pipefail\nflurry=" + shellQuote(p.flurry) + "\nout=" + shellQuote(p.out) +
         "\n"
         "record_failure() {  # NAME STATUS LOG\n"
         "  mkdir -p \"$out/status\"\n"
         "  printf 'exit %s, job %s, log %s: %s\\n' \"$2\" \"${SLURM_JOB_ID:-none}\" \"$3\" \\\n"
         "    \"$(tail -n 1 \"$3\" 2>/dev/null || true)\" \\\n"
         "    >\"$out/status/$1.failed.tmp-$$\"\n"
         "  mv \"$out/status/$1.failed.tmp-$$\" \"$out/status/$1.failed\"\n"
         "}\n";
}

// Runs the command line `command`; on failure records it under `name` and exits with its
// status.
std::string runRecorded(const std::string& command, const std::string& name,
                        const std::string& log) {
  return "rm -f \"$out/status/" + name + ".failed\"\nstatus=0\n" + command +
         " || status=$?\n"
         "if [ \"$status\" -ne 0 ]; then record_failure " +
         name + " \"$status\" \"" + log + "\"; fi\nexit \"$status\"\n";
}

std::string taskName() {
  return "task_$(printf %04d \"$SLURM_ARRAY_TASK_ID\")";
}
std::string taskLog(const std::string& prefix) {
  return "$out/logs/" + prefix + "_${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}.log";
}
std::string noSuchTask(const FarmPlan& p, std::size_t count) {
  return "  *) echo \"" + std::string(arrayScript(p)) +
         ": no task ${SLURM_ARRAY_TASK_ID}; the plan has 0-" + std::to_string(count - 1) +
         "\" >&2; exit 2 ;;\nesac\n";
}

std::string bakeScript(const FarmPlan& p) {
  std::string s = header(p, "bake", "bake_%j.log", "Bakes the checkpoints, then the chain runs.");
  s += prologue(p);
  s += "# The chain is submitted when the bake starts, each job held until the one before it\n"
       "# succeeded (afterok): the render array after this bake, the encode after every chunk.\n"
       "# If the bake fails, Slurm cancels both (DependencyParameters=kill_invalid_depend) or\n"
       "# leaves them pending with reason DependencyNeverSatisfied: scancel them.\n"
       "render=$(sbatch --parsable --dependency=afterok:\"$SLURM_JOB_ID\" \"$out/render.sbatch\")\n"
       "render=${render%%;*}\n"
       "encode=$(sbatch --parsable --dependency=afterok:\"$render\" \"$out/encode.sbatch\")\n"
       "echo \"flurry farm: bake job $SLURM_JOB_ID, render array $render, encode job "
       "${encode%%;*}\"\n";
  std::string bake = "\"$flurry\" bake " + shellQuote(p.scene) + " --every " +
                     json::exact(p.every) + " -o \"$out/bake\" -q";
  if (p.seed >= 0) bake += " --seed " + std::to_string(p.seed);
  if (p.threads > 0) bake += " --threads " + std::to_string(p.threads);
  return s + runRecorded(bake, "bake", "$out/logs/bake_${SLURM_JOB_ID}.log");
}

std::string renderScript(const FarmPlan& p) {
  std::string s = header(p, "render", "render_%A_%a.log",
                         "Renders one chunk of frames from the bake's checkpoints.");
  s += "#SBATCH --array=0-" + std::to_string(p.chunks.size() - 1) + throttle(p) + "\n";
  s += prologue(p) + "case \"${SLURM_ARRAY_TASK_ID:?submit it with sbatch --array}\" in\n";
  for (const FarmChunk& c : p.chunks)
    s += "  " + std::to_string(c.index) + ") range=" + std::to_string(c.first) + ":" +
         std::to_string(c.last) + " ;;\n";
  s += noSuchTask(p, p.chunks.size());
  // A chunk whose record and frames are intact is skipped by the render itself.
  std::string render = "\"$flurry\" render " + shellQuote(p.scene) +
                       " --frame-range \"$range\" --from \"$out/bake\" --frames \"$out/frames\" -q";
  if (p.width > 0) render += " --width " + std::to_string(p.width);
  if (p.height > 0) render += " --height " + std::to_string(p.height);
  if (p.threads > 0) render += " --threads " + std::to_string(p.threads);
  return s + runRecorded(render, taskName(), taskLog("render"));
}

std::string encodeScript(const FarmPlan& p) {
  std::string s = header(p, "encode", "encode_%j.log", "Encodes the frames into OUT/clip.mp4.");
  s += prologue(p);
  const std::string encode =
      "\"$flurry\" encode \"$out/frames/frame_%05d.png\" -o \"$out/clip.mp4\" --fps " +
      json::exact(p.fps) + " -q";
  return s + runRecorded(encode, "encode", "$out/logs/encode_${SLURM_JOB_ID}.log");
}

std::string sweepScript(const FarmPlan& p) {
  std::string s = header(p, "sweep", "sweep_%A_%a.log",
                         "One run of the sweep: `flurry bench accuracy` at one method, dt, seed.");
  s += "#SBATCH --array=0-" + std::to_string(p.tasks.size() - 1) + throttle(p) + "\n";
  s += prologue(p) + "case \"${SLURM_ARRAY_TASK_ID:?submit it with sbatch --array}\" in\n";
  for (const SweepTask& t : p.tasks)
    s += "  " + std::to_string(t.index) + ") scene=" + shellQuote(t.scene) +
         " method=" + shellQuote(t.method) + " dt=" + json::exact(t.dt) +
         " seed=" + std::to_string(t.seed) + " dir=" + shellQuote(t.dir) + " ;;\n";
  s += noSuchTask(p, p.tasks.size());
  std::string bench =
      "\"$flurry\" bench accuracy \"$scene\" --methods \"$method\" --dts \"$dt\" --seed "
      "\"$seed\" -o \"$out/$dir\" --no-plot";
  if (p.until > 0) bench += " --until " + json::exact(p.until);
  return s + runRecorded(bench, taskName(), taskLog("sweep"));
}

std::string gatherScript(const FarmPlan& p) {
  std::string s = header(p, "gather", "gather_%j.log",
                         "Gathers the sweep's runs into OUT/sweep.csv and OUT/sweep.png.");
  s += prologue(p);
  return s + runRecorded("\"$flurry\" farm gather \"$out\"", "gather",
                         "$out/logs/gather_${SLURM_JOB_ID}.log");
}

}  // namespace

std::string shellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<FarmScript> farmScripts(const FarmPlan& p) {
  if (p.kind == FarmPlan::Kind::Clip)
    return {{"bake.sbatch", bakeScript(p)},
            {"render.sbatch", renderScript(p)},
            {"encode.sbatch", encodeScript(p)}};
  return {{"sweep.sbatch", sweepScript(p)}, {"gather.sbatch", gatherScript(p)}};
}

std::string submitCommand(const FarmPlan& p) {
  if (p.kind == FarmPlan::Kind::Clip) return "sbatch " + shellQuote(farmFile(p, "bake.sbatch"));
  std::vector<int> all;
  for (const SweepTask& t : p.tasks) all.push_back(t.index);
  return resubmitCommand(p, all);
}

std::string resubmitCommand(const FarmPlan& p, const std::vector<int>& tasks) {
  if (tasks.empty()) return "sbatch " + shellQuote(farmFile(p, finalScript(p)));
  return "jid=$(sbatch --parsable --array=" + arrayList(tasks) + throttle(p) + " " +
         shellQuote(farmFile(p, arrayScript(p))) + ") && " +
         "sbatch --dependency=afterok:${jid%%;*} " + shellQuote(farmFile(p, finalScript(p)));
}

}  // namespace flurry::farm
