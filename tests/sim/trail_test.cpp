// [[trail]]s: the samples are the particle's positions at the sample steps, the alpha falls
// linearly with age to 0 at the trail's length, a whole path halves its samples as it fills and
// keeps its start, the chosen particles and only they draw one, and the samples are part of the
// state: hashed, checkpointed (a resumed run draws the trail of one whole run) and the same on 1
// and 2 threads.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <map>
#include <string>

#include "scene/scene_loader.h"
#include "sim/checkpoint.h"
#include "sim/draw.h"
#include "sim/memory.h"
#include "sim/trails.h"
#include "support.h"

namespace flurry::sim {
namespace {

// One particle thrown under gravity in 2D, its path drawn by one trail of `length` seconds.
Model thrown(double dt, double length) {
  Model m;
  m.dimension = 2;
  m.dt = dt;
  m.positions = {Vec3(0, 0, 0)};
  m.velocities = {Vec3(1, 3, 0)};
  m.masses = {1};
  m.forces = {Gravity{}};
  Trail t;
  t.particles = {0};
  t.length = length;
  m.trails = {t};
  return m;
}

std::array<float, 3> xyz(const Simulation& s, std::size_t i) {
  const Vec3 x = s.position(i);
  return {float(x[0]), float(x[1]), float(x[2])};
}
std::array<float, 3> xyz(const LineVertex& v) {
  return {v.x, v.y, v.z};
}

// Steps `sim` to `steps`, recording particle 0's position (as the trail stores it) at each step.
void stepRecording(Simulation& sim, std::int64_t steps,
                   std::map<std::int64_t, std::array<float, 3>>& at) {
  at[sim.stepCount()] = xyz(sim, 0);
  while (sim.stepCount() < steps) {
    sim.step();
    at[sim.stepCount()] = xyz(sim, 0);
  }
}

DrawList trailsOf(const Simulation& sim) {
  DrawList list;
  sim.appendTrails(list);
  return list;
}

// dt = 1/480 s: a sample every 4 steps (1/120 s). A 0.25 s trail keeps 31 samples, the oldest
// 121 steps old at step 1001, so its last segment is cut at 120 steps (0.25 s).
TEST(Trail, ItsVerticesAreThePositionsAtTheSampleSteps) {
  const double dt = 1.0 / 480, length = 0.25;
  auto sim = Simulation::create(thrown(dt, length));
  ASSERT_EQ(trailSampleSteps(dt), 4);
  std::map<std::int64_t, std::array<float, 3>> at;
  stepRecording(*sim, 1001, at);
  const DrawList list = trailsOf(*sim);
  ASSERT_EQ(list.lines.size(), 2u * 31);    // head to step 1000, then 30 segments between samples
  EXPECT_EQ(xyz(list.lines[0]), at[1001]);  // from the particle itself
  for (std::size_t k = 1; k < 31; ++k) {
    const std::int64_t newer = 1000 - 4 * std::int64_t(k - 1);
    EXPECT_EQ(xyz(list.lines[2 * k - 1]), at[newer]) << "segment " << k - 1 << "'s older end";
    EXPECT_EQ(xyz(list.lines[2 * k]), at[newer]) << "segment " << k << "'s newer end";
  }
  // The last segment (step 884 to 880) ends at age 0.25 s, step 881's time: a quarter of the way
  // from 880 to 884 along the chord. Float interpolation of ~1 m coordinates: a few ulp (1e-7).
  constexpr double kCutTolerance = 1e-6;  // m
  const LineVertex& cut = list.lines.back();
  for (int c = 0; c < 2; ++c)
    EXPECT_NEAR(xyz(cut)[c], at[884][c] + 0.75 * (at[880][c] - at[884][c]), kCutTolerance);
}

TEST(Trail, AlphaFallsLinearlyWithAgeToZeroAtItsLength) {
  const double dt = 1.0 / 480, length = 0.25;
  auto sim = Simulation::create(thrown(dt, length));
  for (int i = 0; i < 1001; ++i) sim->step();
  const DrawList list = trailsOf(*sim);
  ASSERT_EQ(list.lines.size(), 2u * 31);
  // Vertex ages: 0 at the particle, (1001 - step) dt at a sample, `length` at the cut end.
  EXPECT_EQ(list.lines[0].a, 255);
  for (std::size_t k = 1; k + 1 < list.lines.size(); k += 2) {
    const std::int64_t step = 1000 - 4 * std::int64_t(k / 2);
    const std::uint8_t expected = colorByte(1 - double(1001 - step) * dt / length);
    EXPECT_EQ(list.lines[k].a, expected) << "older end of segment " << k / 2;
    EXPECT_EQ(list.lines[k + 1].a, expected) << "newer end of segment " << k / 2 + 1;
  }
  EXPECT_EQ(list.lines.back().a, 0);
  for (const LineVertex& v : list.lines)  // the look's colour, white
    EXPECT_TRUE(v.r == 255 && v.g == 255 && v.b == 255);
}

// dt = 1/120 s: a sample every step. The whole path keeps steps 0, 2^h, 2 * 2^h, ... with the
// fewest halvings h that keep them within 4096: checked across the first two halvings.
TEST(Trail, AWholePathHalvesItsSamplesAsItFillsAndKeepsItsStart) {
  auto sim = Simulation::create(thrown(1.0 / 120, Trail::kWholePath));
  std::map<std::int64_t, std::array<float, 3>> at;
  for (const std::int64_t steps : {100, 4095, 4096, 4097, 5001, 8191, 8192, 9000}) {
    stepRecording(*sim, steps, at);
    std::int64_t spacing = 1;
    while (steps / spacing >= kWholePathSamples) spacing *= 2;
    const DrawList list = trailsOf(*sim);
    const std::int64_t newest = steps / spacing * spacing;
    const std::size_t samples = std::size_t(newest / spacing) + (newest < steps ? 1 : 0);
    ASSERT_EQ(list.lines.size(), 2 * samples) << steps << " steps";
    std::int64_t expected = newest < steps ? newest : newest - spacing;
    for (std::size_t k = 1; k < list.lines.size(); k += 2, expected -= spacing)
      ASSERT_EQ(xyz(list.lines[k]), at[expected]) << steps << " steps, vertex " << k;
    EXPECT_EQ(xyz(list.lines.back()), at[0]) << "the path's start, after " << steps << " steps";
    for (const LineVertex& v : list.lines) ASSERT_EQ(v.a, 255);
  }
}

// `every = 3` over 10 particles in a row: 0, 3, 6 and 9 draw a trail (their first segment starts
// at them), the others none.
TEST(Trail, EveryNthParticleAndOnlyItDrawsATrail) {
  auto loaded = scene::loadSceneString(R"(dimension = 2
dt = 0.01
[[grid]]
counts = [10, 1]
spacing = [1, 1]
velocity = [0, 2]
[[force]]
type = "gravity"
[[trail]]
every = 3
length = 0.5
)",
                                       "t.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  auto sim = test::runSteps(loaded->model, 30);
  const DrawList list = trailsOf(*sim);
  for (std::size_t i = 0; i < 10; ++i) {
    int starts = 0;
    for (std::size_t k = 0; k < list.lines.size(); k += 2)
      starts += xyz(list.lines[k]) == xyz(*sim, i);
    EXPECT_EQ(starts, i % 3 == 0 ? 1 : 0) << "particle " << i;
  }
  // A sample every step at dt = 0.01 s: 30 segments each back to step 0.
  EXPECT_EQ(list.lines.size(), 4u * 2 * 30);
}

// A 2 s trail at a sample a step (dt = 1/120 s) keeps 241 samples: 12 B each in the state, a
// segment (two 16 B vertices) each in every draw list, as flurry sim and render estimate.
TEST(Trail, TheMemoryEstimateCountsItsSamples) {
  const Model m = thrown(1.0 / 120, 2.0);
  EXPECT_EQ(estimateMemory(m, 0).trails, 241 * 12.0);
  Model without = m;
  without.trails.clear();
  EXPECT_EQ(estimateMemory(m, 3).drawLists - estimateMemory(without, 3).drawLists, 3 * 241 * 32.0);
}

TEST(Trail, TheStateHashCoversTheSamples) {
  Model onZero = thrown(0.01, 1.0), onOne = onZero, none = onZero;
  for (Model* m : {&onZero, &onOne, &none}) {
    m->positions.push_back(Vec3(1, 0, 0));
    m->velocities.push_back(Vec3(0, 1, 0));
    m->masses.push_back(1);
  }
  onOne.trails[0].particles = {1};
  none.trails.clear();
  const std::uint64_t zero = test::runSteps(onZero, 20)->stateHash();
  EXPECT_NE(zero, test::runSteps(onOne, 20)->stateHash());
  EXPECT_NE(zero, test::runSteps(none, 20)->stateHash());
}

// A fading trail and a whole path, saved before and resumed across the whole path's first
// halving (base sample 4096): the resumed run's trails are the whole run's, vertex for vertex.
TEST(Trail, ASavedAndResumedRunDrawsTheTrailsOfOneWholeRun) {
  Model m = thrown(1.0 / 120, 2.0);
  m.trails.push_back(m.trails[0]);
  m.trails[1].length = Trail::kWholePath;
  m.forces.push_back(QuadraticDrag{0.01});  // a per-particle force, which threads split
  for (const int threads : {1, 2}) {
    m.threads = threads;
    auto whole = test::runSteps(m, 4500);
    auto first = test::runSteps(m, 3001);
    const std::vector<unsigned char> bytes = encodeCheckpoint(*first);
    first.reset();
    auto resumed = Simulation::create(m);
    ASSERT_TRUE(loadCheckpoint(bytes, *resumed));
    while (resumed->stepCount() < 4500) resumed->step();
    EXPECT_EQ(resumed->stateHash(), whole->stateHash()) << threads << " threads";
    const DrawList a = trailsOf(*whole), b = trailsOf(*resumed);
    ASSERT_EQ(a.lines.size(), b.lines.size());
    EXPECT_EQ(0, std::memcmp(a.lines.data(), b.lines.data(), a.lines.size() * sizeof(LineVertex)))
        << threads << " threads";
  }
}

// 100 particles under per-particle forces (quadratic drag, turbulence, a wall), every 7th with a
// fading trail and two with whole paths: the committed hash, on 1 and on 2 threads.
TEST(Trail, DeterminismHashIsTheCommittedConstantOnOneAndTwoThreads) {
  Model m;
  m.dimension = 3;
  m.dt = 1.0 / 240;
  m.seed = 42;
  for (int i = 0; i < 100; ++i) {
    m.positions.emplace_back(0.1 * (i % 10), 1 + 0.1 * (i / 10), 0.05 * (i % 3));
    m.velocities.emplace_back(0.3 * (i % 4), 0.5, -0.2 * (i % 5));
    m.masses.push_back(0.01 * (1 + i % 7));
  }
  Turbulence turbulence;
  turbulence.coupling = 0.01;
  m.forces = {Gravity{}, QuadraticDrag{0.002}, turbulence,
              PenaltyWall{Vec3(0, 0.5, 0), Vec3(0, 1, 0), 200.0, 0.1}};
  Trail fading, whole;
  for (int i = 0; i < 100; i += 7) fading.particles.push_back(i);
  fading.length = 0.5;
  whole.particles = {3, 50};
  m.trails = {fading, whole};
  const std::uint64_t one = test::runSteps(m, 600)->stateHash();
  m.threads = 2;
  EXPECT_EQ(test::runSteps(m, 600)->stateHash(), one);
  EXPECT_EQ(one, 0x6cce26692dd56d51ULL) << std::hex << "got 0x" << one;
}

}  // namespace
}  // namespace flurry::sim
