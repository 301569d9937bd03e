// The overlays' placeholders carry the simulation's values for the frame drawn.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cli/overlays.h"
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
  auto overlays = FrameOverlays::create(view, loaded->model, "pendulum_chain", "Chain");
  ASSERT_TRUE(overlays) << overlays.error().message;
  ASSERT_TRUE(*overlays);
  EXPECT_TRUE((*overlays)->needsEnergies());
  auto sim = sim::Simulation::create(loaded->model);
  while (sim->stepCount() < sim::stepAtOrBefore(1.0, loaded->model.dt)) sim->step();
  const SimulationFeed::Stats stats{sim->aliveCount(), sim->energy(), sim->kineticEnergy()};
  const SimulationFeed::Frame frame{nullptr, 30, sim->time(), &stats};
  const std::string expected =
      "1.00|30|rk4|" + printed("%g", loaded->model.dt) + "|11|" +
      printed("%.9e", sim->energy()) + "|" + printed("%.9e", sim->kineticEnergy()) + "|" +
      printed("%.9e", sim->energy() - sim->kineticEnergy()) + "|pendulum_chain|Chain";
  // The title is overlay 0 (--title), the scene's come after it.
  EXPECT_EQ((*overlays)->text(1, frame), expected);
  EXPECT_EQ((*overlays)->text(0, frame), "Chain");
  EXPECT_GT(sim->kineticEnergy(), 0.0);  // the chain is swinging at 1 s
}

}  // namespace
}  // namespace flurry::cli
