// The clip-preparation pass (pipeline/clip_preparation.h) against the plain feed: the frames it
// keeps and replays, and the state it saves for the feed to resume from when they do not fit,
// are the frames a feed simulating from t = 0 hands out, bit for bit (draw lists and state
// hashes); and the camera it fits holds every frame's drawn box.
#include "pipeline/clip_preparation.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "pipeline/render_plan.h"
#include "pipeline/simulation_feed.h"
#include "render/camera.h"
#include "scene/scene_loader.h"
#include "sim/clip_bounds.h"
#include "sim/simulation.h"
#include "support/temp_dir.h"
#include "support/tiny_scenes.h"

namespace flurry::pipeline {
namespace {

namespace fs = std::filesystem;

// Each frame's index, time, state hash and the bytes of its draw list's points and lines.
struct Seen {
  std::int64_t index;
  double time;
  std::uint64_t hash;
  std::vector<unsigned char> bytes;
  bool operator==(const Seen&) const = default;
};

std::vector<Seen> drain(SimulationFeed& feed) {
  std::vector<Seen> out;
  SimulationFeed::Frame f;
  while (feed.next(f)) {
    Seen s{f.index, f.time, 0, {}};
    const auto* points = reinterpret_cast<const unsigned char*>(f.list->points.data());
    s.bytes.assign(points, points + f.list->points.size() * sizeof(sim::PointVertex));
    const auto* lines = reinterpret_cast<const unsigned char*>(f.list->lines.data());
    s.bytes.insert(s.bytes.end(), lines, lines + f.list->lines.size() * sizeof(sim::LineVertex));
    out.push_back(std::move(s));
    feed.release();
  }
  EXPECT_TRUE(bool(feed.end()));
  const std::vector<std::uint64_t> hashes = feed.stateHashes();
  EXPECT_EQ(hashes.size(), out.size());
  for (std::size_t k = 0; k < out.size() && k < hashes.size(); ++k) out[k].hash = hashes[k];
  return out;
}

class ClipPreparation : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    std::ofstream(dir_ / "fountain.toml") << test::kFramedFountain;
    o_.scene = (dir_ / "fountain.toml").string();
    o_.quiet = true;
    o_.frameRange = "3:10";  // frames before the first are simulated, not handed out
  }
  RenderPlan plan(double keptFramesBytes) {
    Result<RenderPlan> p = planRender(o_);
    EXPECT_TRUE(p) << p.error().message;
    p->keptFramesBytes = keptFramesBytes;
    EXPECT_TRUE(bool(prepareRender(o_, *p, {})));
    return std::move(*p);
  }
  RenderOptions o_;
};

TEST_F(ClipPreparation, KeptResumedAndPlainFeedsHandOutTheSameFrames) {
  RenderPlan kept = plan(kKeptFramesBytes);
  ASSERT_TRUE(kept.prepared) << "the fountain's 7 frames fit";
  EXPECT_FALSE(kept.resumed);
  SimulationFeed replay(kept.prepared);

  RenderPlan resumed = plan(0);  // nothing may be kept: the feed resumes at frame 3
  EXPECT_FALSE(resumed.prepared);
  ASSERT_TRUE(resumed.resumed);
  EXPECT_EQ(resumed.resumed->stepCount(),
            sim::stepAtOrBefore(resumed.start + 3 / resumed.simFps, resumed.scene.model.dt));
  SimulationFeed fromResumed(resumed.scene.model, std::move(resumed.resumed), resumed.start,
                             resumed.simFps, resumed.first, resumed.last, false, true);

  RenderPlan plain = plan(0);
  SimulationFeed fromStart(plain.scene.model, nullptr, plain.start, plain.simFps, plain.first,
                           plain.last, false, true);

  const std::vector<Seen> a = drain(replay), b = drain(fromResumed), c = drain(fromStart);
  ASSERT_EQ(a.size(), 7u);
  EXPECT_EQ(a.front().index, 3);
  EXPECT_EQ(a, c);
  EXPECT_EQ(b, c);
  EXPECT_FALSE(c[0].bytes.empty());
}

// The camera fitted by the pass holds every frame's drawn box: the boxes of a plain simulation
// from t = 0 at the frame times (the loader leaves a camera-less scene's camera unset).
TEST_F(ClipPreparation, FitsTheCameraToEveryFramesBox) {
  o_.frameRange.clear();
  RenderPlan p = plan(kKeptFramesBytes);
  ASSERT_FALSE(p.view.cameraGiven);
  auto simulation = sim::Simulation::create(p.scene.model);
  sim::DrawList scratch;
  const std::int64_t frames = render::clipFrameCount(p.duration, p.simFps);
  for (std::int64_t f = 0; f < frames; ++f) {
    const double t = p.scene.model.prewarm + double(f) / p.simFps;
    ASSERT_TRUE(simulation->advanceTo(sim::stepAtOrBefore(t, p.scene.model.dt), {}));
    const sim::Box box = sim::drawnBox(*simulation, scratch);
    EXPECT_TRUE(render::boxInView(p.view.camera, p.view.width, p.view.height, t, box.lo, box.hi))
        << "frame " << f;
  }
}

}  // namespace
}  // namespace flurry::pipeline
