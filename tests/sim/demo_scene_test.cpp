// The demo scenes do what their names claim, measured from the simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "scene/scene_loader.h"
#include "sim/simulation.h"

namespace flurry {
namespace {

// Issue 15's bar for a chain: every link within 2% of its rest length at every step (at
// k = 2000 N/m the links reached 2.15x and 0.44x their rest length: a rubber band).
constexpr double kChainStrain = 0.02;

TEST(PendulumChain, EveryLinkStaysWithinTwoPercentOfItsRestLengthAtEveryStep) {
  auto loaded =
      scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/pendulum_chain.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  const sim::Model& m = loaded->model;
  auto simulation = sim::Simulation::create(m);
  const std::int64_t steps = sim::stepsToReach(m.duration, m.dt);
  double worst = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    simulation->step();
    ASSERT_FALSE(simulation->findBlowUp()) << "step " << k;
    worst = std::max(worst, sim::maxSpringStrain(*simulation));
  }
  EXPECT_LE(worst, kChainStrain);
  EXPECT_GT(worst, 0.0);  // the links do carry the chain's weight
}

}  // namespace
}  // namespace flurry
