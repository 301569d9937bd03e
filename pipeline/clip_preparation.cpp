#include "pipeline/clip_preparation.h"

#include <algorithm>
#include <memory>

#include "sim/checkpoint.h"
#include "sim/draw.h"
#include "sim/memory.h"
#include "sim/method.h"

namespace flurry::pipeline {
namespace {

// The reference run of a "distance" plot: the scene under the plot's method and step.
std::unique_ptr<sim::Simulation> referenceRun(const sim::Model& model, const render::Plot& plot) {
  if (plot.series != "distance") return nullptr;
  sim::Model m = model;
  m.method = *sim::parseMethod(plot.referenceMethod);
  m.dt = plot.referenceDt > 0 ? plot.referenceDt : model.dt / 10;
  return sim::Simulation::create(m);
}

double seriesValue(const std::string& series, const sim::Simulation& s,
                   const sim::Simulation* reference) {
  if (series == "energy") return s.energy();
  if (series == "kinetic") return s.kineticEnergy();
  if (series == "potential") return s.energy() - s.kineticEnergy();
  if (series == "distance") return sim::maxDistance(s, *reference);
  return sim::maxSpringStrain(s);
}

// The pass's state: the run, the plots' reference runs and what has been gathered.
struct Pass {
  const ClipRequest& request;
  std::unique_ptr<sim::Simulation> run;
  std::vector<std::unique_ptr<sim::Simulation>> references;
  std::size_t nextKept = 0;
  sim::DrawList scratch;
  PreparedClip out;
};

// What frame f's state gives: its box, the plots' values, and the frame itself if kept.
void gather(Pass& p, std::int64_t f, double t, const sim::StopToken& stop) {
  const ClipRequest& r = p.request;
  if (r.boxes) {
    const sim::Box box = sim::drawnBox(*p.run, p.scratch);
    p.out.bounds.frame.push_back(box);
    p.out.bounds.all.add(box);
  }
  for (std::size_t k = 0; k < r.plots.size(); ++k) {
    // At the run's own time (its last step at or before the frame's), not the frame's: the
    // reference between two of the run's steps would add the run's motion over the gap.
    if (p.references[k] && !stepTo(*p.references[k], p.run->time(), stop)) continue;
    p.out.series[k].t.push_back(t);
    p.out.series[k].y.push_back(seriesValue(r.plots[k].series, *p.run, p.references[k].get()));
  }
  if (p.nextKept < r.keep.size() && r.keep[p.nextKept] == f) {
    PreparedFrame& kept = p.out.frames.emplace_back();
    kept.index = f, kept.time = t;
    sim::appendToDrawList(*p.run, kept.list);
    kept.stats = SimulationFeed::statsOf(*p.run, r.energies);
    kept.stateHash = p.run->stateHash();
    ++p.nextKept;
  }
  if (f == r.resumeAt) p.out.resume = sim::encodeCheckpoint(*p.run);
}

}  // namespace

std::vector<std::int64_t> framesToKeep(const sim::Model& model, std::int64_t first,
                                       std::int64_t last, double budget) {
  const double perFrame = sim::estimateMemory(model, 1).drawLists;
  if (last <= first || perFrame * double(last - first) > budget) return {};
  std::vector<std::int64_t> keep;
  for (std::int64_t f = first; f < last; ++f) keep.push_back(f);
  return keep;
}

PreparedClip prepareClip(const sim::Model& model, const ClipRequest& r, const sim::StopToken& stop,
                         const std::function<void(std::int64_t, double)>& progress) {
  Pass p{r, sim::Simulation::create(model), {}, 0, {}, {}};
  p.out.series.resize(r.plots.size());
  for (const render::Plot& plot : r.plots) p.references.push_back(referenceRun(model, plot));
  std::int64_t end = r.keep.empty() ? 0 : r.keep.back() + 1;
  end = std::max(end, r.resumeAt + 1);
  if (r.boxes || !r.plots.empty()) end = std::max(end, r.frames);
  const sim::Simulation& run = *p.run;
  const sim::StopToken prewarm = [&] {  // the steps to the first frame: progress in s
    if (progress) progress(0, run.time());
    return stop && stop();
  };
  for (std::int64_t f = 0; f < end; ++f) {
    const double t = r.start + double(f) / r.fps;
    if (Status reached = stepTo(*p.run, t, f == 0 ? prewarm : stop); !reached) {
      p.out.blowUpTime = p.run->time();  // the step that blew up
      if (reached.error().kind == ErrorKind::BlowUp)
        reached = blowUpBeforeFrame(reached.error(), f);
      p.out.end = reached;
      p.out.bounds.stopped = reached.error().kind == ErrorKind::Interrupted;
      break;
    }
    gather(p, f, t, stop);
    if (progress) progress(f + 1, t);
  }
  return std::move(p.out);
}

Result<std::vector<render::PlotSeries>> recordSeries(const sim::Model& model,
                                                     const std::vector<render::Plot>& plots,
                                                     double start, double fps, std::int64_t frames,
                                                     const sim::StopToken& stop) {
  if (plots.empty()) return std::vector<render::PlotSeries>();
  ClipRequest r;
  r.start = start, r.fps = fps, r.frames = frames, r.plots = plots;
  PreparedClip clip = prepareClip(model, r, stop);
  if (!clip.end && clip.end.error().kind == ErrorKind::Interrupted) return clip.end.error();
  return std::move(clip.series);  // a blow-up: the series up to it (the feed reports it)
}

}  // namespace flurry::pipeline
