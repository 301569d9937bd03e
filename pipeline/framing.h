// How a render's camera frames the motion it draws, after the options have changed it: a scene
// without [render.camera] is fitted to the runs drawn (each --compare tile's), a scene's own camera
// is zoomed out when an override (--method, --dt, --compare) or --title leaves the motion less
// room than the scene's own run has. "Room" is the image less the text at its top and bottom
// edges: the motion keeps clear of the HUD lines and the title.
#pragma once

#include <vector>

#include "render/camera.h"
#include "render/text.h"
#include "render/view.h"
#include "sim/clip_bounds.h"

namespace flurry::pipeline {

// The widest a scene's own camera is zoomed out to hold an override's motion: past it the motion
// is a blow-up's or a drift's, and the scene's framing of everything else matters more.
inline constexpr float kMostZoomOut = 4;

// The rows of a width x height image (a frame or a tile) that drawn motion keeps to: the image
// less the boxes of the overlays anchored at its top and bottom edges (`at` ones and those at
// the sides' middles take no band), measured at `scale` with their template text (a template's
// lines are its frames' lines).
render::RowSpan freeRows(const std::vector<render::Overlay>& overlays, int width, int height,
                         const render::TextScale& scale, render::Font& font);

// One run's boxes (sim::ClipBounds::frame, of the points' centres and the lines' vertices),
// frame f at start + f / fps s, grown by `pad` each way: the points' radius, so that a point is
// held whole.
struct RunBoxes {
  const std::vector<sim::Box>* frames = nullptr;
  double start = 0, fps = 30, pad = 0;
};

// Whether every non-empty box of every run lies within `rows` of the camera's image.
bool runsHeld(const render::Camera& camera, int width, int height, const render::RowSpan& rows,
              const std::vector<RunBoxes>& runs);

// The least zoom-out factor in [1/16, 16] (render::zoomedOut) for which the runs are held (to
// 1 part in 1000); 16 if they are not held even there.
float zoomToHold(const render::Camera& camera, int width, int height, const render::RowSpan& rows,
                 const std::vector<RunBoxes>& runs);

}  // namespace flurry::pipeline
