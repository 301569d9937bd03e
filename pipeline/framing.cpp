#include "pipeline/framing.h"

#include <algorithm>
#include <cmath>

#include "pipeline/overlays.h"

namespace flurry::pipeline {

render::RowSpan freeRows(const std::vector<render::Overlay>& overlays, int width, int height,
                         const render::TextScale& scale, render::Font& font) {
  const EdgeText text = edgeTextBoxes(overlays, width, height, scale, font);
  render::RowSpan rows{0, float(height)};
  for (const render::TextBox& box : text.top) rows.top = std::max(rows.top, box.y1);
  for (const render::TextBox& box : text.bottom) rows.bottom = std::min(rows.bottom, box.y0);
  if (rows.bottom - rows.top < 0.25f * float(height))  // text everywhere: the whole image
    rows = {0, float(height)};
  return rows;
}

bool runsHeld(const render::Camera& camera, int width, int height, const render::RowSpan& rows,
              const std::vector<RunBoxes>& runs) {
  for (const RunBoxes& run : runs)
    for (std::size_t f = 0; f < run.frames->size(); ++f) {
      const sim::Box& box = (*run.frames)[f];
      const double t = run.start + double(f) / run.fps;
      const sim::Vec3 pad = sim::Vec3::Constant(run.pad);
      if (!box.empty() &&
          !render::boxInRows(camera, width, height, t, box.lo - pad, box.hi + pad, rows))
        return false;
    }
  return true;
}

// Bisection on the logarithm of the factor: holding is monotone in it (a larger factor shows a
// larger part of the plane through what the camera looks at), 20 halvings of the 2 ln 16 span.
float zoomToHold(const render::Camera& camera, int width, int height, const render::RowSpan& rows,
                 const std::vector<RunBoxes>& runs) {
  auto held = [&](double log) {
    return runsHeld(render::zoomedOut(camera, float(std::exp(log))), width, height, rows, runs);
  };
  double lo = std::log(1.0 / 16), hi = std::log(16.0);
  if (!held(hi)) return 16;
  if (held(lo)) return 1.0f / 16;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (held(mid) ? hi : lo) = mid;
  }
  return float(std::exp(hi));
}

}  // namespace flurry::pipeline
