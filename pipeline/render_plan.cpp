#include "pipeline/render_plan.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bake/checkpoint_file.h"
#include "pipeline/framing.h"
#include "pipeline/memory_limit.h"
#include "pipeline/overlays.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/view.h"
#include "scene/clip_checks.h"
#include "scene/model_overrides.h"
#include "sim/checkpoint.h"
#include "sim/memory.h"
#include "sim/method.h"
#include "study/auto_method.h"

namespace flurry::pipeline {
namespace {

namespace fs = std::filesystem;

// The encoder's memory a pixel of the frame (x264's lookahead, references and analysis planes)
// measured from peak RSS: 64x64 134 MB; 1920x1080 522 MB and 3840x2160 1602 MB, 178 B a pixel in
// all, of which 120 are neither the renderer's nor the pipeline's.
constexpr double kEncoderBytesPerPixel = 120;

// "A:B" is the half-open range of frame indices [A, B); either side may be empty.
bool parseRange(const std::string& text, std::int64_t count, std::int64_t& first,
                std::int64_t& last) {
  first = 0;
  last = count;
  if (text.empty()) return true;
  const auto colon = text.find(':');
  if (colon == std::string::npos) return false;
  try {
    if (colon > 0) first = std::stoll(text.substr(0, colon));
    if (colon + 1 < text.size()) last = std::stoll(text.substr(colon + 1));
  } catch (const std::exception&) {
    return false;
  }
  return first >= 0 && first < last && last <= count;
}

// --method and --dt replace the scene's integrator, as for `flurry sim`. With method = "auto"
// the dt is the tool's choice: a --dt alone would be overridden by it, so it is refused.
Status overrideIntegrator(const RenderOptions& o, RenderPlan& p) {
  sim::Model& m = p.scene.model;
  if (!o.method.empty() || o.dt > 0) p.own = m;  // the run the scene's camera was made for
  const RenderOptions::Source& src = o.source;
  Status ok = scene::overrideMethod(o.method, m, src.method);
  if (ok) ok = scene::overrideDt(o.dt, m, src.dt, src.dtRemedy, p.scene.at("method"));
  if (ok || src.context.empty()) return ok;
  return badInput(src.context + ok.error().message, src.dtAt);
}

void applyOverrides(const RenderOptions& o, RenderPlan& p) {
  p.view = p.scene.view;
  if (o.width > 0) p.view.width = o.width;
  if (o.height > 0) p.view.height = o.height;
  if (draftHalves(o) && !encoderHalvesDraft(o)) {  // frames and stills: drawn small
    p.view.width = std::max(2, p.view.width / 2);
    p.view.height = std::max(2, p.view.height / 2);
  }
  if (o.fps > 0) p.view.fps = o.fps;
  p.simFps = p.view.fps / o.speed;
  if (o.noMsaa) p.view.msaa = false;
  p.view.transparent = o.video.transparent;
  p.duration = o.duration > 0 ? o.duration : p.scene.model.duration;
  if (o.prewarm >= 0) p.scene.model.prewarm = o.prewarm;
  if (o.threads > 0) p.scene.model.threads = o.threads;
  p.start = p.scene.model.prewarm;
}

// A checkpoint is loaded (and refused) before any output is opened; the clip starts at its time
// instead of the prewarm.
Status resumeFromCheckpoint(const RenderOptions& o, RenderPlan& p) {
  if (o.loadState.empty()) return {};
  if (o.prewarm >= 0)
    return badInput("--prewarm and --load-state both say where the clip starts; give one");
  if (p.scene.model.autoMethod)
    return badInput(
        "method = \"auto\" cannot resume from a checkpoint; give the method and dt "
        "the checkpoint was saved with",
        p.scene.at("method"));
  p.resumed = sim::Simulation::create(p.scene.model);
  if (auto info = bake::loadCheckpointFile(o.loadState, *p.resumed); !info) return info.error();
  p.start = p.resumed->time();
  return {};
}

// --from takes where the clip starts, its seed, method and dt from the bake: the options that
// would say otherwise are refused, each by name, as are the renders that are not frames of the
// baked clip.
Status checkFromOptions(const RenderOptions& o) {
  if (o.from.empty()) return {};
  const std::string fixed = "; the bake in " + o.from + " fixed it (" + bake::manifestPath(o.from) +
                            "): drop it, or bake again with it";
  const std::string clip =
      ": --from renders frames of the baked clip; give --frame-range A:B with --frames DIR or "
      "-o CLIP";
  const struct {
    bool given;
    const char* option;
    std::string why;
  } refused[] = {
      {!o.loadState.empty(), "--load-state", " both say where the clip starts; give one"},
      {o.prewarm >= 0, "--prewarm", ": where the clip starts" + fixed},
      {!o.method.empty(), "--method", ": the method" + fixed},
      {o.dt > 0, "--dt", ": the time step" + fixed},
      {o.seed >= 0, "--seed", ": the seed" + fixed},
      {!o.compare.empty(), "--compare", clip},
      {!o.sheet.empty(), "--sheet", clip},
      {isStill(o), "a still (-o FILE.png)", clip},
  };
  for (const auto& r : refused)
    if (r.given) return badInput(std::string("--from and ") + r.option + r.why);
  return {};
}

// The bake's method and dt replace the scene's (its seed was given to the loader), and the
// scene must be the one baked: the hash of its file's bytes and the seed.
Status applyBake(const RenderOptions& o, RenderPlan& p) {
  if (!p.bake) return {};
  const bake::BakeManifest& b = *p.bake;
  const SourceLocation file{bake::manifestPath(o.from)};
  sim::Model& m = p.scene.model;
  if (Status ok = scene::overrideMethod(b.method, m, "the manifest's 'method'"); !ok)
    return badInput(ok.error().message, file);
  m.dt = b.dt;
  if (const std::uint64_t mine = sim::checkpointSceneHash(m); mine != b.sceneHash) {
    char why[256];
    std::snprintf(why, sizeof why,
                  "'scene_hash' %016" PRIx64 " is not %s's (%016" PRIx64 " with seed %" PRIu64
                  "): the bake is of another scene file ('scene': %s) or of this one before it "
                  "changed; bake this scene again",
                  b.sceneHash, o.scene.c_str(), mine, m.seed, b.scene.c_str());
    return badInput(why, file);
  }
  // The scene's bytes are the baked ones: a scene without [render.camera] has its clip's box.
  if (b.cameraFitted == p.scene.view.cameraGiven)
    return badInput(std::string("'bounds' is ") + (b.cameraFitted ? "a box" : "null") + ", but " +
                        o.scene + (b.cameraFitted ? " has" : " has no") +
                        " [render.camera]: the manifest is not the bake's; bake this scene again",
                    file);
  if (p.simFps != b.fps || p.duration != b.duration) {
    std::ostringstream why;
    why << "the bake is of a clip of " << b.duration << " s at " << b.fps
        << " frames/s, this render's is " << p.duration << " s at " << p.simFps
        << "; drop --fps, --speed and --duration, or bake the clip you render";
    return badInput(why.str(), file);
  }
  return {};
}

// The latest checkpoint at or before frame `first`'s step, loaded (sim::loadCheckpoint checks
// its header against the scene and its state against its hash) and checked against the
// manifest's state hash. The clip still starts at the prewarm: the feed steps on from the
// checkpoint to each frame's step, as a run from t = 0 does.
Status resumeFromBake(const RenderOptions& o, RenderPlan& p) {
  if (!p.bake) return {};
  const bake::BakeManifest& b = *p.bake;
  const double dt = p.scene.model.dt;
  const std::int64_t target = sim::stepAtOrBefore(p.start + double(p.first) / p.simFps, dt);
  std::size_t k = b.checkpoints.size();
  while (k > 0 && b.checkpoints[k - 1].step > target) --k;
  if (k == 0)
    return badInput("no checkpoint at or before frame " + std::to_string(p.first) + " (step " +
                        std::to_string(target) + "); bake the scene again",
                    SourceLocation{bake::manifestPath(o.from)});
  const bake::BakedCheckpoint& c = b.checkpoints[k - 1];
  const std::string path = (fs::path(o.from) / c.file).string();
  // Its header first, against every field of the manifest it vouches for (the method above
  // all: sim::loadCheckpoint takes the model's), then its state.
  // At most the size of a checkpoint of this scene (the model fixes its arrays' lengths): a
  // large file that is no checkpoint of it is refused by its size, not read.
  p.resumed = sim::Simulation::create(p.scene.model);
  auto bytes = io::readFile(path, sim::checkpointSize(*p.resumed), "checkpoint");
  if (!bytes) return bytes.error();
  auto header = sim::readCheckpointInfo(*bytes);
  if (!header) return badInput(header.error().message, SourceLocation{path});
  if (Status ok = bake::checkBakedCheckpoint(o.from, b, c, *header); !ok) return ok;
  if (header->stateHash != c.stateHash || header->step != c.step) {
    char why[256];
    std::snprintf(why, sizeof why,
                  "state hash %016" PRIx64 " at step %" PRId64 ", where %s says %016" PRIx64
                  " at step %" PRId64 ": the file is not the one baked; bake the scene again",
                  header->stateHash, header->step, bake::manifestPath(o.from).c_str(), c.stateHash,
                  c.step);
    return badInput(why, SourceLocation{path});
  }
  auto info = sim::loadCheckpoint(*bytes, *p.resumed);
  if (!info) return badInput(info.error().message, SourceLocation{path});
  p.bakedCheckpoint = k - 1;
  return {};
}

// The simulation with its 2 draw lists in flight (pipeline/simulation_feed.h; --compare: one a
// tile), the renderer at the view's (a tile's) size, the pipeline's 4 images of the frame
// (pipeline/frame_pipeline.h) and the encoder's frames (x264's lookahead and references:
// kEncoderBytesPerPixel).
Status checkRenderMemory(const RenderOptions& o, const RenderPlan& p) {
  sim::MemoryEstimate sim = sim::estimateMemory(p.scene.model, 2);
  if (!p.compared.empty()) sim = {};
  for (const sim::Model& m : p.compared) {
    const sim::MemoryEstimate tile = sim::estimateMemory(m, 2);
    sim.particles += tile.particles, sim.springs += tile.springs, sim.trails += tile.trails;
    sim.drawLists += tile.drawLists;
  }
  const int tiles = std::max(1, p.columns) * std::max(1, p.rows);
  const double pixels = p.layout.columns > 0 ? double(p.layout.width) * double(p.layout.height)
                                             : double(p.view.width) * double(p.view.height) * tiles;
  const double frames = render::estimateRendererBytes(p.view.width, p.view.height, p.view.msaa) +
                        pixels * (4 * 4 + kEncoderBytesPerPixel);
  const double limit = o.maxMemory.empty() ? 0 : parseByteSize(o.maxMemory);
  const std::string largest =
      frames > sim.total() ? "most of it the frames, " + bytesText(frames) : sim.largest();
  Status ok = checkMemory(kRenderProcessBytes + sim.total() + frames, limit, largest);
  if (!ok) return badInput(o.scene + ": " + ok.error().message);
  return {};
}

// --sheet CxR's C and R, and what else a sheet allows.
Status parseSheet(const RenderOptions& o, int& c, int& r) {
  char x = 0, rest = 0;
  if (std::sscanf(o.sheet.c_str(), "%d%c%d%c", &c, &x, &r, &rest) != 3 || x != 'x' || c < 1 ||
      r < 1 || c * r > 100)
    return badInput("--sheet '" + o.sheet + "' must be CxR, e.g. 4x3 (at most 100 tiles)");
  if (fs::path(o.video.output).extension() != ".png" || !o.frames.empty() ||
      !o.frameRange.empty() || o.at >= 0)
    return badInput(
        "--sheet writes one image: give -o FILE.png, without --frames, --frame-range "
        "or --at");
  return {};
}

// The sheet's tiles (c x r, below `band` rows) and its c frames evenly spaced from the clip's
// first to its last: a --compare sheet has a row of them for each choice.
Status layOutSheet(const RenderOptions& o, std::int64_t frameCount, int c, int r, int band,
                   RenderPlan& p) {
  p.columns = c, p.rows = r;
  p.layout = layoutTiles(p.view.width, p.view.height, c, r, band);
  p.view.width = p.layout.tileWidth, p.view.height = p.layout.tileHeight;
  if (p.view.width < 16 || p.view.height < 16)
    return badInput("--sheet " + o.sheet + ": tiles of " + std::to_string(p.view.width) + "x" +
                    std::to_string(p.view.height) + " px; give fewer tiles or a larger frame");
  const int n = p.compared.empty() ? c * r : c;
  for (int i = 0; i < n; ++i)
    p.sheetFrames.push_back(n == 1 ? 0
                                   : std::llround(double(i) * double(frameCount - 1) / (n - 1)));
  p.first = 0, p.last = p.sheetFrames.back() + 1;
  return {};
}

// --sheet CxR: C x R tiles with gutters that partition the scene's frame (pipeline/tile_layout.h),
// frames evenly spaced from the clip's first to its last (--compare's sheet: chooseCompare).
Status chooseSheet(const RenderOptions& o, std::int64_t frameCount, RenderPlan& p) {
  if (o.sheet.empty() || !o.compare.empty()) return {};
  int c = 0, r = 0;
  if (Status ok = parseSheet(o, c, r); !ok) return ok;
  return layOutSheet(o, frameCount, c, r, o.title.empty() ? 0 : titleBand(p.view.height), p);
}

// -o FILE.png: one frame, the one at --at seconds into the clip (its last without --at).
Status chooseStill(const RenderOptions& o, std::int64_t frameCount, RenderPlan& p) {
  if (!isStill(o)) {
    if (o.at >= 0) return badInput("--at picks the frame of a still: give -o FILE.png with it");
    return {};
  }
  if (!o.frameRange.empty() || !o.frames.empty())
    return badInput("-o " + o.video.output +
                    " writes one still; --frame-range and --frames are for clips, give one");
  const std::optional<std::int64_t> k =
      o.at >= 0 ? scene::frameInClip(o.at, p.simFps, frameCount) : frameCount - 1;
  if (!k) {
    std::ostringstream why;
    why << "--at " << o.at << " s is past the clip's last frame, at "
        << double(frameCount - 1) / p.simFps << " s; give an earlier --at or a longer --duration";
    return badInput(why.str());
  }
  p.first = *k, p.last = *k + 1;
  return {};
}

// --compare "euler,verlet,rk4" or "dt=0.01,0.04": the scene's model under each choice, 2 to 4,
// tiled 2x1, 3x1 or 2x2 in the frame with separators, below a band for --title
// (pipeline/tile_layout.h); with --sheet CxN, a row of C frames for each of the N choices; with
// -o FILE.png, the tiles of one frame.
Status chooseCompare(const RenderOptions& o, std::int64_t frameCount, RenderPlan& p) {
  if (o.compare.empty()) return {};
  if (!o.loadState.empty() || !o.method.empty() || o.dt > 0)
    return badInput(
        "--compare sets each tile's method or dt and runs it from the start: not with "
        "--load-state, --method or --dt");
  const bool dts = o.compare.rfind("dt=", 0) == 0;
  std::stringstream list(dts ? o.compare.substr(3) : o.compare);
  std::string item;
  while (std::getline(list, item, ',')) {
    sim::Model m = p.scene.model;
    if (dts) {
      char* end = nullptr;
      const double dt = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != 0 || !(dt > 0) || !std::isfinite(dt))
        return badInput("--compare: '" + item + "' is not a time step; write dt=0.01,0.04 (s)");
      if (m.autoMethod)
        return badInput(
            "--compare dt=... with method = \"auto\" in the scene: the tool's dt "
            "would replace them; give the scene a method");
      m.dt = dt;
      if (Status ok = sim::checkStepCount("duration", p.duration + m.prewarm, dt); !ok) return ok;
      p.comparedLabels.push_back("dt = " + item + " s");
    } else {
      if (Status ok = scene::overrideMethod(item, m, "--compare method"); !ok) return ok;
      p.comparedLabels.push_back(item);
    }
    p.compared.push_back(std::move(m));
  }
  const int n = int(p.compared.size());
  if (n < 2 || n > 4)
    return badInput("--compare takes 2 to 4 choices, e.g. euler,rk4 or dt=0.01,0.04; got " +
                    std::to_string(n));
  const int band = o.title.empty() ? 0 : titleBand(p.view.height);
  if (!o.sheet.empty()) {  // a row of frames for each choice
    int c = 0, r = 0;
    if (Status ok = parseSheet(o, c, r); !ok) return ok;
    if (r != n)
      return badInput("--sheet " + o.sheet + " with --compare of " + std::to_string(n) +
                      " choices: a sheet has a row for each; give --sheet " + std::to_string(c) +
                      "x" + std::to_string(n));
    return layOutSheet(o, frameCount, c, r, band, p);
  }
  p.columns = n == 4 ? 2 : n, p.rows = n == 4 ? 2 : 1;
  p.layout = layoutTiles(p.view.width, p.view.height, p.columns, p.rows, band);
  p.view.width = p.layout.tileWidth, p.view.height = p.layout.tileHeight;
  if (p.view.width < 16 || p.view.height < 16)
    return badInput("--compare: tiles of " + std::to_string(p.view.width) + "x" +
                    std::to_string(p.view.height) + " px; give a larger --width and --height");
  return {};
}

// The fit of a scene without a camera (scene::clipCamera), to the box the bake recorded.
void fitToBake(RenderPlan& p) {
  if (!p.bake->cameraFitted || p.view.cameraGiven) return;
  p.view.camera =
      scene::clipCamera(p.scene.model, p.bake->bounds, float(p.view.width) / float(p.view.height));
}

// The scene's own camera is kept unless the render draws other motion than the run it was made
// for (--method, --dt, --compare) or puts a title over it.
bool reframesOwnCamera(const RenderOptions& o, const RenderPlan& p) {
  return p.view.cameraGiven && !p.bake && (p.own || !p.compared.empty() || !o.title.empty());
}

// The text at the top and bottom of what the motion is drawn in: a frame's overlays and title,
// or a tile's overlays (a --compare tile's label where the scene has none; the title is in a band
// above the tiles).
std::vector<render::Overlay> edgeText(const RenderOptions& o, const RenderPlan& p) {
  std::vector<render::Overlay> text = p.view.overlays;
  if (p.layout.columns == 0 && !o.title.empty()) {  // tiles have it in a band above them
    text.push_back(titleOverlay());
    text.back().text = o.title;
  }
  if (!p.compared.empty() && text.empty()) text.push_back(tileLabelOverlay());
  return text;
}

// The rows of the view (a tile's, with --compare) the motion keeps to, clear of that text.
Result<render::RowSpan> motionRows(const RenderOptions& o, const RenderPlan& p) {
  const int w = p.view.width, h = p.view.height;
  const std::vector<render::Overlay> text = edgeText(o, p);
  if (text.empty()) return render::RowSpan{0, float(h)};
  auto font = fontForText(p.scene, p.view, true);
  if (!font) return font.error();
  const float s = float(h) / 720.0f;
  const render::TextScale scale =
      p.layout.columns == 0 ? render::TextScale{s, {s, s}} : tileTextScale(p.layout);
  return freeRows(text, w, h, scale, **font);
}

// A scene without a camera: fitted to the box of every run drawn, then zoomed out as far as the
// text at the edges needs; the frames whose box still leaves the view are warned of by number.
void fitToRuns(const RenderOptions& o, RenderPlan& p, const std::vector<RunBoxes>& runs,
               const sim::Box& all, const render::RowSpan& rows) {
  const int w = p.view.width, h = p.view.height;
  render::Camera c = scene::clipCamera(p.scene.model, all, float(w) / float(h));
  if (const float f = zoomToHold(c, w, h, rows, runs); f > 1 && f < 16) c = render::zoomedOut(c, f);
  p.view.camera = c;
  std::string out;
  std::int64_t count = 0;
  for (const RunBoxes& run : runs)
    for (std::size_t f = 0; f < run.frames->size(); ++f) {
      const sim::Box& box = (*run.frames)[f];
      const double t = run.start + double(f) / run.fps;
      if (box.empty() || render::boxInView(c, w, h, t, box.lo, box.hi)) continue;
      if (++count <= 10) out += (out.empty() ? "" : ", ") + std::to_string(f);
    }
  if (count > 0 && !o.quiet)
    std::fprintf(stderr,
                 "flurry render: warning: drawn points leave the fitted view in %" PRId64
                 " frames (%s%s); give [render.camera] to frame them\n",
                 count, out.c_str(), count > 10 ? ", ..." : "");
}

// The scene's own camera, zoomed out by as much more than its own run needs as the rendered runs
// need to stay in `rows`: a snowfall born above the picture needs as much under any method and
// keeps its camera; explicit Euler's outward spiral gets room. At most kMostZoomOut.
void widenOwnCamera(const RenderOptions& o, RenderPlan& p, const std::vector<RunBoxes>& runs,
                    const std::vector<RunBoxes>& own, const render::RowSpan& rows) {
  const int w = p.view.width, h = p.view.height;
  const float needed = zoomToHold(p.view.camera, w, h, rows, runs);
  const float ownNeed = zoomToHold(p.view.camera, w, h, render::RowSpan{0, float(h)}, own);
  const float f = std::min(kMostZoomOut, needed / std::max(1.0f, ownNeed));
  if (f <= 1.001f) return;
  p.view.camera = render::zoomedOut(p.view.camera, f);
  p.zoom = f;
  if (!o.quiet)
    std::fprintf(stderr,
                 "flurry render: the scene's camera zoomed out %.2fx to hold the motion drawn "
                 "clear of the text\n",
                 f);
}

// --compare: each tile's pass, its plots' series, its boxes when the camera needs them, and its
// frames when they fit its share of the budget.
Status prepareTiles(const RenderPlan& p, bool boxes,
                    std::vector<std::shared_ptr<PreparedClip>>& out, const sim::StopToken& stop) {
  const std::size_t n = p.compared.size();
  for (const sim::Model& m : p.compared) {
    ClipRequest r;
    r.start = p.start, r.fps = p.simFps, r.frames = render::clipFrameCount(p.duration, p.simFps);
    r.boxes = boxes, r.plots = p.view.plots;
    r.keep = framesToKeep(m, p.first, p.last, p.keptFramesBytes / double(n));
    r.energies = overlaysNeedEnergies(p.view);
    auto clip = std::make_shared<PreparedClip>(prepareClip(m, r, stop));
    if (!clip->end && clip->end.error().kind == ErrorKind::Interrupted) return clip->end;
    out.push_back(std::move(clip));
  }
  return {};
}

// The largest drawn point's radius (m): the look's sizes are diameters.
double pointRadius(const RenderPlan& p) {
  const sim::Look& look = p.scene.model.look;
  return look.showParticles ? 0.5 * std::max(look.pointSize, look.pinnedSize) : 0;
}

// The runs' boxes (the prewarm to the clip's end) and the camera made from them.
Status frameRuns(const RenderOptions& o, RenderPlan& p,
                 const std::vector<const PreparedClip*>& runs, const sim::StopToken& stop) {
  auto rows = motionRows(o, p);
  if (!rows) return rows.error();
  std::vector<RunBoxes> boxes;
  sim::Box all;
  for (const PreparedClip* run : runs) {
    boxes.push_back({&run->bounds.frame, p.scene.model.prewarm, p.simFps, pointRadius(p)});
    all.add(run->bounds.all);
  }
  if (!p.view.cameraGiven) return fitToRuns(o, p, boxes, all, *rows), Status{};
  if (!p.own && p.compared.empty()) return widenOwnCamera(o, p, boxes, boxes, *rows), Status{};
  ClipRequest r;  // the scene's own run, for its camera's room
  r.start = p.scene.model.prewarm, r.fps = p.simFps, r.boxes = true;
  r.frames = render::clipFrameCount(p.duration, p.simFps);
  const PreparedClip own = prepareClip(p.own ? *p.own : p.scene.model, r, stop);
  if (!own.end && own.end.error().kind == ErrorKind::Interrupted) return own.end;
  widenOwnCamera(o, p, boxes, {{&own.bounds.frame, r.start, r.fps, pointRadius(p)}}, *rows);
  return {};
}

// --compare's passes and camera.
Status prepareCompare(const RenderOptions& o, RenderPlan& p, const sim::StopToken& stop) {
  const bool boxes = !p.view.cameraGiven || reframesOwnCamera(o, p);
  std::vector<std::shared_ptr<PreparedClip>> tiles;
  if (Status ok = prepareTiles(p, boxes, tiles, stop); !ok) return ok;
  if (boxes) {
    std::vector<const PreparedClip*> runs;
    for (const auto& t : tiles)  // a run that blows up is not framed: its last frames are far
      if (t->end) runs.push_back(t.get());  // off any scale, and its tile holds a dimmed frame
    if (Status ok = frameRuns(o, p, runs, stop); !ok) return ok;
  }
  for (auto& t : tiles) {
    p.tileSeries.push_back(std::move(t->series));
    p.tilePrepared.push_back(t->frames.empty() ? nullptr : std::move(t));
  }
  return {};
}

// --transparent is refused before anything is simulated where its alpha would be lost: a video
// whose codec has none, or a sheet or --compare (tiles on an opaque frame with gutters).
Status checkTransparent(const RenderOptions& o) {
  if (!o.video.transparent) return {};
  if (!o.sheet.empty() || !o.compare.empty())
    return badInput("--transparent is for a clip, a still or --frames, not --sheet or --compare");
  if (isStill(o)) return {};
  const std::string problem = media::alphaProblem(o.video.output, o.video.codec);
  return problem.empty() ? Status{} : badInput(problem);
}

}  // namespace

