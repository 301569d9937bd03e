// The frame loops of a render, after the plan and the preparation (pipeline/render_plan.h): the
// GL renderer and the outputs opened, then the feed's frames drawn with their overlays into a
// clip, one still, a contact sheet, or --compare's tiles side by side. They return what happened
// as a Status (the feed's end: a blow-up or an interrupt; the writer's error); the command prints
// and maps it to an exit code.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "media/image.h"
#include "media/video.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/overlays.h"
#include "pipeline/render_plan.h"
#include "pipeline/simulation_feed.h"
#include "render/context.h"
#include "render/renderer.h"
#include "render/text.h"

namespace flurry::pipeline {

// The encoder's threads and the frame writer run this much nicer than the drawing thread
// (media::EncodeSettings::threadNice): with frames queued they can wait, while every
// millisecond the drawing waits for a core is lost (snow, 2 cores: 13.2 s against 13.9 s).
inline constexpr int kEncoderNice = 10;

// The GL context (--gl's backend) and the renderer at the view's size, made before any output is
// opened: a machine without a usable GL leaves nothing behind. NoGl, or a size the GL cannot
// draw (sizeError).
Result<std::unique_ptr<render::Renderer>> createRenderer(
    const RenderOptions& o, const RenderPlan& p, std::unique_ptr<render::GlContext>& context);

// The PNG folder (--frames) and the video's temporary for frames of width x height, opened last
// of all; null without -o.
Result<std::unique_ptr<media::VideoEncoder>> openOutputs(const RenderOptions& o,
                                                         const RenderPlan& p, int width,
                                                         int height);

// What the loops report as they go.
struct LoopCallbacks {
  std::function<void()> waiting;            // while the first frame is simulated (the prewarm)
  std::function<void(std::int64_t)> drawn;  // frames written so far
  sim::StopToken stop;                      // polled between frames: Interrupted
};

// The feed's frames drawn into `out` until the clip ends: OK, or the feed's end (BlowUp,
// Interrupted, out of memory), Interrupted by `stop`, or the writer's error.
Status drawClip(const render::View& view, SimulationFeed& feed, render::Renderer& renderer,
                FramePipeline& out, FrameOverlays* overlays, const LoopCallbacks& callbacks);

// The feed's one frame drawn with its overlays.
struct Still {
  media::Image image;
  std::int64_t frame = 0;
  double time = 0;  // simulated s
};
Result<Still> drawStill(const render::View& view, SimulationFeed& feed, render::Renderer& renderer,
                        FrameOverlays* overlays, const std::function<void()>& waiting);

// --sheet: each of p.sheetFrames drawn at the tile's size with its overlays (or, without any,
// its time) at the tile's text scale, placed left to right, top to bottom in p.layout, gutters
// between them, and `title` (--title) once, in the band above them.
Result<media::Image> drawSheet(const RenderPlan& p, SimulationFeed& feed,
                               render::Renderer& renderer, FrameOverlays* overlays,
                               render::Font& font, const std::string& title);

// --compare: one tile per p.compared model, each its own feed and overlays (its model's method
// and dt in the HUD) at the tile's text scale, separators between them and --title once across
// the frame, in a band above them (p.layout); a tile whose run blows up holds its last good frame,
// dimmed, and the clip goes on. Its clip, its still (-o FILE.png) or its sheet (--sheet CxN: a
// row for each choice).
class CompareTiles {
 public:
  // The tiles' feeds started (replaying the frames the preparation kept, prepareRender's, or
  // simulating them), their overlays with the series the preparation recorded.
  static Result<std::unique_ptr<CompareTiles>> create(const RenderOptions& o, const RenderPlan& p,
                                                      std::shared_ptr<render::Font> font,
                                                      const sim::StopToken& stop);
  // The clip's frames, each the tiles' next frames side by side, into `out`. BadInput "a tile's
  // run failed" if one ended other than by blowing up; Interrupted; the writer's error.
  Status draw(const RenderPlan& p, render::Renderer& renderer, FramePipeline& out,
              const LoopCallbacks& callbacks);
  // The one frame of a still, the tiles side by side.
  Result<media::Image> still(const RenderPlan& p, render::Renderer& renderer);
  // A sheet: row k the p.sheetFrames of tile k's run.
  Result<media::Image> sheet(const RenderPlan& p, render::Renderer& renderer,
                             const sim::StopToken& stop);
  // The simulated time tile k blew up at; < 0 if it did not.
  double blewUpAt(std::size_t k) const { return tiles_[k].blewUpAt; }
  std::size_t size() const { return tiles_.size(); }

 private:
  struct Tile {
    std::unique_ptr<SimulationFeed> feed;
    std::unique_ptr<FrameOverlays> overlays;
    media::Image last;
    bool ended = false;
    double blewUpAt = -1;
  };
  bool drawTile(Tile& tile, const std::string& label, const RenderPlan& p,
                render::Renderer& renderer, bool draw);
  Status nextTile(std::size_t k, const RenderPlan& p, render::Renderer& renderer, bool draw);
  Status drawFrame(const RenderPlan& p, render::Renderer& renderer, media::Image& image);
  void drawTitle(media::Image& image) const;
  std::vector<Tile> tiles_;
  std::shared_ptr<render::Font> font_;
  std::string title_;  // drawn once a frame, across the tiles
};

}  // namespace flurry::pipeline
