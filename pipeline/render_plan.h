// What `flurry render` will do, settled from the scene file and the options before any output
// is opened: the scene with the options applied, the checkpoint it resumes from, the frames it
// writes, a still's, a sheet's or a --compare's layout, and the memory it will need.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bake/chunk_record.h"
#include "bake/manifest.h"
#include "base/error.h"
#include "pipeline/encode_options.h"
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
};

// What a render will do, settled before any output is opened: the scene with the options
// applied, the checkpoint it resumes from, and the frames [first, last) it writes.
struct RenderPlan {
  scene::Scene scene;
  render::View view;          // a sheet's tile, for --sheet
  int columns = 0, rows = 0;  // --sheet and --compare; 0: none
  std::vector<std::int64_t> sheetFrames;
  std::vector<sim::Model> compared;  // --compare: the scene's model under each choice
  std::vector<std::string> comparedLabels;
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
};

// Loads the scene and settles the plan: BadInput, with the key's or the option's place, for
// what the render would refuse later.
Result<RenderPlan> planRender(const RenderOptions& o);

// A scene without [render.camera] is framed on the whole clip's motion, found by simulating it
// once first (sim/clip_bounds.h): the loader's fit to the starting positions lost a thrown
// particle half a second in. The clip is prewarm to prewarm + duration (--duration's), so a
// --frame-range or a checkpoint's clip draws with the camera of the whole. With --from the bake
// has boxed the clip already: the camera is fitted to its box without simulating again. Frames
// whose drawn box still leaves the view (a perspective fit seen at an angle) are warned of by
// number.
void frameTheClip(const RenderOptions& o, RenderPlan& p, const sim::StopToken& stop);

// What identifies the chunk's frames: the scene and seed, the range, the size and the clip (its
// frame times and how it was simulated).
// Shared with `flurry farm status`, which asks whether a chunk needs rendering as the render does.
bake::ChunkRecord chunkIdentity(const RenderOptions& o, const RenderPlan& p);

// -o FILE.png without --sheet: one frame.
bool isStill(const RenderOptions& o);

// A size the GL cannot render names where the size came from: the scene's [render] key, or the
// option that replaced it.
Error sizeError(Error error, const RenderOptions& o, const scene::Scene& scene);

}  // namespace flurry::pipeline
