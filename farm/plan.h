// What `flurry farm slurm` asks a Slurm cluster to do, settled before any script is written,
// and OUT/farm.json, the plan's record that `flurry farm status` and `flurry farm gather` read
// back. A clip's plan: bake the scene, render its frames in K chunks from the checkpoints,
// encode the clip. A sweep's plan: one `flurry bench accuracy` task per (scene, method, dt,
// seed), gathered into one CSV and one chart.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"

namespace flurry::farm {

// `flurry farm slurm`'s options as given (0 or empty: not given).
struct FarmOptions {
  std::string scene, sweep, out, partition, time, flurry;
  int chunks = 0, throttle = 0, threads = 0, width = 0, height = 0;
  double every = 1;  // s of simulated time between the bake's checkpoints
  std::int64_t seed = -1;
};

// Frames [first, last) of the clip.
struct FarmChunk {
  int index = 0;
  std::int64_t first = 0, last = 0;
};

// One run of the sweep: a scene under one method, dt and seed; its results in dir (beside
// farm.json).
struct SweepTask {
  int index = 0;
  std::string scene, method, dir;
  double dt = 0;
  std::int64_t seed = 0;
};

// Everything the scripts and the status need, with every path absolute: a batch job runs on
// another machine, in another folder.
struct FarmPlan {
  enum class Kind { Clip, Sweep } kind = Kind::Clip;
  std::string out, flurry, partition, time;
  int throttle = 0, threads = 0;
  // A clip: the scene, the render options passed through, the frame count and the chunks.
  std::string scene;
  int width = 0, height = 0;
  double every = 1, fps = 30;
  std::int64_t seed = -1, frames = 0;
  std::vector<FarmChunk> chunks;
  // A sweep: the file it came from, its tasks, and the span each run simulates (0: the scene's).
  std::string sweep;
  double until = 0;
  std::vector<SweepTask> tasks;
};

// The folders and files of OUT, in one place (docs/farm.md lists them).
std::string farmFile(const FarmPlan& plan, const std::string& name);  // OUT/name
std::string bakeDir(const FarmPlan& plan);                            // OUT/bake
std::string framesDir(const FarmPlan& plan);                          // OUT/frames
std::string clipPath(const FarmPlan& plan);                           // OUT/clip.mp4
// What a failed job left for `flurry farm status`: OUT/status/NAME.failed, NAME "bake",
// "encode", "gather" or an array task's taskName.
std::string failedRecord(const FarmPlan& plan, const std::string& name);
std::string taskName(int index);  // "task_0003"

// K chunks of n frames as even as whole frames allow: chunk i is [i n / K, (i + 1) n / K).
std::vector<FarmChunk> splitFrames(std::int64_t frames, int chunks);

// A clip's plan from the options: the scene loaded and its frame count settled as `flurry
// render` would with the same options. BadInput naming the option or the scene's key.
Result<FarmPlan> planClip(const FarmOptions& o);
// A sweep's plan from its TOML file (keys in docs/farm.md); every scene loaded and checked.
Result<FarmPlan> planSweep(const FarmOptions& o);

// The sweep file's tasks into plan (kind Sweep); BadInput at the key's file:line:col.
Status readSweepFile(const std::string& path, FarmPlan& plan);

std::string encodeFarmJson(const FarmPlan& plan);
// Reads OUT/farm.json back; BadInput located at the file, naming the field.
Result<FarmPlan> readFarmJson(const std::string& out);

// Refuses a text a script's `#SBATCH` line would not carry as written (-o OUT in --output,
// --partition, --time): a blank, a quote, a control character (a new line starts another
// line), '#' (sbatch reads the rest as a comment), '\' (an escape; in --output it also turns
// the file name's patterns off), '%' (a pattern) or '$'. BadInput naming `what` and the
// character, e.g. "-o /x/s#1: '#' cannot be in ...".
Status checkSbatchText(const std::string& what, const std::string& text);

// Refuses an input of the farm that is not a regular file, by stat() before anything opens
// it (a FIFO would hang the read, a folder reads as empty): "PATH: is a folder, not a
// sweep file". `what` names what it should be ("sweep file", "farm.json").
Status checkRegularFile(const std::string& path, const std::string& what);

// "0-3,7,9-10": the indices, ascending, with runs joined, as sbatch --array takes them.
std::string arrayList(std::vector<int> indices);

}  // namespace flurry::farm
