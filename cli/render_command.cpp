// `flurry render SCENE [-o clip.mp4|.webm|.gif] [--frames DIR] [--quality draft|final --crf N
//  --preset P --codec C] [--method M --dt H] [--width W --height H --fps F --duration S
//  --frame-range A:B --seed N --from BAKE
//  --gl osmesa|egl|auto --no-msaa --threads N --quiet]`. With neither -o nor --frames the clip
// goes to out/SCENE.mp4.
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bake/chunk_record.h"
#include "cli/commands.h"
#include "cli/encode_options.h"
#include "cli/interrupt.h"
#include "cli/validators.h"
#include "media/image.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/overlays.h"
#include "pipeline/progress.h"
#include "pipeline/render_plan.h"
#include "pipeline/simulation_feed.h"
#include "render/context.h"
#include "render/renderer.h"
#include "render/text.h"
#include "scene/scene_loader.h"
#include "sim/checkpoint.h"
#include "sim/draw_list.h"
#include "sim/method.h"
#include "sim/simulation.h"
#include "study/auto_method.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

// The encoder's threads and the frame writer run this much nicer than the drawing thread
// (media::EncodeSettings::threadNice): with frames queued they can wait, while every
// millisecond the drawing waits for a core is lost (snow, 2 cores: 13.2 s against 13.9 s).
constexpr int kEncoderNice = 10;

// The output folder exists (created if need be) and accepts a file.
bool prepareFolder(const std::string& dir, std::string& error) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = fs::path(dir) / (".flurry-probe-" + std::to_string(::getpid()));
  std::FILE* f = ec ? nullptr : std::fopen(probe.c_str(), "wb");
  if (!f) {
    error = dir + ": cannot write frames into this folder; choose a writable --frames DIR";
    return false;
  }
  std::fclose(f);
  fs::remove(probe, ec);
  return true;
}

// Why the feed ended, said once, as an exit code (0 when it simply finished): a blow-up is the
// scene's, named by its file; an interrupt is said only where no later line says it.
int reportFeedEnd(const pipeline::RenderOptions& o, const pipeline::SimulationFeed& feed,
                  bool sayInterrupted = true) {
  const Status end = feed.end();
  if (end) return kOk;
  Error error = end.error();
  if (error.kind == ErrorKind::Interrupted && !sayInterrupted) return kInterruptedExit;
  if (error.kind == ErrorKind::BlowUp) error.where = SourceLocation{o.scene};
  return report(error, "flurry render");
}

// While the feed is still in the prewarm (before the clip's start): its simulated time.
std::function<void()> prewarmShown(const pipeline::SimulationFeed& feed,
                                   pipeline::Progress& progress, double start) {
  return [&feed, &progress, start] {
    if (start > 0 && feed.simulatedTime() < start)
      progress.phase("prewarm", feed.simulatedTime(), start, "s");
  };
}

// Simulates at dt (on the feed's thread, a frame ahead) and draws the last state at or before
// each frame's time into the pipeline. Returns an exit code; on Ctrl-C it stops after the frame
// being drawn (kInterruptedExit).
int renderFrames(const pipeline::RenderOptions& o, const render::View& view, double start,
                 pipeline::SimulationFeed& feed, render::Renderer& renderer,
                 pipeline::FramePipeline& pipeline, pipeline::Progress& progress,
                 pipeline::FrameOverlays* overlays) {
  pipeline::SimulationFeed::Frame frame;
  const auto waiting = prewarmShown(feed, progress, start);
  while (feed.next(frame, waiting)) {
    if (interrupted()) return kInterruptedExit;
    media::Image* image = pipeline.acquire();
    if (!image) {  // the writer failed: say why, stop drawing
      const Status drained = pipeline.drain();
      return drained ? kBadInput : report(drained.error(), "flurry render");
    }
    renderer.render(*frame.list, view, frame.time, *image);
    if (overlays) overlays->draw(*image, frame);
    feed.release();
    pipeline.submit(image, frame.index);
    progress.update(pipeline.written());
  }
  return reportFeedEnd(o, feed, /*sayInterrupted=*/false);  // the clip's end says it
}

