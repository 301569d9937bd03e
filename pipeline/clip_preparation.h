// What a render needs before its first frame, from one pass over the clip: each frame's drawn box
// (to fit the camera of a scene without [render.camera]), the plots' series (their axes span the
// whole clip), and the frames themselves, kept when they fit kKeptFramesBytes, so that the drawing
// replays them instead of simulating the clip a second time. `flurry regress` keeps its cases'
// frames the same way. A scene with a camera and no plot needs no pass: its feed simulates as it
// draws.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "base/error.h"
#include "pipeline/simulation_feed.h"
#include "render/plot.h"
#include "sim/clip_bounds.h"
#include "sim/draw_list.h"
#include "sim/model.h"
#include "sim/simulation.h"

namespace flurry::pipeline {

// The most the kept frames' draw lists may take: more, and the feed simulates them again.
inline constexpr double kKeptFramesBytes = 256e6;

struct ClipRequest {
  double start = 0, fps = 30;  // frame k shows the state at start + k / fps s
  std::int64_t frames = 0;     // the clip's frame count
  bool boxes = false;          // each frame's drawn box, for the camera
  std::vector<render::Plot> plots;
  // Frames to keep (draw list, stats, state hash), ascending; the pass ends at the last needed.
  std::vector<std::int64_t> keep;
  bool energies = false;  // the kept frames' Stats with energies
  // Without kept frames: the frame whose state is saved (a checkpoint in memory) for the feed to
  // resume from, so that the drawing does not simulate the prewarm again; < 0: none.
  std::int64_t resumeAt = -1;
};

struct PreparedFrame {
  std::int64_t index = 0;
  double time = 0;  // simulated s
  sim::DrawList list;
  SimulationFeed::Stats stats;
  std::uint64_t stateHash = 0;
};

struct PreparedClip {
  sim::ClipBounds bounds;                  // with `boxes`: frame f's box, f < frames simulated
  std::vector<render::PlotSeries> series;  // one per plot
  std::vector<PreparedFrame> frames;       // the kept ones simulated, ascending
  std::vector<unsigned char> resume;       // the checkpoint at frame resumeAt (sim/checkpoint.h)
  // OK, or why the pass ended early: BlowUp (the feed's message: the step, the particle and the
  // first frame not drawn) with its simulated time, or Interrupted.
  Status end;
  double blowUpTime = 0;
};

// The frames [first, last) to keep when their draw lists fit `budget` bytes (estimated from the
// model's particle and spring counts), else none.
std::vector<std::int64_t> framesToKeep(const sim::Model& model, std::int64_t first,
                                       std::int64_t last, double budget = kKeptFramesBytes);

// One pass of `model` from t = 0 through the frames the request needs. `progress(k, t)`: k frames
// done, the run at t simulated s (called after each frame, and after each step before the
// first, which is the prewarm's); `stop` is polled between steps.
PreparedClip prepareClip(const sim::Model& model, const ClipRequest& request,
                         const sim::StopToken& stop,
                         const std::function<void(std::int64_t, double)>& progress = {});

// The plots' series alone, at the frame times start + k / fps, k < frames (a --compare tile's,
// under its own model): a pass that keeps nothing else. Interrupted when `stop` says so.
Result<std::vector<render::PlotSeries>> recordSeries(const sim::Model& model,
                                                     const std::vector<render::Plot>& plots,
                                                     double start, double fps, std::int64_t frames,
                                                     const sim::StopToken& stop = {});

}  // namespace flurry::pipeline
