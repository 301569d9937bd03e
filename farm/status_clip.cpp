// The status of a clip's plan: the bake (its manifest), each chunk (its record and every frame
// hashing as recorded: the test `flurry render` itself makes before it skips a chunk), the clip.
#include <filesystem>

#include "bake/chunk_record.h"
#include "bake/manifest.h"
#include "farm/status.h"
#include "pipeline/render_plan.h"

namespace flurry::farm {
namespace {

namespace fs = std::filesystem;
using State = TaskStatus::State;

// What the chunks' records must say: the render's own identity (chunkIdentity) under the options
// the render script gives. Planned once, for the first chunk: the identity is the same for every
// range but for its first and last frame, and a plan from the bake loads one checkpoint.
Result<bake::ChunkRecord> wantedChunk(const FarmPlan& plan) {
  pipeline::RenderOptions o;
  o.scene = plan.scene, o.from = bakeDir(plan), o.frames = framesDir(plan);
  o.frameRange =
      std::to_string(plan.chunks.front().first) + ":" + std::to_string(plan.chunks.front().last);
  o.width = plan.width, o.height = plan.height, o.threads = plan.threads;
  Result<pipeline::RenderPlan> planned = pipeline::planRender(o);
  if (!planned) return planned.error();
  return pipeline::chunkIdentity(o, *planned);
}

TaskStatus chunkStatus(const FarmPlan& plan, const FarmChunk& c,
                       const Result<bake::ChunkRecord>& want) {
  TaskStatus s{State::Done, "chunk " + std::to_string(c.index),
               "frames " + std::to_string(c.first) + ":" + std::to_string(c.last), c.index};
  std::string why;
  if (want) {
    bake::ChunkRecord range = *want;
    range.first = c.first, range.last = c.last;
    why = bake::whyRenderAgain(range, framesDir(plan));
  } else {
    why = want.error().text();
  }
  if (why.empty()) return s;
  // A failure record says why the last run failed; without one, what is missing says it.
  const TaskStatus failed = notDone(plan, taskName(c.index), s);
  if (failed.state == State::Failed) return failed;
  s.state = State::Missing, s.detail += ": " + why;
  return s;
}

// The clip is out of date when a chunk's frames were rendered again after it was encoded (a
// retry after the encode ran): the newest chunk record is younger than the clip.
std::string clipOutOfDate(const FarmPlan& plan) {
  std::error_code ec;
  const auto clipTime = fs::last_write_time(clipPath(plan), ec);
  if (ec) return {};
  for (const FarmChunk& c : plan.chunks) {
    const auto recordTime =
        fs::last_write_time(bake::chunkRecordPath(framesDir(plan), c.first, c.last), ec);
    if (!ec && recordTime > clipTime)
      return "older than chunk " + std::to_string(c.index) + "'s frames: encode again";
  }
  return {};
}

}  // namespace

std::vector<TaskStatus> clipStatus(const FarmPlan& plan) {
  std::vector<TaskStatus> all;
  const bool baked = bool(bake::readManifest(bakeDir(plan)));
  TaskStatus bake{State::Done, "bake", bake::manifestPath(bakeDir(plan))};
  if (!baked) bake = notDone(plan, "bake", bake);
  all.push_back(bake);
  const Result<bake::ChunkRecord> want =
      baked ? wantedChunk(plan) : Result<bake::ChunkRecord>(badInput("waits for the bake"));
  for (const FarmChunk& c : plan.chunks) all.push_back(chunkStatus(plan, c, want));
  TaskStatus clip{State::Done, "clip", clipPath(plan)};
  if (!fs::exists(clipPath(plan))) {
    clip = notDone(plan, "encode", clip);
  } else if (const std::string stale = clipOutOfDate(plan); !stale.empty()) {
    clip.state = State::Missing, clip.detail += ": " + stale;
  }
  all.push_back(clip);
  return all;
}

}  // namespace flurry::farm
