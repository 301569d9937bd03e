#include "pipeline/frame_loops.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/output_file.h"
#include "pipeline/clip_preparation.h"
#include "pipeline/encode_options.h"
#include "render/camera.h"

namespace flurry::pipeline {
namespace {

namespace fs = std::filesystem;

// Copies `tile` into the frame as tile k of the layout.
void placeTile(const media::Image& tile, const TileLayout& layout, int k, media::Image& frame) {
  for (int y = 0; y < tile.height; ++y)
    std::memcpy(frame.pixel(layout.x(k), layout.y(k) + y), tile.pixel(0, y),
                std::size_t(tile.width) * 4);
}

// The frame of a layout before its tiles: the gutters' colour, the title's band (rows above the
// tiles) the background's.
void fillTileFrame(const TileLayout& layout, const render::View& view, media::Image& frame) {
  if (frame.width != layout.width || frame.height != layout.height)
    frame = media::Image(layout.width, layout.height);
  auto byte = [](float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
  const Eigen::Vector3f gutter = gutterColor(view);
  for (int y = 0; y < layout.height; ++y) {
    const Eigen::Vector3f c = y < layout.band ? view.backgroundTop : gutter;
    const std::uint8_t rgba[4] = {byte(c.x()), byte(c.y()), byte(c.z()), 255};
    for (int x = 0; x < layout.width; ++x) std::memcpy(frame.pixel(x, y), rgba, 4);
  }
}

// A sheet's tile is drawn at its own size, with the lines thinned as the camera's scale shrinks
// from the whole frame's to the tile's: points have a size in world units and lines one in px,
// so drawn at the tile's size alone points shrank while lines kept their width. Drawing each
// tile at the frame's size and scaling it down was the other way: it costs a whole frame's
// pixels a tile (12 for a 4x3 sheet) and fades lines thinner than the factor, for the same look.
render::View sheetTileView(const RenderPlan& p, double time) {
  render::View v = p.view;
  const float tile = render::cameraMatrices(v.camera, v.width, v.height, time).pixelsPerUnit;
  const float frame =
      render::cameraMatrices(v.camera, p.layout.width, p.layout.height, time).pixelsPerUnit;
  if (frame > 0) v.lineWidth *= tile / frame;
  return v;
}

// A sheet tile's time, where the scene's HUD is: top right (scenes put their HUDs on the left).
render::Overlay sheetLabelOverlay() {
  render::Overlay label = tileLabelOverlay();
  label.anchor = render::Overlay::Anchor::TopRight;
  return label;
}

// The writer failed (acquire() gave no image): its error.
Status writerError(FramePipeline& out) {
  if (Status drained = out.drain(); !drained) return drained;
  return badInput("the frame writer stopped");  // not reached: a writer fails with its error
}

Status interruptedStatus() {
  return Error{ErrorKind::Interrupted, "interrupted", {}};
}

}  // namespace

Result<std::unique_ptr<render::Renderer>> createRenderer(
    const RenderOptions& o, const RenderPlan& p, std::unique_ptr<render::GlContext>& context) {
  const render::Backend backend = render::backendNamed(o.gl);
  // Multisampled frames are fill-bound: llvmpipe's threads rasterise them faster. Without MSAA
  // (many small sprites) the drawing thread does it for half the CPU (render/context.h).
  render::ContextResult made = render::createContext(backend, render::rasterFor(p.view.msaa));
  if (!made)
    return Error{ErrorKind::NoGl, "no GL context (--gl " + o.gl + "): " + made.error().message, {}};
  context = std::move(*made);
  auto created = render::Renderer::create(*context, p.view.width, p.view.height, p.view.msaa);
  if (!created) return sizeError(created.error(), o, p.scene);
  return std::move(*created);
}

Result<std::unique_ptr<media::VideoEncoder>> openOutputs(const RenderOptions& o,
                                                         const RenderPlan& p, int width,
                                                         int height) {
  if (!o.frames.empty() && !io::writableFolder(o.frames))
    return badInput(o.frames +
                    ": cannot write frames into this folder; choose a writable --frames DIR");
  if (o.video.output.empty()) return std::unique_ptr<media::VideoEncoder>();
  std::string error;
  auto video =
      openVideo(o.video, width, height, p.view.fps, encoderHalvesDraft(o), error, kEncoderNice);
  if (!video) return badInput(error);
  return video;
}

Status drawClip(const render::View& view, SimulationFeed& feed, render::Renderer& renderer,
                FramePipeline& out, FrameOverlays* overlays, const LoopCallbacks& callbacks) {
  SimulationFeed::Frame frame;
  while (feed.next(frame, callbacks.waiting)) {
    if (callbacks.stop && callbacks.stop()) return interruptedStatus();
    media::Image* image = out.acquire();
    if (!image) return writerError(out);
    renderer.render(*frame.list, view, frame.time, *image);
    if (overlays) overlays->draw(*image, frame);
    feed.release();
    out.submit(image, frame.index);
    if (callbacks.drawn) callbacks.drawn(out.written());
  }
  return feed.end();
}

Result<Still> drawStill(const render::View& view, SimulationFeed& feed, render::Renderer& renderer,
                        FrameOverlays* overlays, const std::function<void()>& waiting) {
  SimulationFeed::Frame frame;
  if (!feed.next(frame, waiting)) {
    const Status end = feed.end();
    return end ? Error{ErrorKind::BadInput, "the clip has no frame to draw", {}} : end.error();
  }
  Still still;
  renderer.render(*frame.list, view, frame.time, still.image);
  if (overlays) overlays->draw(still.image, frame);
  still.frame = frame.index, still.time = frame.time;
  feed.release();
  return still;
}

Result<media::Image> drawSheet(const RenderPlan& p, SimulationFeed& feed,
                               render::Renderer& renderer, FrameOverlays* overlays,
                               render::Font& font, const std::string& title) {
  media::Image sheet, tile;
  fillTileFrame(p.layout, p.view, sheet);
  const render::TextScale scale = tileTextScale(p.layout);
  const render::Overlay label = sheetLabelOverlay();
  std::size_t next = 0;
  SimulationFeed::Frame frame;
  while (next < p.sheetFrames.size() && feed.next(frame)) {
    if (frame.index == p.sheetFrames[next]) {
      renderer.render(*frame.list, sheetTileView(p, frame.time), frame.time, tile);
      if (overlays) overlays->draw(tile, frame);
      char text[64];
      std::snprintf(text, sizeof text, "t = %.2f s", frame.time);
      if (!overlays) render::drawText(tile, font, text, label, scale);  // a HUD says it itself
      placeTile(tile, p.layout, int(next), sheet);
      ++next;
    }
    feed.release();
  }
  if (!title.empty()) render::drawText(sheet, font, title, titleOverlay());  // once, in its band
  if (next < p.sheetFrames.size()) {
    const Status end = feed.end();
    return end ? Error{ErrorKind::BadInput, "the clip ended before the sheet's frames", {}}
               : end.error();
  }
  return sheet;
}

Result<std::unique_ptr<CompareTiles>> CompareTiles::create(const RenderOptions& o,
                                                           const RenderPlan& p,
                                                           std::shared_ptr<render::Font> font,
                                                           const sim::StopToken& stop) {
  std::unique_ptr<CompareTiles> out(new CompareTiles());
  out->font_ = font;
  out->title_ = o.title;
  out->tiles_.resize(p.compared.size());
  for (std::size_t k = 0; k < out->tiles_.size(); ++k) {
    Tile& tile = out->tiles_[k];
    std::vector<render::PlotSeries> series;
    if (k < p.tileSeries.size()) series = p.tileSeries[k];
    auto overlays =
        FrameOverlays::create(p.view, p.compared[k], fs::path(o.scene).stem().string(), o.title,
                              std::move(series), font, false, tileTextScale(p.layout));
    if (!overlays) return overlays.error();
    tile.overlays = std::move(*overlays);
    const bool energies = tile.overlays && tile.overlays->needsEnergies();
    if (k < p.tilePrepared.size() && p.tilePrepared[k])  // the preparation kept its frames
      tile.feed = std::make_unique<SimulationFeed>(p.tilePrepared[k]);
    else
      tile.feed = std::make_unique<SimulationFeed>(p.compared[k], nullptr, p.start, p.simFps,
                                                   p.first, p.last, energies, false, stop);
  }
  return out;
}

// The tile's next frame into tile.last (when `draw`; a sheet skips the frames between its
// columns), labelled; once its run has blown up, its last frame drawn stays, dimmed, with the
// time. False if the run ended otherwise (interrupted, out of memory).
bool CompareTiles::drawTile(Tile& tile, const std::string& label, const RenderPlan& p,
                            render::Renderer& renderer, bool draw) {
  const render::TextScale scale = tileTextScale(p.layout);
  if (tile.ended) return tile.blewUpAt >= 0;
  SimulationFeed::Frame frame;
  if (tile.feed->next(frame)) {
    if (draw) {
      const bool sheet = !p.sheetFrames.empty();
      renderer.render(*frame.list, sheet ? sheetTileView(p, frame.time) : p.view, frame.time,
                      tile.last);
      char time[32];
      std::snprintf(time, sizeof time, ", t = %.2f s", frame.time);
      if (tile.overlays)  // the scene's HUD says what it wants; a label would cover it
        tile.overlays->draw(tile.last, frame);
      else
        render::drawText(tile.last, *font_, label + (sheet ? time : ""), tileLabelOverlay(), scale);
    }
    tile.feed->release();
    return true;
  }
  tile.ended = true;
  if (const Status end = tile.feed->end(); end || end.error().kind != ErrorKind::BlowUp)
    return false;
  tile.blewUpAt = tile.feed->blowUpTime();
  if (tile.last.width == 0) tile.last = media::Image(p.view.width, p.view.height);
  for (std::size_t i = 0; i < tile.last.rgba.size(); ++i)
    if (i % 4 != 3) tile.last.rgba[i] = std::uint8_t(tile.last.rgba[i] * 2 / 5);
  render::Overlay middle = tileLabelOverlay();
  middle.anchor = render::Overlay::Anchor::Center;
  char text[96];
  std::snprintf(text, sizeof text, "%s\nblew up at t = %.4g s", label.c_str(), tile.blewUpAt);
  render::drawText(tile.last, *font_, text, middle, scale);
  return true;
}

Status CompareTiles::drawFrame(const RenderPlan& p, render::Renderer& renderer,
                               media::Image& image) {
  fillTileFrame(p.layout, p.view, image);
  for (std::size_t k = 0; k < tiles_.size(); ++k) {
    if (Status ok = nextTile(k, p, renderer, true); !ok) return ok;
    placeTile(tiles_[k].last, p.layout, int(k), image);
  }
  drawTitle(image);
  return {};
}

Status CompareTiles::nextTile(std::size_t k, const RenderPlan& p, render::Renderer& renderer,
                              bool draw) {
  if (drawTile(tiles_[k], p.comparedLabels[k], p, renderer, draw)) return {};
  const Status end = tiles_[k].feed->end();
  if (!end && end.error().kind == ErrorKind::Interrupted) return end;
  return badInput("a tile's run failed");
}

// Once across the frame, in the band above the tiles, at the frame's scale.
void CompareTiles::drawTitle(media::Image& image) const {
  if (!title_.empty()) render::drawText(image, *font_, title_, titleOverlay());
}

Status CompareTiles::draw(const RenderPlan& p, render::Renderer& renderer, FramePipeline& out,
                          const LoopCallbacks& callbacks) {
  for (std::int64_t f = p.first; f < p.last; ++f) {
    media::Image* image = out.acquire();
    if (!image) return writerError(out);
    if (callbacks.stop && callbacks.stop()) return interruptedStatus();
    if (Status ok = drawFrame(p, renderer, *image); !ok) return ok;
    out.submit(image, f);
    if (callbacks.drawn) callbacks.drawn(out.written());
  }
  return {};
}

Result<media::Image> CompareTiles::still(const RenderPlan& p, render::Renderer& renderer) {
  media::Image image;
  if (Status ok = drawFrame(p, renderer, image); !ok) return ok.error();
  return image;
}

Result<media::Image> CompareTiles::sheet(const RenderPlan& p, render::Renderer& renderer,
                                         const sim::StopToken& stop) {
  media::Image image;
  fillTileFrame(p.layout, p.view, image);
  std::size_t column = 0;
  for (std::int64_t f = p.first; f < p.last && column < p.sheetFrames.size(); ++f) {
    if (stop && stop()) return interruptedStatus().error();
    const bool drawn = f == p.sheetFrames[column];
    for (std::size_t k = 0; k < tiles_.size(); ++k) {
      if (Status ok = nextTile(k, p, renderer, drawn); !ok) return ok.error();
      if (drawn) placeTile(tiles_[k].last, p.layout, int(k * p.sheetFrames.size() + column), image);
    }
    column += drawn;
  }
  drawTitle(image);
  return image;
}

}  // namespace flurry::pipeline
