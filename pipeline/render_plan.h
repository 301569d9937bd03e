// What `flurry render` will do, settled from the scene file and the options before any output
// is opened: the scene with the options applied, the checkpoint it resumes from, the frames it
// writes, a still's, a sheet's or a --compare's layout, and the memory it will need.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bake/chunk_record.h"
#include "bake/manifest.h"
#include "base/error.h"
#include "pipeline/clip_preparation.h"
#include "pipeline/encode_options.h"
#include "pipeline/tile_layout.h"
#include "render/view.h"
#include "scene/scene_loader.h"
#include "sim/model.h"
#include "sim/simulation.h"

namespace flurry::pipeline {

// `flurry render`'s options as given (0 or empty: the scene's own).
struct RenderOptions {
  std::string scene, frames, frameRange, gl = "auto", loadState, maxMemory, method, title, sheet,
                                         compare, from;
  EncodeOptions video;
  int width = 0, height = 0, threads = 0;
  double fps = 0, duration = 0, prewarm = -1, dt = 0, speed = 1, at = -1;
  std::int64_t seed = -1;
  bool noMsaa = false, quiet = false;
  // How the plan's messages name the method and dt options: the command line's by default.
  // `flurry regress` names a case's keys, with `context` ("case 'x': ") before a message about
  // them and `dtAt` where its dt was given.
  struct Source {
    std::string method = "--method", dt = "--dt", dtRemedy = "--method", context;
    SourceLocation dtAt;
  } source;
};

// What a render will do, settled before any output is opened: the scene with the options
// applied, the checkpoint it resumes from, and the frames [first, last) it writes.
struct RenderPlan {
  scene::Scene scene;
  render::View view;          // a tile's size, for --sheet and --compare
  int columns = 0, rows = 0;  // --sheet and --compare; 0: none
  TileLayout layout;          // --sheet and --compare: the whole frame and its tiles
  std::vector<std::int64_t> sheetFrames;
  std::vector<sim::Model> compared;  // --compare: the scene's model under each choice
  std::vector<std::string> comparedLabels;
  // --compare: each tile's plot series and, when they fit, its frames kept (prepareRender's).
  std::vector<std::vector<render::PlotSeries>> tileSeries;
  std::vector<std::shared_ptr<const PreparedClip>> tilePrepared;
  // The scene's model as its file says, where --method or --dt changed scene.model: the run the
  // scene's camera was made for (pipeline/framing.h).
  std::optional<sim::Model> own;
  float zoom = 1;  // the factor the scene's camera was zoomed out by to hold the rendered motion
  double duration = 0, start = 0;
  // Frames per second of simulated time: the clip's fps over --speed (0.25: 4 frames for each
  // 1/fps of simulated time, slow motion at the clip's fps).
  double simFps = 30;
  std::unique_ptr<sim::Simulation> resumed;
  std::int64_t first = 0, last = 0;
  // --from DIR: the bake's manifest (its seed, method and dt are the render's; its box frames a
  // scene without a camera) and the checkpoint the clip resumes from.
  std::optional<bake::BakeManifest> bake;
  std::size_t bakedCheckpoint = 0;
  // prepareRender's: the plots' series, and the frames [first, last) when they were kept.
  std::vector<render::PlotSeries> series;
  std::shared_ptr<const PreparedClip> prepared;
  // Frames the preparation must keep whatever they take (`flurry regress`'s, ascending); empty:
  // [first, last) when they fit.
  std::vector<std::int64_t> keep;
  double keptFramesBytes = kKeptFramesBytes;  // the most the kept frames may take
};

// Loads the scene and settles the plan: BadInput, with the key's or the option's place, for
// what the render would refuse later.
Result<RenderPlan> planRender(const RenderOptions& o);

// The clip-preparation step, before the first frame, in one pass over the clip
// (pipeline/clip_preparation.h; --compare: one a tile) and only when the render needs one. The
// camera is made for the motion rendered (pipeline/framing.h): a scene without [render.camera]
// is framed on the whole clip's motion of every run drawn (the clip is prewarm to prewarm +
// duration, --duration's, so a --frame-range or a checkpoint's clip draws with the camera of the
// whole; with --from the bake boxed the clip already), and the scene's own camera is zoomed out
// when --method, --dt, --compare or --title leave the motion less room than the scene's own run
// has. Both keep the motion clear of the text at the frame's top and bottom edges. The plots'
// series are recorded, and the frames to draw are kept when they fit, for the feed to replay
// (`prepared`, `tilePrepared`). Frames whose drawn box still leaves a fitted view are warned of
// by number. `progress(k, n, t)`: frame k of the n the pass goes through; before the first
// frame, t is the simulated time the prewarm has reached (else -1). Interrupted when `stop` says
// so.
using PrepareProgress = std::function<void(std::int64_t, std::int64_t, double)>;
Status prepareRender(const RenderOptions& o, RenderPlan& p, const sim::StopToken& stop,
                     const PrepareProgress& progress = {});

// method = "auto" resolved (its choice cached at `methodCache`, study::resolveAutoMethod), then
// prepareRender: what every command that draws a scene's frames does before the first one.
Status settleRender(const RenderOptions& o, RenderPlan& p, const std::string& methodCache,
                    const sim::StopToken& stop, const PrepareProgress& progress = {});

// What identifies the chunk's frames: the scene and seed, the range, the size and the clip (its
// frame times and how it was simulated).
// Shared with `flurry farm status`, which asks whether a chunk needs rendering as the render does.
bake::ChunkRecord chunkIdentity(const RenderOptions& o, const RenderPlan& p);

// --quality draft halves the scene's size, not one the user gave: with --width or --height the
// size asked for is the size written (halving it too gave 160x90 for --width 320 --height 180).
bool draftHalves(const RenderOptions& o);

// A draft video with no --frames: drawn at the full size and halved by the encoder's area
// average, which keeps 96% of snow's falling flakes where drawing at half the size kept 84%
// before the encoder (sub-pixel flakes at 640x360 fall under a pixel's coverage), for ~7% more
// CPU (docs/performance.md, 2026-12-22). Frames, stills and sheets are drawn at the draft size,
// and so is a --transparent video: swscale averages straight alpha's colours with the
// transparent pixels' black, which would darken every edge and every sub-pixel flake.
bool encoderHalvesDraft(const RenderOptions& o);

// -o FILE.png without --sheet: one frame.
bool isStill(const RenderOptions& o);

// A size the GL cannot render names where the size came from: the scene's [render] key, or the
// option that replaced it.
Error sizeError(Error error, const RenderOptions& o, const scene::Scene& scene);

}  // namespace flurry::pipeline
