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

// The stacks of plots anchored at the top row moved down, each as one, below the top text they
// would cover (the title, a HUD line): issue 30 found a top_right chart under the overlays.
void clearTopText(const render::View& view, const std::vector<render::TextBox>& text, float s,
                  std::vector<render::Plot>& plots) {
  constexpr float kGap = 16;   // px at 720 rows, as between stacked plots
  float shift[3] = {0, 0, 0};  // px at 720 rows, for each of the top row's anchors
  auto topRow = [&](std::size_t k) {
    return !view.plots[k].atGiven && int(view.plots[k].anchor) / 3 == 0;
  };
  for (std::size_t k = 0; k < plots.size(); ++k) {
    if (!topRow(k)) continue;
    const render::Plot& p = plots[k];  // placed by stackPlots: `at` is its top-left corner
    const float x0 = p.at.x() * s, y0 = p.at.y() * s;
    const float x1 = x0 + p.size.x() * s, y1 = y0 + p.size.y() * s;
    for (const render::TextBox& t : text)
      if (t.x0 < x1 && x0 < t.x1 && t.y0 < y1 && y0 < t.y1)
        shift[int(view.plots[k].anchor)] =
            std::max(shift[int(view.plots[k].anchor)], t.y1 / s + kGap - p.at.y());
  }
  for (std::size_t k = 0; k < plots.size(); ++k)
    if (topRow(k)) plots[k].at.y() += shift[int(view.plots[k].anchor)];
}

// The view's plots stacked where they share an anchor and clear of the top text, their inks
// legible on their panels over the scene's background; one that leaves the frame is named in a
// warning.
std::vector<render::Plot> layOutPlots(const render::View& view,
                                      const std::vector<render::TextBox>& topText, float scale) {
  std::vector<render::Plot> plots =
      render::stackPlots(view.plots, view.width, view.height, nullptr, scale);
  const float s = scale > 0 ? scale : float(view.height) / 720.0f;
  clearTopText(view, topText, s, plots);
  for (std::size_t k = 0; k < plots.size(); ++k) {
    const float top = plots[k].at.y() * s, bottom = top + plots[k].size.y() * s;
    if (!view.plots[k].atGiven && (top < 0 || bottom > float(view.height)))
      std::fprintf(stderr,
                   "flurry: warning: [[plot]] %zu (series \"%s\") is stacked below the plots "
                   "sharing its anchor or the text at the top and leaves the %dx%d frame; give "
                   "it another anchor, 'at' or a smaller 'size'\n",
                   k + 1, plots[k].series.c_str(), view.width, view.height);
  }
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

EdgeText edgeTextBoxes(const std::vector<render::Overlay>& overlays, int width, int height,
                       const render::TextScale& scale, render::Font& font) {
  media::Image frame;  // no pixels: measureText reads only the size
  frame.width = width, frame.height = height;
  EdgeText out;
  for (const render::Overlay& o : overlays) {
    if (o.atGiven) continue;
    const int row = int(o.anchor) / 3;  // Overlay::Anchor's order: top, middle, bottom rows
    if (row == 0) out.top.push_back(render::measureText(frame, font, o.text, o, scale));
    if (row == 2) out.bottom.push_back(render::measureText(frame, font, o.text, o, scale));
  }
  return out;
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
    std::shared_ptr<render::Font> font, bool drawTitle, std::optional<render::TextScale> scale) {
  std::vector<render::Overlay> overlays = view.overlays;
  if (!title.empty() && drawTitle) overlays.insert(overlays.begin(), titleOverlay());
  if (overlays.empty() && view.plots.empty()) return std::unique_ptr<FrameOverlays>();
  // Here the frame is known (the scene's size, --width, --height, a sheet's or a tile's share).
  const float plotScale = scale ? scale->size : 0;
  for (const render::Plot& plot : view.plots)
    if (Status fits = render::checkPlotFits(plot, view.width, view.height, plotScale); !fits)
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
  const render::TextScale textScale =
      scale ? *scale : render::frameTextScale(media::Image(0, view.height));
  std::vector<render::Overlay> topText = out->overlays_;  // "{title}" measured filled
  for (std::size_t k = 0; k < topText.size(); ++k)
    if (topText[k].text == "{title}") topText[k].text = title;
  out->plots_ =
      view.plots.empty()
          ? std::vector<render::Plot>()
          : layOutPlots(view,
                        edgeTextBoxes(topText, view.width, view.height, textScale, *out->font_).top,
                        plotScale);
  out->scale_ = scale;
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
    render::drawPlot(image, *font_, series_[k], plots_[k], frame.time, scale_ ? scale_->size : 0);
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

std::vector<render::TextBox> FrameOverlays::plotBoxes(const media::Image& image) const {
  const float s = scale_ ? scale_->size : float(image.height) / 720.0f;
  std::vector<render::TextBox> out;
  for (const render::Plot& p : plots_) {
    const render::PlotBox b = render::plotBox(p, float(image.width) / s, float(image.height) / s);
    out.push_back({b.left * s, b.top * s, (b.left + b.width) * s, (b.top + b.height) * s});
  }
  return out;
}

}  // namespace flurry::pipeline
