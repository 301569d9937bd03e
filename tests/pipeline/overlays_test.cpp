// The overlays' placeholders carry the simulation's values for the frame drawn.
#include "pipeline/overlays.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "pipeline/clip_preparation.h"
#include "render/overlay_placeholders.h"
#include "scene/scene_loader.h"
#include "sim/simulation.h"

namespace flurry::cli {
namespace {

std::string printed(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

TEST(Overlays, PlaceholdersAreTheFramesValues) {
  auto loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/pendulum_chain.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  render::View view = loaded->view;
  render::Overlay o;
  o.text =
      "{t:.2f}|{frame}|{method}|{dt}|{particles}|{energy:.9e}|{kinetic:.9e}|{potential:.9e}|"
      "{scene}|{title}";
  view.overlays = {o};
  auto font = pipeline::loadRenderFont(view);
  ASSERT_TRUE(font) << font.error().message;
  auto overlays = pipeline::FrameOverlays::create(
      view, loaded->model, "pendulum_chain", "Chain",
      *pipeline::recordSeries(loaded->model, view.plots, 0, 30, 150), *font);
  ASSERT_TRUE(overlays) << overlays.error().message;
  ASSERT_TRUE(*overlays);
  EXPECT_TRUE((*overlays)->needsEnergies());
  auto sim = sim::Simulation::create(loaded->model);
  while (sim->stepCount() < sim::stepAtOrBefore(1.0, loaded->model.dt)) sim->step();
  const pipeline::SimulationFeed::Stats stats{sim->aliveCount(), sim->energy(),
                                              sim->kineticEnergy()};
  const pipeline::SimulationFeed::Frame frame{nullptr, 30, sim->time(), &stats};
  const std::string expected =
      "1.00|30|rk4|" + printed("%g", loaded->model.dt) + "|11|" + printed("%.9e", sim->energy()) +
      "|" + printed("%.9e", sim->kineticEnergy()) + "|" +
      printed("%.9e", sim->energy() - sim->kineticEnergy()) + "|pendulum_chain|Chain";
  // The title is overlay 0 (--title), the scene's come after it.
  EXPECT_EQ((*overlays)->text(1, frame), expected);
  EXPECT_EQ((*overlays)->text(0, frame), "Chain");
  EXPECT_GT(sim->kineticEnergy(), 0.0);  // the chain is swinging at 1 s
}

// Every placeholder in the table shows a value of its own: with every value the frame has
// distinct (and none 0), no two placeholders draw the same text, so none was left unmapped (an
// unmapped one drew 0) or mapped to another's value.
TEST(Overlays, EveryPlaceholderShowsAValueOfItsOwn) {
  auto loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/pendulum_chain.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  render::View view = loaded->view;
  view.overlays.clear();
  for (const render::OverlayPlaceholder& p : render::kOverlayPlaceholders) {
    render::Overlay o;
    o.text = "{" + std::string(p.name) + "}";
    view.overlays.push_back(o);
  }
  sim::Model model = loaded->model;
  model.dt = 0.0025;
  auto font = pipeline::loadRenderFont(view);
  ASSERT_TRUE(font) << font.error().message;
  auto overlays = pipeline::FrameOverlays::create(
      view, model, "chain", "Title", *pipeline::recordSeries(model, view.plots, 0, 30, 10), *font);
  ASSERT_TRUE(overlays) << overlays.error().message;
  ASSERT_TRUE(*overlays);
  const pipeline::SimulationFeed::Stats stats{11, 13.5, 4.25};  // potential: 9.25
  const pipeline::SimulationFeed::Frame frame{nullptr, 7, 1.75, &stats};
  std::set<std::string> shown;
  for (std::size_t k = 0; k < render::kOverlayPlaceholders.size(); ++k) {
    const std::string text = (*overlays)->text(k, frame);
    EXPECT_NE(text, "0") << render::kOverlayPlaceholders[k].name;
    EXPECT_TRUE(shown.insert(text).second) << render::kOverlayPlaceholders[k].name << ": " << text;
  }
  EXPECT_EQ(shown, (std::set<std::string>{"1.75", "7", "rk4", "0.0025", "11", "13.5", "4.25",
                                          "9.25", "chain", "Title"}));
}

// docs/scene-format.md's placeholder table is the code's: each row's name and words, in order.
TEST(Overlays, TheDocsListExactlyTheTablesPlaceholders) {
  std::ifstream in(std::string(FLURRY_SOURCE_DIR) + "/docs/scene-format.md");
  std::string line;
  while (std::getline(in, line) && line != "| placeholder | value |") {
  }
  ASSERT_TRUE(std::getline(in, line));  // |---|---|
  std::vector<std::string> rows;
  while (std::getline(in, line) && line.rfind("| `", 0) == 0) rows.push_back(line);
  ASSERT_EQ(rows.size(), render::kOverlayPlaceholders.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const render::OverlayPlaceholder& p = render::kOverlayPlaceholders[k];
    EXPECT_EQ(rows[k], "| `" + std::string(p.name) + "` | " + std::string(p.description) + " |");
  }
}

// A [[plot]]'s series is the simulation's value at each frame time, and its polyline maps those
// values into the chart's area: the first time to its left edge, the last to its right, the
// padded range (5% each side) to its height.
TEST(Overlays, APlotsPolylineIsTheSimulationsSeries) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/course/orbit.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  sim::Model model = loaded->model;
  model.method = sim::Method::Euler;  // energy grows: a series with a range
  render::View view = loaded->view;
  view.overlays.clear();
  render::Plot plot;
  plot.series = "energy";
  view.plots = {plot};
  const double fps = 10;
  auto font = pipeline::loadRenderFont(view);
  ASSERT_TRUE(font) << font.error().message;
  auto overlays = pipeline::FrameOverlays::create(
      view, model, "orbit", "", *pipeline::recordSeries(model, view.plots, 0, fps, 200), *font);
  ASSERT_TRUE(overlays) << overlays.error().message;
  ASSERT_TRUE(*overlays);
  const render::PlotSeries& s = (*overlays)->series(0);
  ASSERT_EQ(s.y.size(), 200u);
  auto sim = sim::Simulation::create(model);
  for (std::size_t f = 0; f < 200; ++f) {
    while (sim->stepCount() < sim::stepAtOrBefore(double(f) / fps, model.dt)) sim->step();
    ASSERT_EQ(s.y[f], sim->energy()) << f;
    ASSERT_EQ(s.t[f], double(f) / fps);
  }
  const render::PlotArea area{100, 50, 300, 200};
  const std::vector<Eigen::Vector2f> line = render::plotPolyline(s, area);
  ASSERT_EQ(line.size(), 200u);
  const auto [lo, hi] = std::minmax_element(s.y.begin(), s.y.end());
  const double pad = 0.05 * (*hi - *lo);
  EXPECT_FLOAT_EQ(line.front().x(), 100.0f);
  EXPECT_FLOAT_EQ(line.back().x(), 400.0f);
  for (std::size_t f = 0; f < 200; ++f)
    EXPECT_NEAR(line[f].y(), 50 + (*hi + pad - s.y[f]) / (*hi - *lo + 2 * pad) * 200, 1e-3) << f;
}

// series = "distance": the largest distance of a particle from itself in a reference run (the
// scene under reference_method at reference_dt), at each frame's state (the run's last step at or
// before it, and the reference at that step's time): 0 against a run of the same
// method and step, growing for Euler against RK4 at a tenth of the step (the default).
TEST(Overlays, ADistancePlotIsTheLargestDistanceFromTheReferenceRun) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/course/orbit.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  sim::Model model = loaded->model;
  model.method = sim::Method::Euler;
  render::View view = loaded->view;
  view.overlays.clear();
  render::Plot against, itself;
  against.series = itself.series = "distance";
  against.referenceMethod = "rk4";
  itself.referenceMethod = "euler";
  itself.referenceDt = model.dt;
  view.plots = {against, itself};
  const double fps = 10;
  auto font = pipeline::loadRenderFont(view);
  ASSERT_TRUE(font) << font.error().message;
  auto overlays = pipeline::FrameOverlays::create(
      view, model, "orbit", "", *pipeline::recordSeries(model, view.plots, 0, fps, 100), *font);
  ASSERT_TRUE(overlays && *overlays);
  const render::PlotSeries& s = (*overlays)->series(0);
  ASSERT_EQ(s.y.size(), 100u);
  sim::Model exact = model;
  exact.method = sim::Method::RK4;
  exact.dt = model.dt / 10;
  auto run = sim::Simulation::create(model), reference = sim::Simulation::create(exact);
  for (std::size_t f = 0; f < 100; ++f) {
    const double t = double(f) / fps;
    while (run->stepCount() < sim::stepAtOrBefore(t, model.dt)) run->step();
    // At the run's time: frames (1/10 s) fall between its steps (1/10 s, not aligned to them).
    while (reference->stepCount() < sim::stepAtOrBefore(run->time(), exact.dt)) reference->step();
    double d = 0;
    for (std::size_t i = 0; i < run->particleCount(); ++i)
      d = std::max(d, (run->position(i) - reference->position(i)).norm());
    ASSERT_EQ(s.y[f], d) << f;
    ASSERT_EQ((*overlays)->series(1).y[f], 0.0) << f;  // the run against itself
  }
  EXPECT_GT(s.y.back(), 10 * s.y[10]);  // Euler spirals out of the orbit
}

}  // namespace
}  // namespace flurry::cli

