// ms per 1280x720 frame, readback included, for 1e4, 1e5 and 1e6 points and 2e4 line segments:
// flurry's path (simulation state -> draw list -> renderer -> RGBA image) next to a minimal GL
// program in the same run (one VBO upload, one glDrawArrays of the same vertices with the same
// shaders, blending and 4x MSAA, resolve, glReadPixels). Goal: flurry within 1.25x of it.
// Also ms per PNG written (libpng, level 1, SUB filter), and wall and CPU ms for a frame of
// scenes/snow.toml.
//
//   ./build/bench/render_frame        (LP_NUM_THREADS sets llvmpipe's threads)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>

#include "ratio_reporter.h"
#include "render/context.h"
#include "render/renderer.h"
#include "render/text.h"
#include "scene/scene_loader.h"
#include "sim/draw.h"
#include "sim/simulation.h"

namespace flurry::render::shaders {
extern const char* const points_vert;
extern const char* const points_frag;
extern const char* const lines_vert;
extern const char* const lines_frag;
}  // namespace flurry::render::shaders

namespace {

using namespace flurry;
constexpr int kWidth = 1280, kHeight = 720;

render::GlContext& context();

// A renderer on the benchmarks' context, or exit 1 saying why.
std::unique_ptr<render::Renderer> makeRenderer(render::GlContext& gl, int width, int height,
                                               bool msaa) {
  auto created = render::Renderer::create(gl, width, height, msaa);
  if (!created) {
    std::fprintf(stderr, "no renderer: %s\n", created.error().text().c_str());
    std::exit(1);
  }
  return std::move(*created);
}

render::GlContext& context() {
  static render::ContextResult c = render::createContext(render::Backend::Auto);
  if (!c) {
    std::fprintf(stderr, "no GL context: %s\n", c.error().text().c_str());
    std::exit(1);
  }
  return **c;
}

// A snow-like cloud of n points in front of the camera, or a cloth-like sheet of n springs
// (structural springs of a square grid, 8 m wide: short segments, as springs are).
sim::Model benchModel(std::size_t n, bool springs) {
  sim::Model m;
  m.dimension = 3;
  m.dt = 0.01;
  if (!springs) {
    for (std::size_t i = 0; i < n; ++i) {
      m.positions.emplace_back(std::sin(i * 12.9898) * 4, std::sin(i * 78.233) * 2.2,
                               std::sin(i * 3.7) * 2);
      m.velocities.emplace_back(0, 0, 0);
      m.masses.push_back(1);
    }
  } else {
    const int side = int(std::ceil(std::sqrt(n / 2.0))) + 1;
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        m.positions.emplace_back(8.0 * x / side - 4, 4.0 * y / side - 2, std::sin(0.3 * x) * 0.5);
        m.velocities.emplace_back(0, 0, 0);
        m.masses.push_back(1);
      }
    for (int y = 0; y < side && m.springs.size() < n; ++y)
      for (int x = 0; x < side && m.springs.size() < n; ++x) {
        const int i = y * side + x;
        if (x + 1 < side) m.springs.push_back({i, i + 1, 1, 0, 0.1});
        if (y + 1 < side && m.springs.size() < n) m.springs.push_back({i, i + side, 1, 0, 0.1});
      }
    m.look.showParticles = false;
  }
  m.look.pointSize = 0.03;
  m.look.pointColor = {1, 1, 1, 0.7};
  return m;
}