// The still: the feed's one frame drawn, with its overlays, and written as a PNG (to a temporary
// name, renamed when complete).
int renderStill(const pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
                pipeline::Progress& progress, pipeline::SimulationFeed& feed,
                render::Renderer& renderer, pipeline::FrameOverlays* overlays) {
  pipeline::SimulationFeed::Frame frame;
  if (!feed.next(frame, prewarmShown(feed, progress, p.start))) {
    progress.end();
    return reportFeedEnd(o, feed);
  }
  media::Image image;
  renderer.render(*frame.list, p.view, frame.time, image);
  if (overlays) overlays->draw(image, frame);
  feed.release();
  std::error_code ec;  // a folder that cannot be made shows as writePng's error
  if (const fs::path parent = fs::path(o.video.output).parent_path(); !parent.empty())
    fs::create_directories(parent, ec);
  if (Status written = media::writePng(image, o.video.output); !written)
    return report(written.error(), "flurry render");
  if (!o.quiet)
    std::fprintf(stderr,
                 "flurry render: %s: frame %" PRId64 ", %.4g s into the clip (t = %.4g s), %dx%d\n",
                 o.video.output.c_str(), frame.index, double(frame.index) / p.simFps, frame.time,
                 p.view.width, p.view.height);
  return kOk;
}

// Copies `tile` into the sheet at column c, row r.
void placeTile(const media::Image& tile, int c, int r, media::Image& sheet) {
  for (int y = 0; y < tile.height; ++y)
    std::memcpy(sheet.pixel(c * tile.width, r * tile.height + y), tile.pixel(0, y),
                std::size_t(tile.width) * 4);
}

// The sheet: each chosen frame drawn at the tile's size with its overlays (or, without any, its
// time), placed left to right, top to bottom; one PNG (a temporary name, renamed when complete).
int renderSheet(const pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
                pipeline::SimulationFeed& feed, render::Renderer& renderer,
                pipeline::FrameOverlays* overlays, render::Font& font) {
  media::Image sheet(p.view.width * p.columns, p.view.height * p.rows), tile;
  render::Overlay label;
  label.anchor = render::Overlay::Anchor::TopRight;  // scenes put their HUDs on the left
  label.size = 40;
  label.box = true;
  std::size_t next = 0;
  pipeline::SimulationFeed::Frame frame;
  while (next < p.sheetFrames.size() && feed.next(frame)) {
    if (frame.index == p.sheetFrames[next]) {
      renderer.render(*frame.list, p.view, frame.time, tile);
      if (overlays) overlays->draw(tile, frame);
      char text[64];
      std::snprintf(text, sizeof text, "t = %.2f s", frame.time);
      if (!overlays) render::drawText(tile, font, text, label);  // a scene's HUD says it itself
      placeTile(tile, int(next) % p.columns, int(next) / p.columns, sheet);
      ++next;
    }
    feed.release();
  }
  if (next < p.sheetFrames.size()) {
    return reportFeedEnd(o, feed);
  }
  if (Status written = media::writePng(sheet, o.video.output); !written)
    return report(written.error(), "flurry render");
  if (!o.quiet)
    std::fprintf(stderr,
                 "flurry render: %s: %dx%d sheet of frames %" PRId64 "..%" PRId64 ", %dx%d\n",
                 o.video.output.c_str(), p.columns, p.rows, p.sheetFrames.front(),
                 p.sheetFrames.back(), sheet.width, sheet.height);
  return kOk;
}

// The GL context and the renderer, made before any output is opened: a machine without a
// usable GL leaves nothing behind.
Result<std::unique_ptr<render::Renderer>> createRenderer(
    const pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
    std::unique_ptr<render::GlContext>& context) {
  const render::Backend backend = o.gl == "osmesa" ? render::Backend::OSMesa
                                  : o.gl == "egl"  ? render::Backend::Egl
                                                   : render::Backend::Auto;
  // Multisampled frames are fill-bound: llvmpipe's threads rasterise them faster. Without MSAA
  // (many small sprites) the drawing thread does it for half the CPU (render/context.h).
  render::ContextResult made = render::createContext(backend, render::rasterFor(p.view.msaa));
  if (!made)
    return Error{ErrorKind::NoGl, "no GL context (--gl " + o.gl + "): " + made.error().message, {}};
  context = std::move(*made);
  auto created = render::Renderer::create(*context, p.view.width, p.view.height, p.view.msaa);
  if (!created) return pipeline::sizeError(created.error(), o, p.scene);
  return std::move(*created);
}

