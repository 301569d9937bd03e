// What is drawn over each frame of a render: the scene's [[overlay]] tables and --title, their
// placeholders filled from the frame (time, frame, method, dt, particles, energies, scene, title),
// and its [[plot]] charts, whose series a pre-pass over the clip records.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "media/image.h"
#include "pipeline/simulation_feed.h"
#include "render/plot.h"
#include "render/text.h"
#include "render/text_template.h"
#include "render/view.h"
#include "scene/scene_loader.h"
#include "sim/model.h"

namespace flurry::pipeline {

// The font a render's text is drawn in: the scene's [render] font, or DejaVu Sans checked
// against its hash. Read once a render, before any output is opened (a font that cannot be read
// is BadInput), and shared by the overlays, the plots and the sheet's and tiles' labels.
Result<std::shared_ptr<render::Font>> loadRenderFont(const render::View& view);

// The same, read only if something draws text: the view's overlays or plots, or `otherText` (a
// title, a sheet's or the tiles' labels); null otherwise, so a render without text needs no font
// file. An unreadable [render] font is reported at that key of the scene.
Result<std::shared_ptr<render::Font>> fontForText(const scene::Scene& scene,
                                                  const render::View& view, bool otherText);

// The boxes of the overlays anchored at the top edge of a width x height image and of those at
// its bottom edge (one placed by `at` or at a side's middle is neither), measured at `scale`
// with their templates' text: a template's lines, and about its width, are its frames'. The
// plots keep clear of the top ones, the camera's framing of both (pipeline/framing.h).
struct EdgeText {
  std::vector<render::TextBox> top, bottom;
};
EdgeText edgeTextBoxes(const std::vector<render::Overlay>& overlays, int width, int height,
                       const render::TextScale& scale, render::Font& font);

// Whether an overlay of the view shows an energy (a pass over the state and the springs a frame):
// a placeholder of the table that needsEnergies. Templates were checked when the scene loaded.
bool overlaysNeedEnergies(const render::View& view);

// --title: top centre, on a backing box, its {title} filled from the frame's values.
render::Overlay titleOverlay();

// A --compare tile's label (its method or dt; and its time in a sheet) where the scene has no
// overlay to say it: top centre, on a backing box, at the tile's text scale.
render::Overlay tileLabelOverlay();

class FrameOverlays {
 public:
  // Null when there is nothing to draw. `series`: the plots' (pipeline/clip_preparation.h), one
  // for each of view.plots. `drawTitle` false: {title} fills placeholders but is not drawn (a
  // --compare tile's; the frame draws it once across the tiles).
  // `scale`: a tile's (pipeline/tile_layout.h), at which its text and plots are drawn and its
  // plots laid out and checked against the tile; none: a frame's, image.height / 720.
  static Result<std::unique_ptr<FrameOverlays>> create(
      const render::View& view, const sim::Model& model, const std::string& sceneName,
      const std::string& title, std::vector<render::PlotSeries> series,
      std::shared_ptr<render::Font> font, bool drawTitle = true,
      std::optional<render::TextScale> scale = {});
  // Whether a placeholder asks for the energies (a pass over the state a frame).
  bool needsEnergies() const { return energies_; }
  void draw(media::Image& image, const SimulationFeed::Frame& frame);
  // The box of each overlay's text of this frame in `image`, in draw()'s order.
  std::vector<render::TextBox> boxes(const media::Image& image,
                                     const SimulationFeed::Frame& frame) const;
  // The box of each plot in `image` (laid out, stacked and scaled as draw() draws them).
  std::vector<render::TextBox> plotBoxes(const media::Image& image) const;
  // The text of overlay k for this frame (what draw() draws).
  std::string text(std::size_t k, const SimulationFeed::Frame& frame) const;
  // The recorded series of plot k.
  const render::PlotSeries& series(std::size_t k) const { return series_[k]; }

 private:
  std::vector<render::Overlay> overlays_;
  std::vector<render::TextTemplate> templates_;
  std::vector<render::Plot> plots_;
  std::vector<render::PlotSeries> series_;
  std::shared_ptr<render::Font> font_;
  std::optional<render::TextScale> scale_;
  std::string method_, scene_, title_;
  double dt_ = 0;
  bool energies_ = false;
};

}  // namespace flurry::pipeline