render::View benchView() {
  render::View v;
  v.width = kWidth;
  v.height = kHeight;
  v.camera.position = {0, 0, 8};
  v.camera.lookAt = {0, 0, 0};
  // A flat background, as the baseline's clear; a gradient costs one more full-screen pass.
  v.backgroundTop = v.backgroundBottom = {0.1f, 0.1f, 0.2f};
  return v;
}

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void Flurry(benchmark::State& state, bool springs) {
  auto sim = sim::Simulation::create(benchModel(std::size_t(state.range(0)), springs));
  std::unique_ptr<render::Renderer> renderer = makeRenderer(context(), kWidth, kHeight, true);
  const render::View view = benchView();
  sim::DrawList list;
  media::Image image;
  for (auto _ : state) {
    list.clear();
    sim::appendToDrawList(*sim, list);
    renderer->render(list, view, 0, image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
}

GLuint program(const render::GlFunctions& gl, const char* v, const char* g, const char* f) {
  GLuint p = gl.CreateProgram();
  for (auto [type, src] : {std::pair{GL_VERTEX_SHADER, v}, std::pair{GL_GEOMETRY_SHADER, g},
                           std::pair{GL_FRAGMENT_SHADER, f}}) {
    if (!src) continue;
    GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &src, nullptr);
    gl.CompileShader(s);
    gl.AttachShader(p, s);
  }
  gl.LinkProgram(p);
  return p;
}

// The minimal program: fixed vertices uploaded and drawn once per frame into a 4x MSAA target,
// resolved and read back. No scene, no draw-list building, no row flip.
void Baseline(benchmark::State& state, bool springs) {
  auto sim = sim::Simulation::create(benchModel(std::size_t(state.range(0)), springs));
  sim::DrawList list;
  sim::appendToDrawList(*sim, list);
  const render::GlFunctions& gl = context().gl();
  GLuint fbo[2], rb[2];
  gl.GenFramebuffers(2, fbo);
  gl.GenRenderbuffers(2, rb);
  for (int i = 0; i < 2; ++i) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo[i]);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb[i]);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, i == 0 ? 4 : 0, GL_RGBA8, kWidth, kHeight);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[i]);
  }
  GLuint prog =
      springs ? program(gl, render::shaders::lines_vert, nullptr, render::shaders::lines_frag)
              : program(gl, render::shaders::points_vert, nullptr, render::shaders::points_frag);
  const auto cam = render::cameraMatrices(benchView().camera, kWidth, kHeight, 0);
  GLuint vao, vbo;
  gl.GenVertexArrays(1, &vao);
  gl.GenBuffers(1, &vbo);
  gl.BindVertexArray(vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
  if (springs) {
    render::setLineAttributes(gl);
  } else {
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 20, reinterpret_cast<void*>(0));
    gl.VertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 20, reinterpret_cast<void*>(12));
    gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, 20, reinterpret_cast<void*>(16));
    for (GLuint a = 0; a < 3; ++a) gl.EnableVertexAttribArray(a);
  }
  gl.UseProgram(prog);
  gl.UniformMatrix4fv(gl.GetUniformLocation(prog, "uViewProjection"), 1, GL_FALSE,
                      cam.viewProjection.data());
  gl.Uniform1f(gl.GetUniformLocation(prog, "uPixelsPerUnit"), cam.pixelsPerUnit);
  gl.Uniform1f(gl.GetUniformLocation(prog, "uMaxPointSize"), 64);
  gl.Uniform2f(gl.GetUniformLocation(prog, "uViewport"), kWidth, kHeight);
  gl.Uniform1f(gl.GetUniformLocation(prog, "uLineWidth"), 1.5f);
  gl.Enable(GL_PROGRAM_POINT_SIZE);
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  gl.Viewport(0, 0, kWidth, kHeight);
  std::vector<std::uint8_t> pixels(std::size_t(kWidth) * kHeight * 4);
  const void* data = springs ? static_cast<const void*>(list.lines.data()) : list.points.data();
  const GLsizeiptr bytes =
      springs ? GLsizeiptr(list.lines.size() * 16) : GLsizeiptr(list.points.size() * 20);
  const GLsizei count = GLsizei(springs ? list.lines.size() : list.points.size());
  for (auto _ : state) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
    gl.ClearColor(0.1f, 0.1f, 0.2f, 1);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.BufferData(GL_ARRAY_BUFFER, bytes, data, GL_STREAM_DRAW);
    if (springs)
      gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, count / 2);
    else
      gl.DrawArrays(GL_POINTS, 0, count);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo[0]);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo[1]);
    gl.BlitFramebuffer(0, 0, kWidth, kHeight, 0, 0, kWidth, kHeight, GL_COLOR_BUFFER_BIT,
                       GL_NEAREST);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo[1]);
    gl.ReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    benchmark::DoNotOptimize(pixels.data());
  }
  gl.BindVertexArray(0);
  gl.DeleteVertexArrays(1, &vao);
  gl.DeleteBuffers(1, &vbo);
  gl.DeleteProgram(prog);
  gl.DeleteFramebuffers(2, fbo);
  gl.DeleteRenderbuffers(2, rb);
}

void FlurryPoints(benchmark::State& s) {
  Flurry(s, false);
}
void BaselinePoints(benchmark::State& s) {
  Baseline(s, false);
}
void FlurryLines(benchmark::State& s) {
  Flurry(s, true);
}
void BaselineLines(benchmark::State& s) {
  Baseline(s, true);
}

