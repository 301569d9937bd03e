#include "pipeline/overlays.h"

#include <cstdio>

#include "pipeline/tile_layout.h"
#include "render/overlay_placeholders.h"
#include "sim/method.h"
#include "sim/simulation.h"

namespace flurry::pipeline {

render::Overlay titleOverlay() {
  render::Overlay o;
  o.text = "{title}";
  o.anchor = render::Overlay::Anchor::Top;
  o.size = kTitleSizeAt720;
  o.box = true;
  return o;
}

render::Overlay tileLabelOverlay() {
  render::Overlay o;
  o.anchor = render::Overlay::Anchor::Top;
  o.size = 40;
  o.box = true;
  return o;
}

namespace {

// The view's plots stacked where they share an anchor, their inks legible on their panels over
// the scene's background; a stack longer than the frame is named in a warning.
std::vector<render::Plot> layOutPlots(const render::View& view) {
  std::vector<std::size_t> overflow;
  std::vector<render::Plot> plots =
      render::stackPlots(view.plots, view.width, view.height, &overflow);
  for (std::size_t k : overflow)
    std::fprintf(stderr,
                 "flurry: warning: [[plot]] %zu (series \"%s\") is stacked below the plots "
                 "sharing its anchor and leaves the %dx%d frame; give it another anchor, 'at' "
                 "or a smaller 'size'\n",
                 k + 1, plots[k].series.c_str(), view.width, view.height);
  for (render::Plot& p : plots)
    p = render::withLegibleInk(p, view.backgroundTop, view.backgroundBottom);
  return plots;
}

}  // namespace

Result<std::shared_ptr<render::Font>> loadRenderFont(const render::View& view) {
  const bool own = !view.font.empty();
  return render::Font::load(own ? view.font : render::kDefaultFontPath,
                            own ? 0 : render::kDefaultFontHash);
}

Result<std::shared_ptr<render::Font>> fontForText(const scene::Scene& scene,
                                                  const render::View& view, bool otherText) {
  if (view.overlays.empty() && view.plots.empty() && !otherText)
    return std::shared_ptr<render::Font>();
  auto font = loadRenderFont(view);
  if (!font && !view.font.empty()) {
    Error e = font.error();
    e.where = scene.at("render.font");
    return e;
  }
  return font;
}

bool overlaysNeedEnergies(const render::View& view) {
  for (const render::Overlay& o : view.overlays) {
    std::string why;
    std::size_t at = 0;
    auto parsed = render::parseTextTemplate(o.text, render::kOverlayPlaceholderNames, why, at);
    if (!parsed) continue;  // create() reports it
    for (const render::TextSegment& s : *parsed)
      if (!s.name.empty() && render::findOverlayPlaceholder(s.name)->needsEnergies) return true;
  }
  return false;
}

Result<std::unique_ptr<FrameOverlays>> FrameOverlays::create(
    const render::View& view, const sim::Model& model, const std::string& sceneName,
    const std::string& title, std::vector<render::PlotSeries> series,
    std::shared_ptr<render::Font> font, bool drawTitle) {
  std::vector<render::Overlay> overlays = view.overlays;
  if (!title.empty() && drawTitle) overlays.insert(overlays.begin(), titleOverlay());
  if (overlays.empty() && view.plots.empty()) return std::unique_ptr<FrameOverlays>();
  // Here the frame is known (the scene's size, --width, --height, a sheet's or a tile's share).
  for (const render::Plot& plot : view.plots)
    if (Status fits = render::checkPlotFits(plot, view.width, view.height); !fits)
      return fits.error();
  std::unique_ptr<FrameOverlays> out(new FrameOverlays());
  for (const render::Overlay& o : overlays) {
    std::string why;
    std::size_t at = 0;
    auto parsed = render::parseTextTemplate(o.text, render::kOverlayPlaceholderNames, why, at);
    if (!parsed) return badInput("overlay text '" + o.text + "': " + why);
    for (const render::TextSegment& s : *parsed)
      if (!s.name.empty())
        out->energies_ = out->energies_ || render::findOverlayPlaceholder(s.name)->needsEnergies;
    out->templates_.push_back(std::move(*parsed));
  }
  out->font_ = std::move(font);
  out->overlays_ = std::move(overlays);
  out->plots_ = layOutPlots(view);
  series.resize(view.plots.size());  // a plot without a series (a run that blew up) draws axes
  out->series_ = std::move(series);
  out->method_ = std::string(sim::methodName(model.method));
  out->dt_ = model.dt;
  out->scene_ = sceneName;
  out->title_ = title;
  return out;
}

std::string FrameOverlays::text(std::size_t k, const SimulationFeed::Frame& frame) const {
  const SimulationFeed::Stats stats = frame.stats ? *frame.stats : SimulationFeed::Stats{};
  const render::OverlayValues values{.time = frame.time,
                                     .frame = frame.index,
                                     .method = method_,
                                     .dt = dt_,
                                     .particles = stats.alive,
                                     .energy = stats.energy,
                                     .kinetic = stats.kinetic,
                                     .scene = scene_,
                                     .title = title_};
  // Every name in a template was one of the table's (checked in create).
  auto value = [&](const std::string& name) {
    return render::findOverlayPlaceholder(name)->value(values);
  };
  return render::expandTextTemplate(templates_[k], value);
}

void FrameOverlays::draw(media::Image& image, const SimulationFeed::Frame& frame) {
  for (std::size_t k = 0; k < plots_.size(); ++k)
    render::drawPlot(image, *font_, series_[k], plots_[k], frame.time);
  for (std::size_t k = 0; k < overlays_.size(); ++k)
    render::drawText(image, *font_, text(k, frame), overlays_[k],
                     scale_ ? *scale_ : render::frameTextScale(image));
}

std::vector<render::TextBox> FrameOverlays::boxes(const media::Image& image,
                                                  const SimulationFeed::Frame& frame) const {
  std::vector<render::TextBox> out;
  for (std::size_t k = 0; k < overlays_.size(); ++k)
    out.push_back(render::measureText(image, *font_, text(k, frame), overlays_[k],
                                      scale_ ? *scale_ : render::frameTextScale(image)));
  return out;
}

}  // namespace flurry::pipeline
