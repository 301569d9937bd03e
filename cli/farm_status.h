// `flurry farm status OUT` and `flurry farm gather OUT`: what a plan's jobs have left in OUT,
// read from the files (the truth: a task is done when its outputs are complete, whatever Slurm
// said), and a sweep's runs joined into one CSV and chart.
#pragma once

#include <string>
#include <vector>

#include "cli/farm_plan.h"

namespace flurry::cli {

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

// Prints the table and the resubmission line; 0 when every job is done, 1 otherwise, 2 for a
// folder that holds no plan.
int runFarmStatus(const std::string& out);
// Joins the sweep's runs into OUT/sweep.csv (scene and seed columns first) and draws
// OUT/sweep.png; 1 naming the runs that have no results.
int runFarmGather(const std::string& out);

}  // namespace flurry::cli