void WritePng(benchmark::State& state) {
  auto sim = sim::Simulation::create(benchModel(100000, false));
  std::unique_ptr<render::Renderer> renderer = makeRenderer(context(), kWidth, kHeight, true);
  sim::DrawList list;
  sim::appendToDrawList(*sim, list);
  media::Image image;
  renderer->render(list, benchView(), 0, image);  // a busy frame: gradient and 1e5 sprites
  const std::string path = (std::filesystem::temp_directory_path() / "flurry-bench.png").string();
  for (auto _ : state) benchmark::DoNotOptimize(media::writePng(image, path));
  std::filesystem::remove(path);
}

// scenes/snow.toml's draw list `intoClip` seconds into the clip (after the prewarm). False,
// with the benchmark skipped, if the scene does not load.
// The draw list of a scene of scenes/ `intoClip` seconds into its clip, and the time.
bool sceneList(benchmark::State& state, const char* name, double intoClip,
               std::optional<scene::Scene>& out, sim::DrawList& list, double& t) {
  scene::LoadResult loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/" + name);
  if (!loaded) {
    state.SkipWithError(loaded.error().text().c_str());
    return false;
  }
  out = std::move(*loaded);
  const sim::Model& model = out->model;
  t = model.prewarm + intoClip;
  auto sim = sim::Simulation::create(model);
  while (sim->stepCount() < sim::stepAtOrBefore(t, model.dt)) sim->step();
  sim::appendToDrawList(*sim, list);
  return true;
}

bool snowList(benchmark::State& state, double intoClip, std::optional<scene::Scene>& out,
              sim::DrawList& list, double& t) {
  return sceneList(state, "snow.toml", intoClip, out, list, t);
}