namespace flurry {
namespace {

// Plots that share an anchor are stacked; one the stack pushes off the frame is still drawn, and
// the render says which (issue 30): three default-sized plots at top_right fill more than 720
// rows, so the third is named, and two are not.
TEST(Overlays, APlotStackedOffTheFrameIsNamedInAWarning) {
  auto loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/course/orbit_charts.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  render::View view = loaded->view;
  view.width = 1280, view.height = 720;
  ASSERT_FALSE(view.plots.empty());
  render::Plot plot = view.plots.front();
  plot.anchor = render::Overlay::Anchor::TopRight;
  plot.atGiven = false;
  plot.size = render::Plot{}.size;  // the default box, 300 rows at 720
  auto font = pipeline::loadRenderFont(view);
  ASSERT_TRUE(font) << font.error().message;
  for (std::size_t count : {2u, 3u}) {
    view.plots.assign(count, plot);
    testing::internal::CaptureStderr();
    auto overlays = pipeline::FrameOverlays::create(view, loaded->model, "orbit", "", {}, *font);
    const std::string said = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(overlays) << overlays.error().message;
    if (count == 2) {
      EXPECT_EQ(said.find("warning"), std::string::npos) << said;
    } else {
      EXPECT_NE(said.find("[[plot]] 3 (series \"" + plot.series + "\")"), std::string::npos)
          << said;
      EXPECT_NE(said.find("leaves the 1280x720 frame"), std::string::npos) << said;
    }
  }
}

// A chart anchored at the top is moved below the text it would cover there: --title and a
// top_right HUD line over orbit_charts' top_right energy chart, at 1280x720 and at draft size.
// Before, the chart was drawn over both.
TEST(Overlays, APlotAtTheTopIsMovedBelowTheTitleAndTheTopText) {
  auto loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/course/orbit_charts.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  auto font = pipeline::loadRenderFont(loaded->view);
  ASSERT_TRUE(font) << font.error().message;
  render::Overlay hud;
  hud.text = "t = {t:.1f} s, E = {energy:.3f} J";
  hud.anchor = render::Overlay::Anchor::TopRight;
  hud.size = 40;
  const std::string title = "Explicit Euler against the closed form, a lesson";
  for (const int height : {720, 360}) {
    render::View view = loaded->view;
    view.width = height * 16 / 9, view.height = height;
    view.overlays.push_back(hud);
    auto overlays =
        pipeline::FrameOverlays::create(view, loaded->model, "orbit_charts", title, {}, *font);
    ASSERT_TRUE(overlays && *overlays);
    const media::Image image(view.width, view.height);
    const pipeline::SimulationFeed::Frame frame{.list = nullptr, .index = 0, .time = 0};
    const std::vector<render::TextBox> text = (*overlays)->boxes(image, frame);
    const std::vector<render::TextBox> plots = (*overlays)->plotBoxes(image);
    ASSERT_EQ(text.size(), view.overlays.size() + 1);  // the title first
    for (const render::TextBox& p : plots) {
      EXPECT_LE(p.y1, float(height)) << "inside the frame";
      for (const render::TextBox& t : text)
        EXPECT_FALSE(t.x0 < p.x1 && p.x0 < t.x1 && t.y0 < p.y1 && p.y0 < t.y1)
            << "plot [" << p.x0 << ", " << p.x1 << "] x [" << p.y0 << ", " << p.y1
            << "] under text [" << t.x0 << ", " << t.x1 << "] x [" << t.y0 << ", " << t.y1
            << "] at " << height << " rows";
    }
  }
}

}  // namespace
}  // namespace flurry
