// sim::validate: what every Model must hold before it is simulated, however it was built. Every
// scene the project ships passes; each broken invariant is named.
#include "sim/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "scene/scene_loader.h"

namespace flurry::sim {
namespace {

namespace fs = std::filesystem;

TEST(Validate, EverySceneTheProjectShipsHoldsTheInvariants) {
  int scenes = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(std::string(FLURRY_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    auto loaded = scene::loadSceneFile(entry.path().string());
    ASSERT_TRUE(loaded) << loaded.error().text();
    const Status valid = validate(loaded->model);
    EXPECT_TRUE(valid) << entry.path() << ": " << (valid ? "" : valid.error().message);
    ++scenes;
  }
  EXPECT_GE(scenes, 10);
}

Model twoParticlesOnASpring() {
  Model m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  m.velocities = {Vec3::Zero(), Vec3::Zero()};
  m.masses = {1, 1};
  m.springs = {Spring{0, 1, 10, 0, 1}};
  return m;
}

TEST(Validate, EachBrokenInvariantIsNamed) {
  ASSERT_TRUE(validate(twoParticlesOnASpring()));
  const std::pair<std::function<void(Model&)>, std::string> cases[] = {
      {[](Model& m) { m.dt = 0; }, "dt is not a finite number > 0"},
      {[](Model& m) { m.dt = NAN; }, "dt is not a finite number > 0"},
      {[](Model& m) { m.dimension = 4; }, "dimension 4, not 2 or 3"},
      {[](Model& m) { m.threads = 0; }, "threads 0"},
      {[](Model& m) { m.masses.pop_back(); }, "differ in count"},
      {[](Model& m) { m.masses[1] = 0; }, "particle 1 has"},
      {[](Model& m) { m.positions[0].x() = INFINITY; }, "particle 0 has a non-finite"},
      {[](Model& m) { m.springs[0].b = 2; }, "spring 0 does not join"},
      {[](Model& m) { m.springs[0].rest = -1; }, "spring 0 has a stiffness"},
      {[](Model& m) { m.pinned = {-1}; }, "pinned entry 0 is no particle"},
      {[](Model& m) {
         m.faces = {Face{0, 1, 5}};
       },
       "face 0 names"},
      {[](Model& m) {
         m.trails.resize(1);
         m.trails[0].particles = {7};
       },
       "trail 0 follows"},
      {[](Model& m) {
         m.emitters.resize(1);
         m.emitters[0].burstInto = 3;
       },
       "emitter 0 bursts into"},
      {[](Model& m) {
         m.emitters.resize(1);
         m.emitters[0].times = {1.0, 0.5};
       },
       "emitter 0's times do not ascend"},
  };
  for (const auto& [breakIt, says] : cases) {
    Model m = twoParticlesOnASpring();
    breakIt(m);
    const Status valid = validate(m);
    ASSERT_FALSE(valid) << says;
    EXPECT_NE(valid.error().message.find(says), std::string::npos) << valid.error().message;
  }
}

}  // namespace
}  // namespace flurry::sim
