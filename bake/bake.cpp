#include "bake/bake.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "bake/checkpoint_file.h"
#include "io/output_file.h"
#include "scene/model_overrides.h"
#include "sim/checkpoint.h"
#include "sim/clip_bounds.h"
#include "sim/method.h"
#include "study/auto_method.h"

namespace flurry::bake {
namespace {

namespace fs = std::filesystem;

// The checkpoints' steps (bakedSteps, which the manifest's reader checks against), at most
// kMaxCheckpoints of them.
Status chooseSteps(const BakeOptions& o, BakePlan& p) {
  const sim::Model& m = p.scene.model;
  const double end = m.prewarm + m.duration;
  const double count = checkpointCount(o.every, end);
  if (count > kMaxCheckpoints) {
    std::ostringstream why;
    why << "--every " << o.every << " s takes " << count << " checkpoints over the clip's " << end
        << " s, more than 1e5; give a larger --every";
    return badInput(why.str());
  }
  p.steps = bakedSteps(o.every, m.dt, m.prewarm, m.duration);
  return {};
}

// What the manifest says of the clip, before the checkpoints.
BakeManifest describeClip(const BakeOptions& o, const BakePlan& p) {
  const sim::Model& m = p.scene.model;
  BakeManifest manifest;
  manifest.scene = o.scene;
  manifest.sceneHash = sim::checkpointSceneHash(m);
  manifest.seed = m.seed;
  manifest.method = std::string(sim::methodName(m.method));
  manifest.dt = m.dt, manifest.fps = p.scene.view.fps, manifest.prewarm = m.prewarm;
  manifest.duration = m.duration, manifest.every = o.every, manifest.frames = p.frames;
  manifest.cameraFitted = !p.scene.view.cameraGiven;
  manifest.width = p.scene.view.width, manifest.height = p.scene.view.height;
  return manifest;
}

// Writes the checkpoint of the simulation's present step as the next one of the manifest.
Status checkpoint(const BakeOptions& o, const sim::Simulation& s, BakeManifest& manifest) {
  BakedCheckpoint c;
  c.file = checkpointName(manifest.checkpoints.size());
  c.step = s.stepCount(), c.time = s.time(), c.stateHash = s.stateHash();
  if (Status ok = saveCheckpointFile((fs::path(o.output) / c.file).string(), s); !ok)
    return badInput(ok.error().message + "; choose a writable -o DIR");
  manifest.checkpoints.push_back(c);
  return {};
}

// One pass from t = 0: a checkpoint at each chosen step and, for a scene without a camera, the
// box of every frame's drawn points at the frame times the render's preparation pass boxes (the
// same stepAtOrBefore(prewarm + f / fps)), so that the camera is the one a full render fits
// (without the zoom for the text at the frame's edges, which needs each frame's box).
Status simulateClip(const BakeOptions& o, const BakePlan& p, BakeManifest& manifest,
                    const std::function<void(std::int64_t)>& framesDone,
                    const sim::StopToken& stop) {
  const sim::Model& m = p.scene.model;
  auto s = sim::Simulation::create(m);
  const auto frameStep = [&](std::int64_t f) {
    return sim::stepAtOrBefore(m.prewarm + double(f) / manifest.fps, m.dt);
  };
  const std::int64_t lastStep = std::max(p.steps.back(), frameStep(p.frames - 1));
  sim::DrawList scratch;
  std::size_t next = 0;
  std::int64_t frame = 0;
  for (;;) {
    for (; frame < p.frames && frameStep(frame) == s->stepCount(); ++frame) {
      if (manifest.cameraFitted) manifest.bounds.add(sim::drawnBox(*s, scratch));
      if (framesDone) framesDone(frame + 1);
    }
    for (; next < p.steps.size() && p.steps[next] == s->stepCount(); ++next)
      if (Status ok = checkpoint(o, *s, manifest); !ok) return ok;
    if (s->stepCount() >= lastStep) break;
    // On to the next frame or checkpoint, whichever comes first.
    std::int64_t target = lastStep;
    if (frame < p.frames) target = std::min(target, frameStep(frame));
    if (next < p.steps.size()) target = std::min(target, p.steps[next]);
    if (Status reached = s->advanceTo(target, stop); !reached) {
      if (reached.error().kind == ErrorKind::Interrupted) return reached;
      return Error{ErrorKind::BlowUp, o.scene + ": " + reached.error().message, {}};
    }
  }
  return {};
}

}  // namespace

Result<BakePlan> planBake(const BakeOptions& o) {
  scene::LoadOptions loadOptions;
  if (o.seed >= 0) loadOptions.seed = std::uint64_t(o.seed);
  scene::LoadResult loaded = scene::loadSceneFile(o.scene, loadOptions);
  if (!loaded) return loaded.error();
  BakePlan p;
  p.scene = std::move(*loaded);
  sim::Model& m = p.scene.model;
  if (Status ok = scene::overrideMethod(o.method, m); !ok) return ok.error();
  if (Status ok = scene::overrideDt(o.dt, m, "--dt", "--method", p.scene.at("method")); !ok)
    return ok.error();
  if (o.threads > 0) m.threads = o.threads;
  if (Status ok = sim::checkStepCount("prewarm + duration", m.prewarm + m.duration, m.dt); !ok)
    return ok.error();
  if (!io::writableFolder(o.output))
    return badInput("-o " + o.output +
                    ": cannot write checkpoints into this folder; choose a writable -o DIR");
  const std::string cache = (fs::path(o.output) / "method.json").string();
  if (Status ok = study::resolveAutoMethod(m, p.scene.at("method"), cache, o.quiet); !ok)
    return ok.error();
  p.frames = render::clipFrameCount(m.duration, p.scene.view.fps);
  if (Status ok = chooseSteps(o, p); !ok) return ok.error();
  return p;
}

Result<BakeManifest> runBake(const BakeOptions& o, const BakePlan& plan,
                             const std::function<void(std::int64_t)>& framesDone,
                             const sim::StopToken& stop, std::size_t* checkpointsWritten) {
  BakeManifest manifest = describeClip(o, plan);
  // An old manifest would describe checkpoint files that this bake overwrites.
  std::error_code ec;
  fs::remove(manifestPath(o.output), ec);
  const Status simulated = simulateClip(o, plan, manifest, framesDone, stop);
  if (checkpointsWritten) *checkpointsWritten = manifest.checkpoints.size();
  if (!simulated) return simulated.error();
  if (manifest.cameraFitted && !manifest.bounds.empty())
    manifest.camera =
        scene::fitCamera(manifest.bounds.lo, manifest.bounds.hi, plan.scene.model.dimension,
                         float(manifest.width) / float(manifest.height));
  const std::string text = encodeManifest(manifest);
  if (Status ok = io::writeFileAtomically(manifestPath(o.output),
                                          std::vector<unsigned char>(text.begin(), text.end()));
      !ok)
    return ok.error();
  return manifest;
}

}  // namespace flurry::bake