// The PNG folder and the video's temporary for frames of width x height, opened last of all.
Result<std::unique_ptr<media::VideoEncoder>> openOutputs(pipeline::RenderOptions& o,
                                                         const pipeline::RenderPlan& p, int width,
                                                         int height) {
  std::string error;
  if (!o.frames.empty() && !prepareFolder(o.frames, error)) return badInput(error);
  if (o.video.output.empty()) return std::unique_ptr<media::VideoEncoder>();
  auto video = pipeline::openVideo(o.video, width, height, p.view.fps, false, error, kEncoderNice);
  if (!video) return badInput(error);
  return video;
}

void printSummary(const pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
                  const media::VideoEncoder* clip, const std::string& target,
                  const render::GlContext& context, double wall) {
  if (o.quiet) return;
  if (clip)
    std::fprintf(stderr, "flurry render: %s, in %.1f s (%.1f frames/s)\n",
                 pipeline::describeVideo(target, *clip).c_str(), wall,
                 double(p.last - p.first) / wall);
  if (!o.frames.empty())
    std::fprintf(stderr, "flurry render: %" PRId64 " frames %dx%d in %s (%s), in %.1f s\n",
                 p.last - p.first, p.view.width, p.view.height, o.frames.c_str(),
                 context.backendName().c_str(), wall);
}

// One tile of a --compare clip: its simulation, overlays and the last frame it drew.
struct CompareTile {
  std::unique_ptr<pipeline::SimulationFeed> feed;
  std::unique_ptr<pipeline::FrameOverlays> overlays;
  media::Image last;
  bool ended = false;
  double blewUpAt = -1;  // s; < 0: did not blow up
};

// The tile's next frame into tile.last, labelled; once its run has blown up, its last good frame
// stays, dimmed, with the time. False if the run ended otherwise (interrupted, out of memory).
bool drawTile(CompareTile& tile, const std::string& label, const pipeline::RenderPlan& p,
              render::Renderer& renderer, render::Font& font) {
  render::Overlay top;
  top.anchor = render::Overlay::Anchor::Top;
  top.size = 40;
  top.box = true;
  if (tile.ended) return tile.blewUpAt >= 0;
  pipeline::SimulationFeed::Frame frame;
  if (tile.feed->next(frame)) {
    renderer.render(*frame.list, p.view, frame.time, tile.last);
    if (tile.overlays)  // the scene's HUD says what it wants; a label would cover it
      tile.overlays->draw(tile.last, frame);
    else
      render::drawText(tile.last, font, label, top);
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
  render::Overlay middle = top;
  middle.anchor = render::Overlay::Anchor::Center;
  char text[96];
  std::snprintf(text, sizeof text, "%s\nblew up at t = %.4g s", label.c_str(), tile.blewUpAt);
  render::drawText(tile.last, font, text, middle);
  return true;
}

// Each tile's simulation feed and overlays (its model's own method and dt in the HUD).
Result<std::vector<CompareTile>> makeTiles(const pipeline::RenderOptions& o,
                                           const pipeline::RenderPlan& p,
                                           const std::shared_ptr<render::Font>& font) {
  std::vector<CompareTile> tiles(p.compared.size());
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    auto series = pipeline::recordSeries(p.compared[k], p.view.plots, p.start, p.simFps,
                                         render::clipFrameCount(p.duration, p.simFps), interrupted);
    if (!series) return series.error();
    auto overlays =
        pipeline::FrameOverlays::create(p.view, p.compared[k], fs::path(o.scene).stem().string(),
                                        o.title, std::move(*series), font);
    if (!overlays) return overlays.error();
    tiles[k].overlays = std::move(*overlays);
    const bool energies = tiles[k].overlays && tiles[k].overlays->needsEnergies();
    tiles[k].feed = std::make_unique<pipeline::SimulationFeed>(
        p.compared[k], nullptr, p.start, p.simFps, p.first, p.last, energies, false, interrupted);
  }
  return tiles;
}

