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
#include "base/plural.h"
#include "cli/commands.h"
#include "cli/encode_options.h"
#include "cli/interrupt.h"
#include "cli/validators.h"
#include "media/image.h"
#include "pipeline/frame_loops.h"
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

// Why the loop ended, said once, as an exit code (0 when the clip simply finished): a blow-up is
// the scene's, named by its file; an interrupt is said only where no later line says it.
int reportEnd(const pipeline::RenderOptions& o, const Status& end, bool sayInterrupted = true) {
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

pipeline::LoopCallbacks callbacks(pipeline::SimulationFeed* feed, pipeline::Progress& progress,
                                  double start) {
  pipeline::LoopCallbacks c;
  if (feed) c.waiting = prewarmShown(*feed, progress, start);
  c.drawn = [&progress](std::int64_t written) { progress.update(written); };
  c.stop = interrupted;
  return c;
}

// The still: the feed's one frame drawn, with its overlays, and written as a PNG (to a temporary
// name, renamed when complete).
int renderStill(const pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
                pipeline::Progress& progress, pipeline::SimulationFeed& feed,
                render::Renderer& renderer, pipeline::FrameOverlays* overlays) {
  auto still =
      pipeline::drawStill(p.view, feed, renderer, overlays, prewarmShown(feed, progress, p.start));
  progress.end();
  if (!still) return reportEnd(o, still.error());
  std::error_code ec;  // a folder that cannot be made shows as writePng's error
  if (const fs::path parent = fs::path(o.video.output).parent_path(); !parent.empty())
    fs::create_directories(parent, ec);
  if (Status written = media::writePng(still->image, o.video.output); !written)
    return report(written.error(), "flurry render");
  if (!o.quiet)
    std::fprintf(stderr,
                 "flurry render: %s: frame %" PRId64 ", %.4g s into the clip (t = %.4g s), %dx%d\n",
                 o.video.output.c_str(), still->frame, double(still->frame) / p.simFps, still->time,
                 p.view.width, p.view.height);
  return kOk;
}

// The sheet, one PNG (a temporary name, renamed when complete).
int renderSheet(const pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
                pipeline::SimulationFeed& feed, render::Renderer& renderer,
                pipeline::FrameOverlays* overlays, render::Font& font) {
  auto sheet = pipeline::drawSheet(p, feed, renderer, overlays, font, o.title);
  if (!sheet) return reportEnd(o, sheet.error());
  if (Status written = media::writePng(*sheet, o.video.output); !written)
    return report(written.error(), "flurry render");
  if (!o.quiet)
    std::fprintf(stderr,
                 "flurry render: %s: %dx%d sheet of frames %" PRId64 "..%" PRId64 ", %dx%d\n",
                 o.video.output.c_str(), p.columns, p.rows, p.sheetFrames.front(),
                 p.sheetFrames.back(), sheet->width, sheet->height);
  return kOk;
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
    std::fprintf(stderr, "flurry render: %s %dx%d in %s (%s), in %.1f s\n",
                 counted(p.last - p.first, "frame").c_str(), p.view.width, p.view.height,
                 o.frames.c_str(), context.backendName().c_str(), wall);
}

// --compare's still or sheet, one PNG (a temporary name, renamed when complete).
int writeCompareImage(const pipeline::RenderOptions& o, const pipeline::RenderPlan& p,
                      render::Renderer& renderer, pipeline::CompareTiles& tiles) {
  const bool sheet = !p.sheetFrames.empty();
  auto image = sheet ? tiles.sheet(p, renderer, interrupted) : tiles.still(p, renderer);
  if (!image && image.error().kind == ErrorKind::Interrupted)
    return reportInterruptedBeforeFrames("flurry render");
  if (!image) return report(image.error(), "flurry render");
  if (Status written = media::writePng(*image, o.video.output); !written)
    return report(written.error(), "flurry render");
  if (o.quiet) return kOk;
  for (std::size_t k = 0; k < tiles.size(); ++k)
    if (tiles.blewUpAt(k) >= 0)
      std::fprintf(stderr, "flurry render: tile %zu (%s) blew up at t = %.4g s\n", k + 1,
                   p.comparedLabels[k].c_str(), tiles.blewUpAt(k));
  if (sheet)
    std::fprintf(stderr, "flurry render: %s: sheet of %zu runs x %s, %dx%d\n",
                 o.video.output.c_str(), tiles.size(),
                 counted(std::int64_t(p.sheetFrames.size()), "frame").c_str(), image->width,
                 image->height);
  else
    std::fprintf(stderr,
                 "flurry render: %s: %zu tiles of frame %" PRId64 ", %.4g s into the clip, %dx%d\n",
                 o.video.output.c_str(), tiles.size(), p.first, double(p.first) / p.simFps,
                 image->width, image->height);
  return kOk;
}

// --compare: each frame of the clip is the tiles' frames side by side (pipeline::CompareTiles).
int runCompare(pipeline::RenderOptions& o, pipeline::RenderPlan& p, render::Renderer& renderer,
               pipeline::Progress& progress, const std::shared_ptr<render::Font>& font) {
  auto tiles = pipeline::CompareTiles::create(o, p, font, interrupted);
  if (!tiles && tiles.error().kind == ErrorKind::Interrupted)
    return reportInterruptedBeforeFrames("flurry render");
  if (!tiles) return report(tiles.error(), "flurry render");
  if (pipeline::isStill(o) || !p.sheetFrames.empty())
    return writeCompareImage(o, p, renderer, **tiles);
  const int width = p.layout.width, height = p.layout.height;
  auto video = pipeline::openOutputs(o, p, width, height);
  if (!video) return report(video.error(), "flurry render");
  media::VideoEncoder* clip = video->get();
  pipeline::FramePipeline pipeline(std::move(*video), o.frames, width, height, 2,
                                   pipeline::kEncoderNice);
  const Status drawn = (*tiles)->draw(p, renderer, pipeline, callbacks(nullptr, progress, 0));
  progress.end();
  const bool stopped = !drawn && drawn.error().kind == ErrorKind::Interrupted;
  if (!drawn && !stopped) return report(drawn.error(), "flurry render");
  std::string target;
  const int finished =
      finishClip(pipeline, "flurry render", clip ? o.video.output : "", stopped, target);
  if (finished != kOk || o.quiet) return finished;
  for (std::size_t k = 0; k < (*tiles)->size(); ++k)
    if ((*tiles)->blewUpAt(k) >= 0)
      std::fprintf(stderr,
                   "flurry render: tile %zu (%s) blew up at t = %.4g s; its last good frame is "
                   "held, dimmed\n",
                   k + 1, p.comparedLabels[k].c_str(), (*tiles)->blewUpAt(k));
  if (clip)
    std::fprintf(stderr, "flurry render: %s, %zu tiles %dx%d\n",
                 pipeline::describeVideo(target, *clip).c_str(), (*tiles)->size(), p.columns,
                 p.rows);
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
  auto video = pipeline::openOutputs(o, p, p.view.width, p.view.height);
  if (!video) return report(video.error(), "flurry render");
  media::VideoEncoder* clip = video->get();
  pipeline::FramePipeline pipeline(std::move(*video), o.frames, p.view.width, p.view.height, 2,
                                   pipeline::kEncoderNice);
  const Status drawn = pipeline::drawClip(p.view, feed, renderer, pipeline, overlays,
                                          callbacks(&feed, progress, p.start));
  progress.end();
  const bool stopped = !drawn && drawn.error().kind == ErrorKind::Interrupted;
  if (!drawn && !stopped) return reportEnd(o, drawn);
  std::string target;
  const int finished =
      finishClip(pipeline, "flurry render", clip ? o.video.output : "", stopped, target);
  if (finished != kOk) return finished;
  if (!stopped && recordsChunk(o)) {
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
  if (o.video.output.empty() && o.frames.empty())  // .mp4 has no alpha: .webm for --transparent
    o.video.output = (fs::path("out") / (fs::path(o.scene).stem().string() +
                                         (o.video.transparent ? ".webm" : ".mp4")))
                         .string();
  // A pipe (-o -) has no folder for the cache: method = "auto" is chosen again each time.
  const std::string cache = !o.frames.empty() ? (fs::path(o.frames) / "method.json").string()
                            : o.video.output == media::kStdoutPath
                                ? ""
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
    auto renderer = pipeline::createRenderer(o, p, context);
    if (!renderer) return report(renderer.error(), "flurry render");
    return runCompare(o, p, **renderer, progress, *font);
  }
  auto overlays = pipeline::FrameOverlays::create(
      p.view, p.scene.model, fs::path(o.scene).stem().string(), o.title, p.series, *font,
      p.columns == 0,
      p.columns > 0 ? std::optional(pipeline::tileTextScale(p.layout)) : std::nullopt);
  if (!overlays) return report(overlays.error(), "flurry render");
  // The simulation (the prewarm first) starts now, on its own thread, while the GL context is
  // created and the shaders compiled (or replays the frames the preparation kept); the wall time
  // reported counts from here.
  std::unique_ptr<pipeline::SimulationFeed> feed =
      p.prepared ? std::make_unique<pipeline::SimulationFeed>(p.prepared)
                 : std::make_unique<pipeline::SimulationFeed>(
                       p.scene.model, std::move(p.resumed), p.start, p.simFps, p.first, p.last,
                       *overlays && (*overlays)->needsEnergies(), recordsChunk(o), interrupted);
  auto renderer = pipeline::createRenderer(o, p, context);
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
      ->check(framesFolder())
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
                  "Tiles of the scene under each choice, methods (euler,verlet,rk4) or steps "
                  "(dt=0.01,0.04), 2 to 4: a clip, a still with -o FILE.png, or a sheet with "
                  "--sheet CxN (a row for each choice)")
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
  cmd->add_flag("--transparent", o->video.transparent,
                "No backdrop: RGBA frames with alpha 0 where no particle is, kept in " +
                    media::alphaOutputList());
  cmd->add_flag("--no-msaa", o->noMsaa, "Turn off 4x multisample anti-aliasing");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress or summary lines");
  cmd->callback([o, exitCode] { *exitCode = runRender(*o); });
}

}  // namespace flurry::cli
