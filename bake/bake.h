// A bake (`flurry bake`, docs/commands.md): the clip `flurry render` would draw (t = 0 through the
// prewarm to prewarm + duration) simulated once, a checkpoint written every S seconds of
// simulated time and at the clip's start, then DIR/manifest.json (bake/manifest.h). A render
// with --from DIR starts a chunk of the clip from the latest checkpoint at or before its first
// frame.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bake/manifest.h"
#include "base/error.h"
#include "scene/scene_loader.h"
#include "sim/simulation.h"

namespace flurry::bake {

struct BakeOptions {
  std::string scene, output, method;
  double every = 0, dt = 0;
  std::int64_t seed = -1;
  int threads = 0;
  bool quiet = false;  // method = "auto"'s study says nothing
};

// The clip of the scene as `flurry render` draws it, and the steps to checkpoint at.
struct BakePlan {
  scene::Scene scene;
  std::int64_t frames = 0;
  std::vector<std::int64_t> steps;  // ascending, unique
};

// The scene with the options applied, method = "auto" resolved (cached in DIR/method.json) as
// render resolves it, and the folder ready. BadInput naming the option or key.
Result<BakePlan> planBake(const BakeOptions& o);

// The bake run: one pass from t = 0, a checkpoint at each planned step, then the manifest
// (written last, atomically, after any old one is removed). `framesDone(k)` is called as the
// clip's k-th frame is passed (for progress); `stop` is polled between steps (Interrupted: the
// checkpoints so far stay whole and no manifest is written, `checkpointsWritten` says how many).
Result<BakeManifest> runBake(const BakeOptions& o, const BakePlan& plan,
                             const std::function<void(std::int64_t)>& framesDone,
                             const sim::StopToken& stop, std::size_t* checkpointsWritten = nullptr);

}  // namespace flurry::bake