Result<RenderPlan> planRender(const RenderOptions& o) {
  if (Status ok = checkFromOptions(o); !ok) return ok.error();
  if (Status ok = checkTransparent(o); !ok) return ok.error();
  scene::LoadOptions loadOptions;
  if (o.seed >= 0) loadOptions.seed = std::uint64_t(o.seed);
  std::optional<bake::BakeManifest> bake;
  if (!o.from.empty()) {  // read first: the bake's seed is the loader's
    auto read = bake::readManifest(o.from);
    if (!read) return read.error();
    loadOptions.seed = read->seed;
    bake = std::move(*read);
  }
  scene::LoadResult loaded = scene::loadSceneFile(o.scene, loadOptions);
  if (!loaded) return loaded.error();
  RenderPlan p;
  p.scene = std::move(*loaded);
  p.bake = std::move(bake);
  applyOverrides(o, p);
  if (Status ok = overrideIntegrator(o, p); !ok) return ok.error();
  if (Status ok = applyBake(o, p); !ok) return ok.error();
  if (Status ok = resumeFromCheckpoint(o, p); !ok) return ok.error();
  // --duration, --fps and --prewarm may ask for more than one run takes; the scene's own values
  // were checked when it loaded.
  if (Status ok =
          scene::checkClipLength(p.duration, p.simFps, p.scene.model.prewarm, p.scene.model.dt);
      !ok) {
    if (o.dt > 0 && !o.source.context.empty())  // a case's dt: the suite's key is at fault
      return badInput(o.source.context + "'dt' " + ok.error().message, o.source.dtAt);
    return ok.error();
  }
  const std::int64_t frameCount = render::clipFrameCount(p.duration, p.simFps);
  if (!parseRange(o.frameRange, frameCount, p.first, p.last))
    return badInput("--frame-range '" + o.frameRange + "' must be A:B with 0 <= A < B <= " +
                    std::to_string(frameCount) + " (the clip's frame count)");
  if (Status ok = chooseStill(o, frameCount, p); !ok) return ok.error();
  if (Status ok = chooseSheet(o, frameCount, p); !ok) return ok.error();
  if (Status ok = chooseCompare(o, frameCount, p); !ok) return ok.error();
  if (Status ok = resumeFromBake(o, p); !ok) return ok.error();
  if (Status ok = checkRenderMemory(o, p); !ok) return ok.error();
  return p;
}

