#include "pipeline/regress_frames.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "pipeline/overlays.h"
#include "render/renderer.h"
#include "render/view.h"
#include "scene/clip_checks.h"
#include "scene/model_overrides.h"
#include "scene/scene_loader.h"
#include "sim/draw.h"
#include "sim/simulation.h"
#include "study/auto_method.h"

namespace flurry::pipeline {
namespace {

namespace fs = std::filesystem;

std::string groupKey(const regress::Case& c) {
  std::ostringstream key;
  key << c.scene << '|' << (c.seed ? std::to_string(*c.seed) : "-") << '|' << c.method << '|'
      << c.dt << '|' << c.width << 'x' << c.height;
  return key.str();
}

// The scene with the case's seed, method, dt and size applied, framed as `flurry render` frames
// it: on the whole clip (scene::frameWholeClip).
Result<scene::Scene> loadCase(const regress::Case& c, const std::string& cacheFolder) {
  scene::LoadOptions options;
  options.seed = c.seed;
  scene::LoadResult loaded = scene::loadSceneFile(c.scene, options);
  if (!loaded) return loaded.error();
  sim::Model& m = loaded->model;
  if (Status ok = scene::overrideMethod(c.method, m, "method"); !ok) return ok.error();
  if (Status ok = scene::overrideDt(c.dt, m, "dt", "the case a method", c.where); !ok)
    return badInput("case '" + c.name + "': " + ok.error().message, c.dtAt);
  // The case's dt against the scene's clip, as `flurry render --dt` is checked (the scene's own
  // dt was checked when it loaded).
  if (c.dt > 0)
    if (Status ok = scene::checkClipLength(m.duration, loaded->view.fps, m.prewarm, m.dt); !ok)
      return badInput("case '" + c.name + "': 'dt' " + ok.error().message, c.dtAt);
  const std::string cache =
      (fs::path(cacheFolder) / (fs::path(c.scene).stem().string() + ".method.json")).string();
  if (Status ok = study::resolveAutoMethod(m, loaded->at("method"), cache, true); !ok)
    return ok.error();
  if (c.width > 0) loaded->view.width = c.width;
  if (c.height > 0) loaded->view.height = c.height;
  scene::frameWholeClip(m, m.duration, loaded->view);
  return loaded;
}

// The frame indices a case asks for: times become round(T * fps), as `--at` does (frameInClip,
// in double first: 1e300 s is past the clip, not a wrapped index); each must be a frame of the
// clip, or the error points at the value in the suite.
Result<std::vector<std::int64_t>> frameIndices(const regress::Case& c, const scene::Scene& s) {
  const double fps = s.view.fps;
  const std::int64_t count = render::clipFrameCount(s.model.duration, fps);
  std::ostringstream last;
  last << "the clip's last frame, " << count - 1 << " (at " << double(count - 1) / fps << " s)";
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    if (c.frames[i] >= count)
      return badInput(
          "case '" + c.name + "': frame " + std::to_string(c.frames[i]) + " is past " + last.str(),
          c.framesAt.size() > i ? c.framesAt[i] : c.where);
    out.push_back(c.frames[i]);
  }
  for (std::size_t i = 0; i < c.times.size(); ++i) {
    const std::optional<std::int64_t> k = scene::frameInClip(c.times[i], fps, count);
    if (!k) {
      std::ostringstream why;
      why << "case '" << c.name << "': time " << c.times[i] << " s is past " << last.str();
      return badInput(why.str(), c.timesAt.size() > i ? c.timesAt[i] : c.where);
    }
    out.push_back(*k);
  }
  return out;
}

// A requested frame's state, as the draw needs it.
struct SimulatedFrame {
  double t = 0;  // simulated seconds: prewarm + the frame's time
  std::uint64_t stateHash = 0;
  sim::DrawList list;
  SimulationFeed::Stats stats;
};

// Simulates once through the sorted frames, keeping each one's draw list.
Status simulateFrames(const scene::Scene& s, bool energies, GroupFrames& out,
                      std::map<std::int64_t, SimulatedFrame>& frames) {
  const sim::Model& m = s.model;
  auto sim = sim::Simulation::create(m);
  for (auto& [k, d] : out.frames) {
    d.frame = k;
    d.time = double(k) / s.view.fps;
    SimulatedFrame& f = frames[k];
    f.t = m.prewarm + d.time;
    if (Status ok = stepTo(*sim, f.t); !ok) return ok;
    sim::appendToDrawList(*sim, f.list);
    f.stats = SimulationFeed::statsOf(*sim, energies);
    d.stateHash = f.stateHash = sim->stateHash();
  }
  return {};
}

// The scene's overlays and plots (a plot's series recorded by a run of its own), null without.
Result<std::unique_ptr<FrameOverlays>> groupOverlays(const scene::Scene& s) {
  auto font = fontForText(s, s.view, false);
  if (!font) return font.error();
  return FrameOverlays::create(s.view, s.model, fs::path(s.file).stem().string(), "",
                               s.model.prewarm, s.view.fps,
                               render::clipFrameCount(s.model.duration, s.view.fps), *font);
}

}  // namespace

