// The status of a clip's plan: the bake (its manifest), each chunk (its record and its frames),
// the clip. Before `flurry render` writes and reads chunk records (issue 20, part A) this checks
// that the files are there; their hashes are checked through part A's reader once it lands.
#include <cstdio>
#include <filesystem>

#include "cli/farm_status.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;
using State = TaskStatus::State;

std::string framePath(const FarmPlan& plan, std::int64_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05lld.png", static_cast<long long>(k));
  return (fs::path(framesDir(plan)) / name).string();
}

// Why the chunk is not done, or empty.
std::string whyNotDone(const FarmPlan& plan, const FarmChunk& c) {
  const std::string record = (fs::path(framesDir(plan)) / ("chunk_" + std::to_string(c.first) +
                                                           "_" + std::to_string(c.last) + ".json"))
                                 .string();
  if (!fs::is_regular_file(record)) return "no chunk record " + record;
  for (std::int64_t k = c.first; k < c.last; ++k)
    if (!fs::is_regular_file(framePath(plan, k))) return framePath(plan, k) + " is missing";
  return {};
}

}  // namespace

std::vector<TaskStatus> clipStatus(const FarmPlan& plan) {
  std::vector<TaskStatus> all;
  const std::string manifest = (fs::path(bakeDir(plan)) / "manifest.json").string();
  TaskStatus baked{State::Done, "bake", manifest};
  if (!fs::is_regular_file(manifest)) baked = notDone(plan, "bake", baked);
  all.push_back(baked);
  for (const FarmChunk& c : plan.chunks) {
    TaskStatus s{State::Done, "chunk " + std::to_string(c.index),
                 "frames " + std::to_string(c.first) + ":" + std::to_string(c.last), c.index};
    const std::string why = whyNotDone(plan, c);
    if (!why.empty()) {
      TaskStatus failed = notDone(plan, taskName(c.index), s);
      s.state = State::Missing, s.detail += ": " + why;
      if (failed.state == State::Failed) s = failed;
    }
    all.push_back(s);
  }
  TaskStatus clip{State::Done, "clip", clipPath(plan)};
  if (!fs::exists(clipPath(plan))) clip = notDone(plan, "encode", clip);
  all.push_back(clip);
  return all;
}

}  // namespace flurry::cli