Status prepareRender(const RenderOptions& o, RenderPlan& p, const sim::StopToken& stop,
                     const PrepareProgress& progress) {
  const sim::Model& m = p.scene.model;
  const std::int64_t frames = render::clipFrameCount(p.duration, p.simFps);
  if (p.bake) fitToBake(p);
  if (!p.compared.empty()) return prepareCompare(o, p, stop);
  const bool boxes = (!p.bake && !p.view.cameraGiven) || reframesOwnCamera(o, p);
  const bool plots = !p.view.plots.empty();
  if (!boxes && !plots && p.keep.empty()) return {};
  ClipRequest r;
  r.start = boxes ? m.prewarm : p.start, r.fps = p.simFps, r.frames = frames, r.boxes = boxes;
  // One pass serves both unless a checkpoint moved the clip's start off the prewarm.
  const bool together = !boxes || !plots || r.start == p.start;
  if (plots && together) r.plots = p.view.plots;
  // Kept only for a clip simulated from t = 0 as the feed would (not a checkpoint's or a bake's).
  if (together && !p.resumed) {
    r.keep = p.keep.empty() ? framesToKeep(m, p.first, p.last, p.keptFramesBytes) : p.keep;
    r.energies = overlaysNeedEnergies(p.view);
    if (r.keep.empty()) r.resumeAt = p.first;  // too many to keep: the feed starts there
  }
  const std::int64_t n = std::max(r.frames, r.keep.empty() ? 0 : r.keep.back() + 1);
  auto tick = [&](std::int64_t k, double t) {
    if (progress) progress(k, n, k == 0 ? t : -1);
  };
  auto clip = std::make_shared<PreparedClip>(prepareClip(m, r, stop, tick));
  if (!clip->end && clip->end.error().kind == ErrorKind::Interrupted) return clip->end;
  if (boxes && !clip->bounds.stopped)
    if (Status ok = frameRuns(o, p, {clip.get()}, stop); !ok) return ok;
  p.series = std::move(clip->series);
  if (plots && !together) {  // the series from the checkpoint's start, a pass of their own
    auto series = recordSeries(m, p.view.plots, p.start, p.simFps, frames, stop);
    if (!series) return series.error();
    p.series = std::move(*series);
  }
  if (!clip->resume.empty()) {  // the feed resumes from the pass's state at its first frame
    p.resumed = sim::Simulation::create(m);
    if (auto loaded = sim::loadCheckpoint(clip->resume, *p.resumed); !loaded)
      return loaded.error();  // not reached: the pass's own checkpoint of this model
  }
  if (!r.keep.empty()) p.prepared = std::move(clip);
  return {};
}

