#include "farm/status.h"

#include <cstdio>
#include <filesystem>

#include "farm/scripts.h"
#include "io/output_file.h"

namespace flurry::farm {
namespace {

namespace fs = std::filesystem;
using State = TaskStatus::State;

// The line that submits what is not done: the whole chain when its first job (the bake) is
// not done, else the array tasks not done and the final job after them, else the final job.
std::string resubmission(const FarmPlan& plan, const std::vector<TaskStatus>& all) {
  std::vector<int> tasks;
  bool rest = false;
  for (const TaskStatus& t : all) {
    if (t.state == State::Done) continue;
    if (t.name == "bake") return submitCommand(plan);
    if (t.index >= 0) tasks.push_back(t.index);
    rest = true;
  }
  return rest ? resubmitCommand(plan, tasks) : std::string();
}

}  // namespace

std::string failureText(const FarmPlan& plan, const std::string& name) {
  const std::string path = failedRecord(plan, name);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return {};
  // Checked before it is opened: a FIFO in its place would hang the status.
  if (Status ok = checkRegularFile(path, "failure record"); !ok) return ok.error().text();
  Result<std::vector<unsigned char>> bytes = io::readFile(path);
  if (!bytes) return "a failure record that cannot be read: " + path;
  std::string text(bytes->begin(), bytes->end());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

TaskStatus notDone(const FarmPlan& plan, const std::string& record, TaskStatus status) {
  const std::string failure = failureText(plan, record);
  if (failure.empty()) {
    status.state = State::Missing;
    return status;
  }
  status.state = State::Failed;
  status.detail += (status.detail.empty() ? "" : "; ") + failure;
  return status;
}

std::vector<TaskStatus> sweepStatus(const FarmPlan& plan) {
  std::vector<TaskStatus> all;
  for (const SweepTask& t : plan.tasks) {
    char detail[512];
    std::snprintf(detail, sizeof detail, "%s %s dt %.9g seed %lld",
                  fs::path(t.scene).filename().c_str(), t.method.c_str(), t.dt,
                  static_cast<long long>(t.seed));
    TaskStatus s{State::Done, "run " + std::to_string(t.index), detail, t.index};
    // bench writes accuracy.csv through a temporary name: present means complete.
    if (!fs::is_regular_file(fs::path(farmFile(plan, t.dir)) / "accuracy.csv"))
      s = notDone(plan, taskName(t.index), s);
    all.push_back(s);
  }
  TaskStatus csv{State::Done, "sweep.csv", farmFile(plan, "sweep.csv")};
  if (!fs::is_regular_file(farmFile(plan, "sweep.csv"))) csv = notDone(plan, "gather", csv);
  all.push_back(csv);
  return all;
}

const char* stateName(TaskStatus::State s) {
  switch (s) {
    case State::Done:
      return "done";
    case State::Missing:
      return "missing";
    case State::Failed:
      return "failed";
  }
  return "?";  // not reached: every state is a case above
}

Result<FarmStatus> farmStatus(const std::string& out) {
  Result<FarmPlan> plan = readFarmJson(out);
  if (!plan) return plan.error();
  FarmStatus status;
  status.tasks = plan->kind == FarmPlan::Kind::Clip ? clipStatus(*plan) : sweepStatus(*plan);
  for (const TaskStatus& t : status.tasks) status.done += t.state == State::Done;
  status.resubmit = resubmission(*plan, status.tasks);
  return status;
}

}  // namespace flurry::farm
