#include "pipeline/regress_frames.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "pipeline/clip_preparation.h"
#include "pipeline/overlays.h"
#include "pipeline/render_plan.h"
#include "render/renderer.h"
#include "render/view.h"
#include "scene/clip_checks.h"
#include "scene/scene_loader.h"
#include "sim/simulation.h"

namespace flurry::pipeline {
namespace {

namespace fs = std::filesystem;

std::string groupKey(const regress::Case& c) {
  std::ostringstream key;
  key << c.scene << '|' << (c.seed ? std::to_string(*c.seed) : "-") << '|' << c.method << '|'
      << c.dt << '|' << c.width << 'x' << c.height;
  return key.str();
}

// The plan of the case's frames: the scene with its seed, method, dt and size, through
// planRender as `flurry render --seed --method --dt --width --height` plans it, with the case's
// keys named in the messages.
Result<RenderPlan> planCase(const regress::Case& c) {
  RenderOptions o;
  o.scene = c.scene;
  if (c.seed) o.seed = std::int64_t(*c.seed);
  o.method = c.method, o.dt = c.dt, o.width = c.width, o.height = c.height;
  o.quiet = true;
  o.source = {"method", "dt", "the case a method", "case '" + c.name + "': ", c.dtAt};
  return planRender(o);
}

// The frame indices a case asks for: times become round(T * fps), as `--at` does (frameInClip,
// in double first: 1e300 s is past the clip, not a wrapped index); each must be a frame of the
// clip, or the error points at the value in the suite.
Result<std::vector<std::int64_t>> frameIndices(const regress::Case& c, const RenderPlan& p) {
  const double fps = p.simFps;
  const std::int64_t count = render::clipFrameCount(p.duration, fps);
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

// The scene's overlays and plots (the series the preparation recorded), null without.
Result<std::unique_ptr<FrameOverlays>> groupOverlays(const RenderPlan& p) {
  auto font = fontForText(p.scene, p.view, false);
  if (!font) return font.error();
  return FrameOverlays::create(p.view, p.scene.model, fs::path(p.scene.file).stem().string(), "",
                               p.series, *font);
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
  RenderPlan plan;  // its `prepared` holds the cases' frames
  GroupFrames out;  // the cases' frame indices and failures; frames without images yet
  std::unique_ptr<FrameOverlays> overlays;
};

void SimulatedGroupDeleter::operator()(SimulatedGroup* g) const {
  delete g;
}

Result<SimulatedGroupPtr> simulateGroup(const CaseGroup& group, const std::string& cacheFolder,
                                        const sim::StopToken& stop) {
  const auto start = std::chrono::steady_clock::now();
  const regress::Case& first = *group.cases.front();
  Result<RenderPlan> planned = planCase(first);
  if (!planned) return planned.error();
  SimulatedGroupPtr g(new SimulatedGroup{std::move(*planned), {}, {}});
  RenderPlan& p = g->plan;
  for (const regress::Case* c : group.cases) {
    auto indices = frameIndices(*c, p);
    if (!indices) {
      g->out.failed.emplace(c->name, indices.error());
      continue;
    }
    g->out.wanted[c->name] = *indices;
    for (std::int64_t k : *indices) g->out.frames[k];
  }
  for (const auto& [k, d] : g->out.frames) p.keep.push_back(k);
  if (p.keep.empty()) return g;  // no case of the group can run: each says why
  const std::string cache =
      (fs::path(cacheFolder) / (fs::path(first.scene).stem().string() + ".method.json")).string();
  RenderOptions o;
  o.quiet = true;
  if (Status ok = settleRender(o, p, cache, stop); !ok) return ok.error();
  if (!p.prepared->end) return p.prepared->end.error();
  auto overlays = groupOverlays(p);
  if (!overlays) return overlays.error();
  g->overlays = std::move(*overlays);
  for (const PreparedFrame& f : p.prepared->frames) {
    DrawnFrame& d = g->out.frames.at(f.index);
    d.frame = f.index;
    d.time = double(f.index) / p.simFps;
    d.stateHash = f.stateHash;
  }
  g->out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

Result<GroupFrames> drawGroup(SimulatedGroup& g, render::GlContext& context) {
  const auto start = std::chrono::steady_clock::now();
  const RenderPlan& p = g.plan;
  if (!p.prepared) return std::move(g.out);
  // A fresh renderer a group: its settled-layer cache belongs to one clip.
  auto renderer = render::Renderer::create(context, p.view.width, p.view.height, p.view.msaa);
  if (!renderer) return renderer.error();
  for (const PreparedFrame& f : p.prepared->frames) {
    DrawnFrame& d = g.out.frames.at(f.index);
    (*renderer)->render(f.list, p.view, f.time, d.image);
    if (g.overlays)
      g.overlays->draw(d.image, SimulationFeed::Frame{&f.list, f.index, f.time, &f.stats});
  }
  g.out.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return std::move(g.out);
}

}  // namespace flurry::pipeline