Status settleRender(const RenderOptions& o, RenderPlan& p, const std::string& methodCache,
                    const sim::StopToken& stop, const PrepareProgress& progress) {
  if (Status chosen =
          study::resolveAutoMethod(p.scene.model, p.scene.at("method"), methodCache, o.quiet, stop);
      !chosen)
    return chosen;
  return prepareRender(o, p, stop, progress);
}

bake::ChunkRecord chunkIdentity(const RenderOptions& o, const RenderPlan& p) {
  bake::ChunkRecord r;
  r.scene = o.scene;
  r.sceneHash = sim::checkpointSceneHash(p.scene.model);
  r.seed = p.scene.model.seed;
  r.first = p.first, r.last = p.last;
  r.width = p.view.width, r.height = p.view.height;
  const sim::Model& m = p.scene.model;
  r.method = m.autoMethod ? "auto" : std::string(sim::methodName(m.method));
  r.dt = m.autoMethod ? 0 : m.dt;  // the tool's choice comes later; the scene's bytes decide it
  r.fps = p.simFps, r.start = p.start, r.duration = p.duration;
  return r;
}

bool draftHalves(const RenderOptions& o) {
  return o.video.draft() && o.width <= 0 && o.height <= 0;
}

bool encoderHalvesDraft(const RenderOptions& o) {
  return draftHalves(o) && !o.video.output.empty() && o.frames.empty() && !o.video.transparent &&
         fs::path(o.video.output).extension() != ".png";
}

bool isStill(const RenderOptions& o) {
  return fs::path(o.video.output).extension() == ".png" && o.sheet.empty();
}

Error sizeError(Error error, const RenderOptions& o, const scene::Scene& scene) {
  if (error.kind != ErrorKind::BadInput) return error;
  if (o.width > 0 || o.height > 0 || o.video.draft()) {
    error.message += "; choose a smaller --width/--height";
    return error;
  }
  error.message += "; choose a smaller width and height";
  error.where = scene.at(scene.keys.count("render.width") ? "render.width" : "render.height");
  return error;
}

}  // namespace flurry::pipeline
