// The manifest of a bake (`flurry bake`, docs/commands.md): what clip of which scene was
// simulated, with which seed, method and dt, the checkpoints taken on the way, and, for a scene
// without [render.camera], the box that every frame's drawn points lie in, so that a chunk
// rendered from a checkpoint is framed as the whole clip is without simulating the whole clip.
// Written last, atomically: a folder with a manifest holds a complete bake.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "render/view.h"
#include "sim/checkpoint.h"
#include "sim/clip_bounds.h"

namespace flurry::bake {

// 1: the first format.
inline constexpr int kBakeManifestVersion = 1;

// More checkpoints than this is a mistake in --every (each holds the whole state).
inline constexpr double kMaxCheckpoints = 1e5;

struct BakedCheckpoint {
  std::string file;  // beside the manifest
  std::int64_t step = 0;
  double time = 0;  // s, step x dt
  std::uint64_t stateHash = 0;
};

struct BakeManifest {
  std::string scene;  // the path the bake was given
  std::uint64_t sceneHash = 0, seed = 0;
  std::string method;
  double dt = 0, fps = 0, prewarm = 0, duration = 0, every = 0;
  std::int64_t frames = 0;
  // A scene without [render.camera]: every drawn point of every frame (empty if none was drawn)
  // and the camera fitted to it at the scene's width x height.
  bool cameraFitted = false;
  sim::Box bounds;
  render::Camera camera;
  int width = 0, height = 0;
  std::vector<BakedCheckpoint> checkpoints;  // by step, ascending
};

// "DIR/manifest.json"
std::string manifestPath(const std::string& dir);
// "state_000042.flck"
std::string checkpointName(std::size_t index);

// The checkpoints a bake every `every` s of a clip takes over t = 0 .. prewarm + duration: t = 0,
// S, 2S, ... each at the nearest step, and the clip's first frame's step (the last at or before
// the prewarm); ascending, unique. checkpointCount is how many of the first kind: refuse more
// than kMaxCheckpoints before asking for them.
double checkpointCount(double every, double end);
std::vector<std::int64_t> bakedSteps(double every, double dt, double prewarm, double duration);

std::string encodeManifest(const BakeManifest& manifest);
// Reads and checks DIR/manifest.json, every field against what it vouches for: the clip's
// numbers against each other and the limits of a run, 'bounds' finite and not inverted, the
// camera the fit of the bounds, the checkpoints those a bake of the clip takes, each a regular
// file. BadInput located at the file, naming the field.
Result<BakeManifest> readManifest(const std::string& dir);

// The header of checkpoint `c` of the bake in `dir` (read with sim::readCheckpointInfo) against
// what the manifest says of the bake: scene hash (scene and seed), method and dt. BadInput at the
// manifest naming the field. (Its step and state hash are the file's own: the caller's message
// names the file.)
Status checkBakedCheckpoint(const std::string& dir, const BakeManifest& manifest,
                            const BakedCheckpoint& c, const sim::CheckpointInfo& info);

}  // namespace flurry::bake