// The frames of the clip, each the tiles' next frames side by side. An exit code: kBadInput if
// a tile's run ended other than by blowing up (or the pipeline failed), kInterruptedExit on
// Ctrl-C.
int drawComparedFrames(const pipeline::RenderPlan& p, std::vector<CompareTile>& tiles,
                       render::Renderer& renderer, render::Font& font,
                       pipeline::FramePipeline& pipeline, pipeline::Progress& progress) {
  const int width = p.view.width * p.columns, height = p.view.height * p.rows;
  for (std::int64_t f = p.first; f < p.last; ++f) {
    media::Image* image = pipeline.acquire();
    if (interrupted() || !image) return image ? kInterruptedExit : kBadInput;
    if (image->width != width || image->height != height) *image = media::Image(width, height);
    for (std::size_t k = 0; k < tiles.size(); ++k) {
      if (!drawTile(tiles[k], p.comparedLabels[k], p, renderer, font)) {
        const Status end = tiles[k].feed->end();
        return !end && end.error().kind == ErrorKind::Interrupted ? kInterruptedExit : kBadInput;
      }
      placeTile(tiles[k].last, int(k) % p.columns, int(k) / p.columns, *image);
    }
    pipeline.submit(image, f);
    progress.update(pipeline.written());
  }
  return kOk;
}

// --compare: each frame of the clip is the tiles' frames side by side, each tile the scene under
// one choice; a tile whose run blows up holds its last good frame, dimmed, and the clip goes on.
int runCompare(pipeline::RenderOptions& o, pipeline::RenderPlan& p, render::Renderer& renderer,
               pipeline::Progress& progress, const std::shared_ptr<render::Font>& font) {
  auto tiles = makeTiles(o, p, font);
  if (!tiles && tiles.error().kind == ErrorKind::Interrupted)
    return reportInterruptedBeforeFrames("flurry render");
  if (!tiles) return report(tiles.error(), "flurry render");
  auto video = openOutputs(o, p, p.view.width * p.columns, p.view.height * p.rows);
  if (!video) return report(video.error(), "flurry render");
  media::VideoEncoder* clip = video->get();
  pipeline::FramePipeline pipeline(std::move(*video), o.frames, p.view.width * p.columns,
                                   p.view.height * p.rows, 2, kEncoderNice);
  const int code = drawComparedFrames(p, *tiles, renderer, *font, pipeline, progress);
  progress.end();
  if (code == kBadInput) {
    if (const Status drained = pipeline.drain(); !drained)
      return report(drained.error(), "flurry render");
    std::cerr << "flurry render: a tile's run failed\n";
    return code;
  }
  std::string target;
  const int finished = finishClip(pipeline, "flurry render", clip ? o.video.output : "",
                                  code == kInterruptedExit, target);
  if (finished != kOk || o.quiet) return finished;
  for (std::size_t k = 0; k < tiles->size(); ++k)
    if ((*tiles)[k].blewUpAt >= 0)
      std::fprintf(stderr,
                   "flurry render: tile %zu (%s) blew up at t = %.4g s; its last good frame is "
                   "held, dimmed\n",
                   k + 1, p.comparedLabels[k].c_str(), (*tiles)[k].blewUpAt);
  if (clip)
    std::fprintf(stderr, "flurry render: %s, %zu tiles %dx%d\n",
                 pipeline::describeVideo(target, *clip).c_str(), tiles->size(), p.columns, p.rows);
  return kOk;
}

// A --frame-range into --frames (a clip, not a sheet, still or --compare) leaves a chunk record.
bool recordsChunk(const pipeline::RenderOptions& o) {
  return !o.frameRange.empty() && !o.frames.empty() && o.compare.empty() && o.sheet.empty() &&
         !pipeline::isStill(o);
}

// The clip: frames into the pipeline (PNGs, the video, or both), then the summary.
int renderClip(pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
               pipeline::SimulationFeed& feed, render::Renderer& renderer,
               const render::GlContext& context, pipeline::FrameOverlays* overlays,
               pipeline::Progress& progress) {
  auto video = openOutputs(o, p, p.view.width, p.view.height);
  if (!video) return report(video.error(), "flurry render");
  media::VideoEncoder* clip = video->get();
  pipeline::FramePipeline pipeline(std::move(*video), o.frames, p.view.width, p.view.height, 2,
                                   kEncoderNice);
  const int code = renderFrames(o, p.view, p.start, feed, renderer, pipeline, progress, overlays);
  progress.end();
  if (code != kOk && code != kInterruptedExit) return code;
  std::string target;
  const int finished = finishClip(pipeline, "flurry render", clip ? o.video.output : "",
                                  code == kInterruptedExit, target);
  if (finished != kOk) return finished;
  if (code == kOk && recordsChunk(o)) {
    if (Status ok =
            bake::writeChunkRecord(pipeline::chunkIdentity(o, p), o.frames, feed.stateHashes());
        !ok)
      return report(ok.error(), "flurry render");
  }
  printSummary(o, p, clip, target, context, progress.seconds());
  return kOk;
}