// Draws `list` at 1280x720 once (its settled layer included) and then as each further frame of
// its epoch would: wall ms and CPU ms (every thread, llvmpipe's included: what a busy pipeline
// pays) a frame, and the live points drawn.
// Frames of `list`; with `layer`, that settled layer instead of the one render() splits off.
void timeSnowFrames(benchmark::State& state, const sim::DrawList& list, const render::View& view,
                    double t, bool ordering, const render::SettledLayer* layer = nullptr) {
  std::unique_ptr<render::Renderer> renderer = makeRenderer(context(), kWidth, kHeight, view.msaa);
  renderer->setPointOrdering(ordering);
  media::Image image;
  auto draw = [&] {
    if (layer)
      renderer->render(list, *layer, view, t, image);
    else
      renderer->render(list, view, t, image);
  };
  draw();
  const double cpu0 = cpuSeconds();
  for (auto _ : state) {
    draw();
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["cpu_ms"] = 1e3 * (cpuSeconds() - cpu0) / double(state.iterations());
  state.counters["points"] = double(list.points.size());
}

// The first frame of scenes/snow.toml (the settled layer split off each frame, as in a render).
// Arg 0 turns the renderer's culling and tile ordering off (the points go to GL as given; GL
// clips those outside the view itself). Compare llvmpipe's threads with LP_NUM_THREADS=2.
void SnowFrame(benchmark::State& state) {
  std::optional<scene::Scene> loaded;
  sim::DrawList list;
  double t = 0;
  if (snowList(state, 0, loaded, list, t))
    timeSnowFrames(state, list, loaded->view, t, state.range(0) != 0);
}

// A frame of scenes/snow.toml 5.5 s into the clip, half way through an epoch, when ~27,000
// flakes on the ground fade through the whole epoch: Arg 1 draws them in the settled layer at
// both ends of the epoch and mixes the two (SettledLayer::endAlpha), Arg 0 draws them one by
// one each frame, as before the mix (at the mixed alpha), with the layer of the others.
void SnowFadingFrame(benchmark::State& state) {
  std::optional<scene::Scene> loaded;
  sim::DrawList list;
  double t = 0;
  if (!snowList(state, 5.5, loaded, list, t)) return;
  render::SettledLayer layer;
  render::splitSettled(list, loaded->view.settledLayer, layer);
  if (layer.endAlpha.empty()) {
    state.SkipWithError("no settled flake fades at this time");
    return;
  }
  if (state.range(0) != 0) return timeSnowFrames(state, list, loaded->view, t, true, &layer);
  // The fading ones leave the layer and are drawn live at the frame's alpha.
  render::SettledLayer kept;
  kept.key = layer.key;
  kept.inLayer = layer.inLayer;
  sim::DrawList oneByOne = list;
  std::size_t k = 0;
  for (std::size_t i = 0; i < list.points.size(); ++i) {
    if (!layer.inLayer[i]) continue;
    const sim::PointVertex& p = layer.points[k];
    const int end = layer.endAlpha[k++];
    if (end == p.a) {
      kept.points.push_back(p);
      continue;
    }
    kept.inLayer[i] = 0;
    oneByOne.points[i].a = std::uint8_t(std::lround(p.a + layer.mix * float(end - p.a)));
  }
  timeSnowFrames(state, oneByOne, loaded->view, t, true, &kept);
}

// A frame of scenes/fireworks.toml 4.2 s into the clip (frame 126, the docs' still: five bursts
// in the sky), at 1280x720 with its MSAA and additive blending: Arg 1 with the scene's bloom
// ([render.bloom]), Arg 0 without, Arg 2 the bloom alone (render::applyBloom on the frame drawn
// without it). main() prints the ratio of 1 to 0 (issue 30's bound: 1.15).
void FireworksFrame(benchmark::State& state) {
  std::optional<scene::Scene> loaded;
  sim::DrawList list;
  double t = 0;
  if (!sceneList(state, "fireworks.toml", 4.2, loaded, list, t)) return;
  render::View view = loaded->view;
  if (!view.bloom.on()) return state.SkipWithError("scenes/fireworks.toml has no bloom");
  const render::Bloom bloom = view.bloom;
  if (state.range(0) != 1) view.bloom.strength = 0;
  std::unique_ptr<render::Renderer> renderer = makeRenderer(context(), kWidth, kHeight, view.msaa);
  media::Image image, plain;
  renderer->render(list, view, t, plain);
  render::BloomBuffers buffers;
  const double cpu0 = cpuSeconds();
  for (auto _ : state) {
    if (state.range(0) == 2) {
      image = plain;
      render::applyBloom(bloom, image.rgba.data(), image.width, image.height, buffers);
    } else {
      renderer->render(list, view, t, image);
    }
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["cpu_ms"] = 1e3 * (cpuSeconds() - cpu0) / double(state.iterations());
  state.counters["points"] = double(list.points.size());
}

// What the frame under the particles costs, an empty draw list at 1280x720 with MSAA and
// scenes/cloth_drape.toml's camera: Arg 0 a flat clear, 1 the dithered background gradient,
// 2 the scenery pass (its ground with a grid and its lit ball, shaders/scenery.frag).
void Backdrop(benchmark::State& state) {
  scene::LoadResult loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/cloth_drape.toml");
  if (!loaded) return state.SkipWithError(loaded.error().text().c_str());
  render::View view = loaded->view;
  if (state.range(0) < 2) view.scenery = {};
  if (state.range(0) == 0) view.backgroundBottom = view.backgroundTop;
  std::unique_ptr<render::Renderer> renderer = makeRenderer(context(), kWidth, kHeight, true);
  const sim::DrawList empty;
  media::Image image;
  renderer->render(empty, view, 0, image);
  const double cpu0 = cpuSeconds();
  for (auto _ : state) {
    renderer->render(empty, view, 0, image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["cpu_ms"] = 1e3 * (cpuSeconds() - cpu0) / double(state.iterations());
}

// scenes/cloth.toml's frame 150 (t = 5 s) drawn four ways, the draw list built each time (the
// normals and shading are part of the cost): Arg 0 as the old scene drew it (1.2 cm points and
// every spring as a plain 1 px line), 1 springs shaded by the surface normal (1 px), 2 the
// same 0.4 px wide (1 px at 40% alpha), 3 the surface as shaded triangles (the scene's own).
void ClothFrame(benchmark::State& state) {
  scene::LoadResult loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/cloth.toml");
  if (!loaded) return state.SkipWithError(loaded.error().text().c_str());
  sim::Model model = loaded->model;
  render::View view = loaded->view;
  const int way = int(state.range(0));
  model.look.showSurface = way == 3;
  model.look.showSprings = way < 3;
  model.look.showParticles = way == 0;
  model.look.pointSize = 0.012;
  model.look.springColorBy =
      way == 0 ? sim::Look::SpringColoring::Plain : sim::Look::SpringColoring::Normal;
  model.look.springColor = model.look.surfaceColor;
  view.lineWidth = way == 2 ? 0.4f : 1.0f;
  const double t = 5.0;
  auto sim = sim::Simulation::create(model);
  while (sim->stepCount() < sim::stepAtOrBefore(t, model.dt)) sim->step();
  std::unique_ptr<render::Renderer> renderer = makeRenderer(context(), kWidth, kHeight, true);
  sim::DrawList list;
  media::Image image;
  const double cpu0 = cpuSeconds();
  for (auto _ : state) {
    list.clear();
    sim::appendToDrawList(*sim, list);
    renderer->render(list, view, t, image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["cpu_ms"] = 1e3 * (cpuSeconds() - cpu0) / double(state.iterations());
}

// What text on a frame costs: the first frame of scenes/snow.toml (as SnowFrame) with Arg 1 a
// two-line HUD drawn over it after the read-back (render/text.h), as `flurry render` does for
// [[overlay]] and --title; Arg 0 without; Arg 2 the text alone, drawn over the same image.
void SnowFrameWithText(benchmark::State& state) {
  std::optional<scene::Scene> loaded;
  sim::DrawList list;
  double t = 0;
  if (!snowList(state, 0, loaded, list, t)) return;
  auto font = render::Font::load(render::kDefaultFontPath, render::kDefaultFontHash);
  if (!font) return state.SkipWithError(font.error().message.c_str());
  render::Overlay title, hud;
  title.anchor = render::Overlay::Anchor::Top;
  title.size = 30;
  title.box = true;
  hud.anchor = render::Overlay::Anchor::BottomLeft;
  const render::View& view = loaded->view;
  std::unique_ptr<render::Renderer> renderer = makeRenderer(context(), kWidth, kHeight, view.msaa);
  media::Image image;
  renderer->render(list, view, t, image);
  for (auto _ : state) {
    if (state.range(0) != 2) renderer->render(list, view, t, image);
    if (state.range(0) != 0) {
      render::drawText(image, **font, "Snow: 1.5e5 flakes, verlet in float", title);
      render::drawText(image, **font, "verlet, Δt = 0.0333 s, t = 9.00 s\n152,331 particles", hud);
    }
    benchmark::DoNotOptimize(image.rgba.data());
  }
}

BENCHMARK(BaselinePoints)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.3);
BENCHMARK(FlurryPoints)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.3);
BENCHMARK(BaselineLines)->Arg(20000)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(FlurryLines)->Arg(20000)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(WritePng)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(SnowFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(SnowFadingFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(SnowFrameWithText)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(FireworksFrame)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(Backdrop)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);
BENCHMARK(ClothFrame)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->MinWarmUpTime(0.3);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  flurry::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nflurry / minimal GL baseline, ms per 1280x720 frame (goal <= 1.25):\n");
  for (const char* arg : {"Points/10000", "Points/100000", "Points/1000000", "Lines/20000"}) {
    auto* ours = reporter.find(std::string("Flurry") + arg);
    auto* base = reporter.find(std::string("Baseline") + arg);
    if (ours && base)
      std::printf("  %-16s %8.2f ms vs %8.2f ms: %.2f\n", arg, ours->realTimeNs / 1e6,
                  base->realTimeNs / 1e6, ours->realTimeNs / base->realTimeNs);
  }
  const auto* plain = reporter.find("FireworksFrame/0");
  const auto* bloom = reporter.find("FireworksFrame/1");
  // CPU too: on a loaded machine the wall time of a frame is mostly waiting, the same with and
  // without the bloom, which is CPU work on the drawing thread.
  if (plain && bloom)
    std::printf(
        "  fireworks frame, bloom on / off: wall %.2f / %.2f ms = %.3f, CPU %.2f / %.2f "
        "ms = %.3f (goal <= 1.15)\n",
        bloom->realTimeNs / 1e6, plain->realTimeNs / 1e6, bloom->realTimeNs / plain->realTimeNs,
        bloom->counters.at("cpu_ms"), plain->counters.at("cpu_ms"),
        bloom->counters.at("cpu_ms") / plain->counters.at("cpu_ms"));
  if (auto* png = reporter.find("WritePng"))
    std::printf("  PNG write (busy 1280x720 RGBA): %.1f ms\n", png->realTimeNs / 1e6);
  benchmark::Shutdown();
  return 0;
}
