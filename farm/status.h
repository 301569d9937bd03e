// `flurry farm status OUT` and `flurry farm gather OUT`: what a plan's jobs have left in OUT,
// read from the files (the truth: a task is done when its outputs are complete, whatever Slurm
// said), and a sweep's runs joined into one CSV and chart.
#pragma once

#include <string>
#include <vector>

#include "farm/plan.h"

namespace flurry::farm {

// One line of the status: a job of the plan and what its files say.
struct TaskStatus {
  enum class State { Done, Missing, Failed } state = State::Missing;
  std::string name;    // "chunk 2", "bake", "clip"
  std::string detail;  // "frames 12:18", the failure record's text, or why it is not done
  int index = -1;      // the array task, or -1 for a single job
};

// The failure record the job's script left (OUT/status/NAME.failed), trimmed; empty if none.
std::string failureText(const FarmPlan& plan, const std::string& name);
// Missing, or Failed with the record's text when the job's script left one.
TaskStatus notDone(const FarmPlan& plan, const std::string& record, TaskStatus status);

// Each of the plan's jobs, in the order they run.
std::vector<TaskStatus> clipStatus(const FarmPlan& plan);
std::vector<TaskStatus> sweepStatus(const FarmPlan& plan);

// "done", "missing", "failed": the status table's word.
const char* stateName(TaskStatus::State state);

// What `flurry farm status` shows: every job of the plan and the line that resubmits what is
// not done (empty when every job is done).
struct FarmStatus {
  std::vector<TaskStatus> tasks;
  int done = 0;
  std::string resubmit;
};
// The plan in OUT/farm.json and what its jobs have left; BadInput for a folder that holds no
// plan (readFarmJson's error).
Result<FarmStatus> farmStatus(const std::string& out);

// A sweep's gather: its runs and which of them have no results.
struct Gathered {
  FarmPlan plan;
  std::vector<int> missing;  // runs without results: then OUT/sweep.csv is not written
  std::string csv;           // OUT/sweep.csv, written when no run is missing
};
// Joins the sweep's runs into OUT/sweep.csv (scene and seed columns first), written through a
// temporary; BadInput for a folder without a plan or with a clip's, Io when the write fails.
// The chart (OUT/sweep.png) is the caller's: study::drawCharts("sweep", OUT).
Result<Gathered> gatherSweep(const std::string& out);

}  // namespace flurry::farm