// The plan, with method = "auto" resolved (cached beside the output) and the clip prepared
// (pipeline::prepareRender: the camera framed, the plots' series, the frames kept), with its
// progress shown.
Status settlePlan(pipeline::RenderOptions& o, pipeline::RenderPlan& p,
                  pipeline::Progress& progress) {
  if (o.video.output.empty() && o.frames.empty())
    o.video.output = (fs::path("out") / (fs::path(o.scene).stem().string() + ".mp4")).string();
  const std::string cache = !o.frames.empty() ? (fs::path(o.frames) / "method.json").string()
                                              : o.video.output + ".method.json";
  const double start = p.scene.model.prewarm;
  return pipeline::settleRender(o, p, cache, interrupted,
                                [&](std::int64_t k, std::int64_t n, double t) {
                                  if (t >= 0 && start > 0)
                                    progress.phase("preparing: prewarm", t, start, "s");
                                  else if (t < 0)
                                    progress.phase("preparing frame", double(k), double(n), "");
                                });
}

// A chunk (--frame-range with --frames, no video) whose record matches and whose frames all
// hash as recorded is not rendered again; one that must be loses its old record first, so that
// a record is only ever of a complete chunk.
bool chunkIsRendered(const pipeline::RenderOptions& o, const pipeline::RenderPlan& p) {
  if (!recordsChunk(o) || !o.video.output.empty()) return false;
  const std::string why = bake::whyRenderAgain(pipeline::chunkIdentity(o, p), o.frames);
  if (why.empty()) {
    std::fprintf(stderr,
                 "flurry render: frames %" PRId64 "..%" PRId64
                 " already rendered (hashes match); skipped\n",
                 p.first, p.last - 1);
    return true;
  }
  std::error_code ec;
  if (fs::remove(bake::chunkRecordPath(o.frames, p.first, p.last), ec) && !o.quiet)
    std::fprintf(stderr, "flurry render: rendering frames %" PRId64 "..%" PRId64 " again: %s\n",
                 p.first, p.last - 1, why.c_str());
  return false;
}

int runRender(pipeline::RenderOptions o) {
  // From the first moment: a Ctrl-C at any point ends cleanly, never with a temporary left.
  catchInterrupts();
  Result<pipeline::RenderPlan> planned = pipeline::planRender(o);
  if (!planned) return report(planned.error(), "flurry render");
  pipeline::RenderPlan& p = *planned;
  if (chunkIsRendered(o, p)) return kOk;
  pipeline::Progress progress("flurry render", p.last - p.first, o.quiet);
  if (Status ok = settlePlan(o, p, progress); !ok) {
    progress.end();
    if (ok.error().kind == ErrorKind::Interrupted)
      return reportInterruptedBeforeFrames("flurry render");  // in the preparation pass
    return report(ok.error(), "flurry render");
  }
  auto font = pipeline::fontForText(p.scene, p.view, !o.title.empty() || p.columns > 0);
  if (!font) return report(font.error(), "flurry render");
  std::unique_ptr<render::GlContext> context;
  if (!p.compared.empty()) {
    auto renderer = createRenderer(o, p, context);
    if (!renderer) return report(renderer.error(), "flurry render");
    return runCompare(o, p, **renderer, progress, *font);
  }
  auto overlays = pipeline::FrameOverlays::create(
      p.view, p.scene.model, fs::path(o.scene).stem().string(), o.title, p.series, *font);
  if (!overlays) return report(overlays.error(), "flurry render");
  // The simulation (the prewarm first) starts now, on its own thread, while the GL context is
  // created and the shaders compiled (or replays the frames the preparation kept); the wall time
  // reported counts from here.
  std::unique_ptr<pipeline::SimulationFeed> feed =
      p.prepared ? std::make_unique<pipeline::SimulationFeed>(p.prepared)
                 : std::make_unique<pipeline::SimulationFeed>(
                       p.scene.model, std::move(p.resumed), p.start, p.simFps, p.first, p.last,
                       *overlays && (*overlays)->needsEnergies(), recordsChunk(o), interrupted);
  auto renderer = createRenderer(o, p, context);
  if (!renderer) return report(renderer.error(), "flurry render");
  if (interrupted()) return reportInterruptedBeforeFrames("flurry render");
  if (pipeline::isStill(o)) return renderStill(o, p, progress, *feed, **renderer, overlays->get());
  if (p.columns > 0) return renderSheet(o, p, *feed, **renderer, overlays->get(), **font);
  return renderClip(o, p, *feed, **renderer, *context, overlays->get(), progress);
}

}  // namespace

void addRenderCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<pipeline::RenderOptions>();
  CLI::App* cmd =
      app.add_subcommand("render", "Simulate a scene and render it to a video (" +
                                       media::videoExtensions() + ") and/or PNG frames");
  cmd->add_option("scene", o->scene, "Scene file (.toml)")->required();
  addEncodeOptions(
      cmd, o->video,
      "Video file: " + media::videoExtensionList(" or ") + "; or one still, .png (--at)");
  cmd->get_option("--output")->default_str("out/SCENE.mp4 unless --frames is given");
  cmd->add_option("--frames", o->frames, "Folder for frame_00000.png ... (with -o: both)")
      ->default_str("none");
  cmd->add_option("--width", o->width, "Image width in px")
      ->check(numberIn(1, 16384))
      ->default_str("the scene's, 1280");
  cmd->add_option("--height", o->height, "Image height in px")
      ->check(numberIn(1, 16384))
      ->default_str("the scene's, 720");
  cmd->add_option("--fps", o->fps, "Frames per second of simulated time")
      ->check(positiveNumber())
      ->default_str("the scene's, 30");
  cmd->add_option("--speed", o->speed,
                  "Simulated seconds per second of clip: 0.25 is slow motion, 4 fast forward")
      ->check(positiveNumber());
  cmd->add_option("--duration", o->duration,
                  "Simulated time the clip shows, s (it plays for duration / speed)")
      ->check(positiveNumber())
      ->default_str("the scene's");
  cmd->add_option("--prewarm", o->prewarm, "Seconds simulated before the first frame")
      ->check(nonNegativeNumber())
      ->default_str("the scene's, 0");
  cmd->add_option("--frame-range", o->frameRange, "Frames A:B to write, half-open [A, B)")
      ->default_str("all");
  cmd->add_option("--method", o->method, "Integrator, overrides the scene: " + sim::methodList())
      ->default_str("the scene's");
  cmd->add_option("--dt", o->dt, "Time step in s, overrides the scene")
      ->check(positiveNumber())
      ->default_str("the scene's");
  cmd->add_option("--compare", o->compare,
                  "One clip of tiles, the scene under each choice: methods (euler,verlet,rk4) or "
                  "steps (dt=0.01,0.04), 2 to 4")
      ->default_str("none");
  cmd->add_option("--sheet", o->sheet,
                  "With -o FILE.png: a contact sheet of CxR frames evenly spaced over the clip, "
                  "each labelled with its time")
      ->default_str("none");
  cmd->add_option("--at", o->at, "With -o FILE.png: the still at this time into the clip, s")
      ->check(nonNegativeNumber())
      ->default_str("its last frame");
  cmd->add_option("--title", o->title, "Text drawn at the top of every frame, on a box")
      ->default_str("none");
  cmd->add_option("--seed", o->seed, "Seed for every random choice, replaces the scene's")
      ->check(nonNegativeNumber())
      ->default_str("the scene's");
  cmd->add_option("--gl", o->gl, "GL backend")
      ->check(CLI::IsMember({"auto", "osmesa", "egl"}))
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Threads for per-particle forces (same frames)")
      ->check(numberIn(1, 256))
      ->default_str("the scene's, 1");
  cmd->add_option("--load-state", o->loadState,
                  "Start the clip at a checkpoint's time (`flurry sim --save-state`)")
      ->default_str("the scene's prewarm");
  cmd->add_option("--from", o->from,
                  "Start from the latest checkpoint at or before the first frame of a bake "
                  "(`flurry bake`), with its seed, method and dt (docs/farm.md)")
      ->default_str("none");
  cmd->add_option("--max-memory", o->maxMemory,
                  "Refuse a render estimated to need more memory than this (512M, 4G)")
      ->check(byteSize())
      ->default_str("the machine's memory");
  cmd->add_flag("--no-msaa", o->noMsaa, "Turn off 4x multisample anti-aliasing");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress or summary lines");
  cmd->callback([o, exitCode] { *exitCode = runRender(*o); });
}

}  // namespace flurry::cli