std::vector<CaseGroup> groupCases(const std::vector<const regress::Case*>& cases) {
  std::vector<CaseGroup> groups;
  std::map<std::string, std::size_t> index;
  for (const regress::Case* c : cases) {
    auto [at, added] = index.emplace(groupKey(*c), groups.size());
    if (added) groups.emplace_back();
    groups[at->second].cases.push_back(c);
  }
  return groups;
}

struct SimulatedGroup {
  scene::Scene scene;
  GroupFrames out;  // the cases' frame indices and failures; frames without images yet
  std::map<std::int64_t, SimulatedFrame> frames;
  std::unique_ptr<FrameOverlays> overlays;
};

void SimulatedGroupDeleter::operator()(SimulatedGroup* g) const {
  delete g;
}

Result<SimulatedGroupPtr> simulateGroup(const CaseGroup& group, const std::string& cacheFolder) {
  const auto start = std::chrono::steady_clock::now();
  Result<scene::Scene> loaded = loadCase(*group.cases.front(), cacheFolder);
  if (!loaded) return loaded.error();
  SimulatedGroupPtr g(new SimulatedGroup{std::move(*loaded), {}, {}, {}});
  for (const regress::Case* c : group.cases) {
    auto indices = frameIndices(*c, g->scene);
    if (!indices) {
      g->out.failed.emplace(c->name, indices.error());
      continue;
    }
    g->out.wanted[c->name] = *indices;
    for (std::int64_t k : *indices) g->out.frames[k];
  }
  auto overlays = groupOverlays(g->scene);
  if (!overlays) return overlays.error();
  g->overlays = std::move(*overlays);
  const bool energies = g->overlays && g->overlays->needsEnergies();
  if (Status ok = simulateFrames(g->scene, energies, g->out, g->frames); !ok) return ok.error();
  g->out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

Result<GroupFrames> drawGroup(SimulatedGroup& g, render::GlContext& context) {
  const auto start = std::chrono::steady_clock::now();
  const scene::Scene& s = g.scene;
  // A fresh renderer a group: its settled-layer cache belongs to one clip.
  auto renderer = render::Renderer::create(context, s.view.width, s.view.height, s.view.msaa);
  if (!renderer) return renderer.error();
  for (auto& [k, d] : g.out.frames) {
    const SimulatedFrame& f = g.frames.at(k);
    (*renderer)->render(f.list, s.view, f.t, d.image);
    if (g.overlays) g.overlays->draw(d.image, SimulationFeed::Frame{&f.list, k, f.t, &f.stats});
  }
  g.out.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return std::move(g.out);
}

}  // namespace flurry::pipeline
