// The demo scenes do what their names claim, measured from the simulation.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "render/camera.h"
#include "scene/scene_loader.h"
#include "sim/draw.h"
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

// The threads of a sheet: its structural springs, the shortest (rest within 1% of the shortest
// spring; shear and bend springs are longer). A sheet takes a ball's shape by shearing and
// folding, so only its threads have to keep their length.
constexpr double kStructuralRestShare = 1.01;
// Issue 30's bar for every cloth: threads within 5% of their rest length, stretched or
// compressed, at every step, an impact included (the old drape reached +24.9% at a step of its
// impact, +21.6% in its frames).
constexpr double kThreadStrain = 0.05;

std::vector<sim::Spring> threadsOf(const sim::Model& m) {
  double shortest = m.springs.front().rest;
  for (const sim::Spring& s : m.springs) shortest = std::min(shortest, s.rest);
  std::vector<sim::Spring> threads;
  for (const sim::Spring& s : m.springs)
    if (s.rest <= kStructuralRestShare * shortest) threads.push_back(s);
  return threads;
}

// The largest |(|x_a - x_b| - r) / r| over the threads, signed (negative: compressed).
double worstThreadStrain(const sim::Simulation& s, const std::vector<sim::Spring>& threads) {
  double worst = 0;
  for (const sim::Spring& t : threads) {
    const double e =
        ((s.position(std::size_t(t.a)) - s.position(std::size_t(t.b))).norm() - t.rest) / t.rest;
    if (std::abs(e) > std::abs(worst)) worst = e;
  }
  return worst;
}

// A sheet's clip, step by step: its threads' worst strain, and frame by frame (30 fps) how fast
// it moves and how low it reaches.
struct SheetRun {
  std::size_t threads = 0;
  double worstStrain = 0;         // signed, over every step
  double worstAt = 0;             // s
  std::vector<double> fastSpeed;  // per frame: the 90th percentile particle speed, m/s
  std::vector<double> lowest;     // per frame: the lowest particle's height, m
  double fps = 30;
};

SheetRun runSheet(const std::string& scene) {
  SheetRun run;
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/" + scene);
  EXPECT_TRUE(loaded) << loaded.error().text();
  if (!loaded) return run;
  const sim::Model& m = loaded->model;
  run.fps = loaded->view.fps;
  const std::vector<sim::Spring> threads = threadsOf(m);
  run.threads = threads.size();
  auto s = sim::Simulation::create(m);
  const std::int64_t frames = std::int64_t(m.duration * run.fps + 0.5);
  std::vector<double> speeds(s->particleCount());
  for (std::int64_t f = 0; f < frames; ++f) {
    const std::int64_t target = sim::stepAtOrBefore(double(f) / run.fps, m.dt);
    while (s->stepCount() < target) {
      s->step();
      if (const double e = worstThreadStrain(*s, threads);
          std::abs(e) > std::abs(run.worstStrain)) {
        run.worstStrain = e;
        run.worstAt = s->time();
      }
    }
    EXPECT_FALSE(s->findBlowUp()) << "frame " << f;
    double low = 1e300;
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      speeds[i] = s->velocity(i).norm();
      low = std::min(low, s->position(i).y());
    }
    const std::size_t p90 = speeds.size() * 9 / 10;
    std::nth_element(speeds.begin(), speeds.begin() + std::ptrdiff_t(p90), speeds.end());
    run.fastSpeed.push_back(speeds[p90]);
    run.lowest.push_back(low);
  }
  return run;
}

// The drape's clip, simulated once for the tests that measure it (30 iterations a step).
const SheetRun& drapeRun() {
  static const SheetRun run = runSheet("cloth_drape.toml");
  return run;
}

TEST(ClothDrape, ThreadsStayWithinFivePercentAtEveryStep) {
  const SheetRun& run = drapeRun();
  std::printf("[ cloth_drape: %zu threads, worst strain %+.2f%% at t = %.3f s ]\n", run.threads,
              100 * run.worstStrain, run.worstAt);
  EXPECT_EQ(run.threads, std::size_t(2 * 64 * 63));
  EXPECT_LE(std::abs(run.worstStrain), kThreadStrain) << "at t = " << run.worstAt << " s";
  EXPECT_NE(run.worstStrain, 0.0);  // the sheet does hang on its threads
}

// Issue 30's bars for the drape's motion: the old sheet never reached the floor (its lowest
// particle stopped 0.21 m above it) and lay nearly still from 1.2 s (a tenth of it faster than
// 0.1 m/s in 39 of 90 frames, 43%). Now its edges reach the floor by 1 s, and a tenth of the
// sheet moves at 0.1 m/s or more in 90% of the frames: 3.3 mm a frame, about 0.8 px a frame
// (23 px a second) at 1280x720 from the scene's camera 3.7 m away with a 45 degree field of
// view. The clip is 2 s because the sheet is still from 2.2 s; on a floor of friction 0.6 it
// kept sliding in under the ball to 3 s, its hem tucked under in sawtooth seams.
constexpr double kVisibleSpeed = 0.1;  // m/s, the 90th percentile particle speed
constexpr double kMovingShare = 0.9;   // of the frames
constexpr double kOnTheFloorBy = 1.0;  // s: half the clip
constexpr double kOnTheFloor = 0.01;   // m: a particle this low lies on the floor

TEST(ClothDrape, SettlesOntoTheFloorMovingThroughMostOfTheClip) {
  const SheetRun& run = drapeRun();
  ASSERT_FALSE(run.lowest.empty());
  std::size_t moving = 0, lastMoving = 0, floorFrame = run.lowest.size();
  for (std::size_t f = 0; f < run.lowest.size(); ++f) {
    if (run.fastSpeed[f] >= kVisibleSpeed) {
      ++moving;
      lastMoving = f;
    }
    if (run.lowest[f] <= kOnTheFloor) floorFrame = std::min(floorFrame, f);
  }
  std::printf(
      "[ cloth_drape: moving in %zu of %zu frames, the last %zu; on the floor from frame %zu ]\n",
      moving, run.lowest.size(), lastMoving, floorFrame);
  EXPECT_GE(double(moving), kMovingShare * double(run.lowest.size()));
  EXPECT_LE(double(floorFrame) / run.fps, kOnTheFloorBy);
}

// Issue 15's bar for the drape at rest: long after the clip, the sheet lies still and its threads
// still keep their length.
constexpr double kRestTime = 6.0;            // s: three clips
constexpr double kRestKineticEnergy = 1e-3;  // J: 4.1 kg at under 2.2 cm/s

TEST(ClothDrape, RestsOnTheBallAndTheFloorWithinFivePercentStrain) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/cloth_drape.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  const sim::Model& m = loaded->model;
  EXPECT_NEAR(m.dt, 1 / loaded->view.fps, 1e-12);  // a step a frame
  auto simulation = sim::Simulation::create(m);
  for (std::int64_t k = 0, n = sim::stepsToReach(kRestTime, m.dt); k < n; ++k) simulation->step();
  ASSERT_FALSE(simulation->findBlowUp());
  const double strain = worstThreadStrain(*simulation, threadsOf(m));
  std::printf("[ cloth_drape at %.0f s: KE %.2e J, worst thread strain %+.2f%% ]\n", kRestTime,
              simulation->kineticEnergy(), 100 * strain);
  EXPECT_LT(simulation->kineticEnergy(), kRestKineticEnergy);
  EXPECT_LE(std::abs(strain), kThreadStrain);
}

TEST(ClothSmall, ThreadsStayWithinFivePercentAtEveryStep) {
  const SheetRun run = runSheet("cloth_small.toml");
  std::printf("[ cloth_small: %zu threads, worst strain %+.2f%% at t = %.3f s ]\n", run.threads,
              100 * run.worstStrain, run.worstAt);
  EXPECT_EQ(run.threads, std::size_t(2 * 12 * 11));
  EXPECT_LE(std::abs(run.worstStrain), kThreadStrain) << "at t = " << run.worstAt << " s";
  EXPECT_NE(run.worstStrain, 0.0);
}

// Issue 30's bar for demo_burst: bouncing for most of its clip. The old block lay flat on the
// floor from 2.4 s to the end (60% of the clip): no particle above 0.25 m after 1.8 s. A
// particle is in the air when it is 0.25 m above the floor (five of its 0.05 m sizes, so a
// bounce, not a roll); the bar is half the particles in the air in 80% of the frames.
constexpr double kInTheAir = 0.25;      // m above the floor
constexpr double kAirborneShare = 0.5;  // of the particles
constexpr double kBouncingShare = 0.8;  // of the frames

TEST(DemoBurst, HalfTheParticlesAreInTheAirInMostFrames) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/demo_burst.toml");
  ASSERT_TRUE(loaded) << loaded.error().text();
  const sim::Model& m = loaded->model;
  auto s = sim::Simulation::create(m);
  const std::int64_t frames = std::int64_t(m.duration * loaded->view.fps + 0.5);
  std::int64_t bouncing = 0, lastBouncing = -1;
  for (std::int64_t f = 0; f < frames; ++f) {
    const std::int64_t target = sim::stepAtOrBefore(double(f) / loaded->view.fps, m.dt);
    while (s->stepCount() < target) s->step();
    ASSERT_FALSE(s->findBlowUp()) << "frame " << f;
    std::size_t up = 0;
    for (std::size_t i = 0; i < s->particleCount(); ++i) up += s->position(i).y() > kInTheAir;
    if (double(up) >= kAirborneShare * double(s->particleCount())) {
      ++bouncing;
      lastBouncing = f;
    }
  }
  std::printf("[ demo_burst: half in the air in %lld of %lld frames, the last %lld ]\n",
              (long long)bouncing, (long long)frames, (long long)lastBouncing);
  EXPECT_GE(double(bouncing), kBouncingShare * double(frames));
}

// Issue 15's bars for fireworks, in clip time (the clip starts at the scene's prewarm).
constexpr double kFirstBurstBy = 1.0;  // s: the sky was black for the first 1.8 s
constexpr int kMaxWhiteHotFrames = 3;  // a burst was a saturated white disc for ~0.25 s
// A point reads as white-hot while its dimmest channel is at least this share of its brightest:
// heat h over a palette colour whose smallest channel is c gives (h + (1 - h) c) / 1, so 0.7
// is h above 0.54 for the palette's most saturated colour (c = 0.2) and 0.35 for its palest.
constexpr double kWhiteRatio = 0.7;

// Issue 30's: a spark still reads as a spark, not an ember, while its light (brightest channel
// times alpha) is at least half of full: the sparks' brightness starts at 0.7-1 and the fade
// takes the last 0.8 s of their lives, so this is a spark's first ~half of its fade at most.
constexpr double kSparkLight = 0.5;

// The fireworks clip, frame by frame: when and where each shell burst (its death), how many
// frames in a row each burst particle was drawn white-hot, and where the sparks are drawn in the
// scene's own view (1280x720, its camera).
struct FireworksRun {
  sim::Model model;
  render::View view;
  double fps = 30;
  std::vector<double> burstTimes;         // clip time of every shell's burst
  std::vector<Eigen::Vector2d> burstsPx;  // where each burst is seen, px from the top-left
  std::size_t shells = 0;                 // scheduled shells
  int longestWhiteRun = 0;                // frames, over the particles of every pool
  std::string longestWhiteAt;
  std::size_t aliveAtEnd = 0;
  std::vector<int> sparksInFrame;      // sparks (kSparkLight) of any pool, frame by frame
  std::vector<int> lowerThirdInFrame;  // those of them in the frame's lower third
  double sparkLeftPx = 1e9, sparkRightPx = -1e9;  // their extent over the clip
  // Each point drawn of the crackle pool and of the main sparks' pool: its disc's light, px^2.
  std::vector<double> crackleLight, sparkLight;
};

// Where the view's camera shows a world point, px from the top-left.
Eigen::Vector2d projectPx(const render::View& v, const Eigen::Vector3d& p, double t) {
  const auto cam = render::cameraMatrices(v.camera, v.width, v.height, t);
  const Eigen::Vector4f c =
      cam.viewProjection * Eigen::Vector4f(float(p.x()), float(p.y()), float(p.z()), 1);
  return {(c.x() / c.w() + 1) * 0.5 * v.width, (1 - c.y() / c.w()) * 0.5 * v.height};
}

// One frame's point of a pool into the run's spark measures. A point's light is what the
// renderer gives its disc, 0.075 pi d^2 (d its diameter in px; render/shaders/points.vert),
// times its brightest channel and its alpha: a white 0.6 px point is 0.08 px^2.
void measureSpark(const sim::PointVertex& p, const std::string& pool, double t, FireworksRun& out) {
  const render::View& view = out.view;
  const double light = std::max({p.r, p.g, p.b}) / 255.0 * (p.a / 255.0);
  const Eigen::Vector2d px = projectPx(view, Eigen::Vector3d(p.x, p.y, p.z), t);
  const auto cam = render::cameraMatrices(view.camera, view.width, view.height, t);
  const float w = (cam.viewProjection * Eigen::Vector4f(p.x, p.y, p.z, 1)).w();
  const double d = p.size * cam.pixelsPerUnit / w;
  if (pool == "crackle") out.crackleLight.push_back(0.075 * std::numbers::pi * d * d * light);
  if (pool == "sparks") out.sparkLight.push_back(0.075 * std::numbers::pi * d * d * light);
  if (light < kSparkLight) return;
  ++out.sparksInFrame.back();
  out.sparkLeftPx = std::min(out.sparkLeftPx, px.x());
  out.sparkRightPx = std::max(out.sparkRightPx, px.x());
  if (px.y() > 2.0 / 3.0 * view.height) ++out.lowerThirdInFrame.back();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

FireworksRun runFireworks() {
  FireworksRun run;
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/fireworks.toml");
  EXPECT_TRUE(loaded) << loaded.error().text();
  if (!loaded) return run;
  run.model = loaded->model;
  run.view = loaded->view;
  run.fps = loaded->view.fps;
  const sim::Model& m = run.model;
  // Slots: the emitters' rings in order (the scene has no initial particles).
  std::vector<int> emitterOf;
  for (std::size_t e = 0; e < m.emitters.size(); ++e) {
    emitterOf.insert(emitterOf.end(), m.emitters[e].capacity(), int(e));
    if (!m.emitters[e].isPool()) run.shells += m.emitters[e].times.size();
  }
  auto simulation = sim::Simulation::create(m);
  EXPECT_EQ(simulation->particleCount(), emitterOf.size());
  std::vector<char> wasAlive(emitterOf.size(), 0);
  std::vector<sim::Vec3> lastAt(emitterOf.size());
  std::vector<int> whiteRun(emitterOf.size(), 0);
  const std::int64_t frames = std::int64_t(m.duration * run.fps + 0.5);
  const std::int64_t lastStep = sim::stepAtOrBefore(m.prewarm + m.duration, m.dt);
  std::int64_t nextFrame = 0;
  sim::DrawList list;
  while (simulation->stepCount() <= lastStep) {
    const double t = simulation->time();
    for (std::size_t i = 0; i < emitterOf.size(); ++i) {
      const bool alive = simulation->isAlive(i);
      if (wasAlive[i] && !alive && !m.emitters[std::size_t(emitterOf[i])].isPool()) {
        run.burstTimes.push_back(t - m.prewarm);
        run.burstsPx.push_back(projectPx(run.view, lastAt[i], t));
      }
      wasAlive[i] = alive;
      if (alive) lastAt[i] = simulation->position(i);
    }
    if (nextFrame < frames &&
        simulation->stepCount() ==
            sim::stepAtOrBefore(m.prewarm + double(nextFrame) / run.fps, m.dt)) {
      list.clear();
      sim::appendToDrawList(*simulation, list);
      std::size_t point = 0;
      run.sparksInFrame.push_back(0);
      run.lowerThirdInFrame.push_back(0);
      for (std::size_t i = 0; i < emitterOf.size(); ++i) {
        if (!simulation->isAlive(i)) {
          whiteRun[i] = 0;
          continue;
        }
        const sim::PointVertex& p = list.points[point++];
        const sim::Emitter& em = m.emitters[std::size_t(emitterOf[i])];
        if (em.isPool()) measureSpark(p, em.name, t, run);
        const int hi = std::max({p.r, p.g, p.b}), lo = std::min({p.r, p.g, p.b});
        const bool white = m.emitters[std::size_t(emitterOf[i])].isPool() && hi > 0 &&
                           double(lo) >= kWhiteRatio * double(hi);
        whiteRun[i] = white ? whiteRun[i] + 1 : 0;
        if (whiteRun[i] > run.longestWhiteRun) {
          run.longestWhiteRun = whiteRun[i];
          run.longestWhiteAt = "slot " + std::to_string(i) + " of '" +
                               m.emitters[std::size_t(emitterOf[i])].name + "' at frame " +
                               std::to_string(nextFrame);
        }
      }
      EXPECT_EQ(point, list.points.size());
      ++nextFrame;
    }
    if (simulation->stepCount() == lastStep) break;
    simulation->step();
  }
  run.aliveAtEnd = simulation->aliveCount();
  return run;
}

// Issue 15 also asked that every spark had faded by the clip's end; issue 30 found the last ~25
// frames embers only, and asks for sparks until the last second (below): the show now ends
// with the clip, as footage of one does, and only the shells must all have burst in it.
TEST(FireworksDemo, TheFirstShellBurstsWithinASecondAndEveryOneBurstsInTheClip) {
  const FireworksRun run = runFireworks();
  ASSERT_EQ(run.burstTimes.size(), run.shells) << "a shell still flying at the clip's end";
  ASSERT_FALSE(run.burstTimes.empty());
  EXPECT_GE(run.burstTimes.front(), 0.0);
  EXPECT_LE(run.burstTimes.front(), kFirstBurstBy);
}

// Issue 30's bars for the layout, in the scene's own view (1280x720). The bursts sat in the
// middle 27% of the width (x 464-809 px) and the upper half (y 166-321 px), their sparks over
// 71% of it. The bursts' centres cannot span 80% of the width: their sparks reach ~10 m (~250
// px) from them, and DemoFraming keeps every spark inside the frame; 55% of the width for the
// centres (measured 60%) with 85% for the sparks' light (measured 92%) is the show using the
// frame edge to edge. A burst in the lower third (y > 480 px; measured 508, old 321), and sparks
// there in half the frames at least (measured 0.72; the old clip's falling sparks made 0.66, so
// this one is a floor, the lowest burst the change).
constexpr double kBurstWidthShare = 0.55, kSparkWidthShare = 0.85, kLowerThirdFrames = 0.5;

TEST(FireworksDemo, BurstsUseTheWidthAndHeightOfTheFrame) {
  const FireworksRun run = runFireworks();
  ASSERT_FALSE(run.burstsPx.empty());
  double left = 1e9, right = -1e9, lowest = -1e9;
  for (const Eigen::Vector2d& b : run.burstsPx)
    left = std::min(left, b.x()), right = std::max(right, b.x()), lowest = std::max(lowest, b.y());
  const double width = run.view.width, height = run.view.height;
  EXPECT_GE(right - left, kBurstWidthShare * width) << "bursts from x " << left << " to " << right;
  EXPECT_GE(run.sparkRightPx - run.sparkLeftPx, kSparkWidthShare * width)
      << "sparks from x " << run.sparkLeftPx << " to " << run.sparkRightPx;
  EXPECT_GT(lowest, 2.0 / 3.0 * height) << "the lowest burst at y " << lowest;
  const auto lit = std::count_if(run.lowerThirdInFrame.begin(), run.lowerThirdInFrame.end(),
                                 [](int n) { return n > 0; });
  const double share = double(lit) / double(run.lowerThirdInFrame.size());
  EXPECT_GE(share, kLowerThirdFrames);
  std::printf(
      "fireworks: bursts over x %.0f-%.0f px, sparks %.0f-%.0f px of %.0f, the lowest "
      "burst at y %.0f px of %.0f, sparks in the lower third in %.2f of the frames\n",
      left, right, run.sparkLeftPx, run.sparkRightPx, width, lowest, height, share);
}

// Issue 30's bar for the end: in every frame of the clip's last second at least 110 sparks (not
// embers: kSparkLight), half of one low shell's burst of 220 (measured 745). The old clip had
// none in some of them.
constexpr int kLeastSparksAtTheEnd = 110;

TEST(FireworksDemo, SparksLastUntilTheFinalSecond) {
  const FireworksRun run = runFireworks();
  const std::size_t frames = run.sparksInFrame.size(), lastSecond = std::size_t(run.fps);
  ASSERT_GT(frames, lastSecond);
  int least = 1 << 30;
  for (std::size_t f = frames - lastSecond; f < frames; ++f)
    least = std::min(least, run.sparksInFrame[f]);
  EXPECT_GE(least, kLeastSparksAtTheEnd);
  std::printf("fireworks: at least %d sparks in each frame of the last second\n", least);
}

// Issue 30's bar for the crackle: its flashes carry as much light each as half a main spark at
// least (medians over every point drawn). They were 0.04 m, ~0.6 px at the camera's distance:
// 0.054 px^2 of light against the sparks' 0.275, barely visible (now 0.524 against 0.217).
constexpr double kCrackleShareOfSpark = 0.5;

TEST(FireworksDemo, CrackleIsAsVisibleAsTheSparks) {
  const FireworksRun run = runFireworks();
  ASSERT_FALSE(run.crackleLight.empty());
  const double crackle = median(run.crackleLight), spark = median(run.sparkLight);
  EXPECT_GE(crackle, kCrackleShareOfSpark * spark);
  std::printf("fireworks: crackle %.3f px^2 of light a point, sparks %.3f (medians)\n", crackle,
              spark);
}

TEST(FireworksDemo, BurstParticlesAreWhiteHotForAtMostThreeFrames) {
  const FireworksRun run = runFireworks();
  EXPECT_GT(run.longestWhiteRun, 0);  // the white-hot start is there
  EXPECT_LE(run.longestWhiteRun, kMaxWhiteHotFrames) << run.longestWhiteAt;
}

// Issue 15's bars for the cloth: at most 5% strain (stretch or compression of any spring) at
// every step; a sheet that folds, not a panel that tilts. The fold measure is the RMS distance
// of the particles from their best-fitting plane (the square root of the smallest eigenvalue
// of their position covariance): 0 for a flat sheet however it is tilted. The old scene (per-
// particle wind on a sheet that only tilted) reached 0.043 m at most, 0.024 m on average
// (sampled every 0.5 s); a fold of a 2 m sheet a tenth of its width deep is ~0.05 m.
constexpr double kClothStrain = 0.05;
constexpr double kFoldDepth = 0.05;    // m, above the old scene's largest
constexpr double kFoldedShare = 0.8;   // of the frames after kFoldSettle
constexpr double kFoldSettle = 1.0;    // s: the sheet starts flat and needs a gust to fold
constexpr double kSecondTravel = 0.1;  // m: the free edge moves this far every second

double outOfPlaneRms(const sim::Simulation& s, std::size_t n) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += s.position(i);
  mean /= double(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = s.position(i) - mean;
    covariance += d * d.transpose() / double(n);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  return std::sqrt(std::max(0.0, eigen.eigenvalues()[0]));  // ascending
}

struct ClothRun {
  double worstStrain = 0;
  std::int64_t worstStep = 0;
  int frames = 0, folded = 0;  // frames after kFoldSettle, and those folded past kFoldDepth
  double meanFold = 0, maxFold = 0;
  double leastTravel = 1e300;  // m: the free edge's least largest move over a second
  std::string worstSpring;
};

// "particles 130-194 (rest 0.063 m) at -5.2%": where the worst strain is, to see what folds.
std::string worstSpring(const sim::Simulation& s) {
  const sim::Spring* worst = nullptr;
  double e = 0;
  for (const sim::Spring& sp : s.model().springs) {
    const double strain =
        ((s.position(std::size_t(sp.a)) - s.position(std::size_t(sp.b))).norm() - sp.rest) /
        sp.rest;
    if (std::abs(strain) >= std::abs(e)) {
      e = strain;
      worst = &sp;
    }
  }
  if (!worst) return "no springs";
  char text[96];
  std::snprintf(text, sizeof text, "particles %d-%d (rest %.3f m) at %+.1f%%", worst->a, worst->b,
                worst->rest, 100 * e);
  return text;
}

ClothRun runCloth() {
  ClothRun run;
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/cloth.toml");
  EXPECT_TRUE(loaded) << loaded.error().text();
  if (!loaded) return run;
  const sim::Model& m = loaded->model;
  auto s = sim::Simulation::create(m);
  const std::size_t n = s->particleCount();
  const std::int64_t steps = sim::stepsToReach(m.duration, m.dt),
                     perSecond = std::llround(1 / m.dt);
  std::vector<Eigen::Vector3d> secondAgo(n);
  for (std::size_t i = 0; i < n; ++i) secondAgo[i] = s->position(i);
  for (std::int64_t k = 1; k <= steps; ++k) {
    s->step();
    EXPECT_FALSE(s->findBlowUp()) << "step " << k;
    if (const double e = sim::maxSpringStrain(*s); e > run.worstStrain) {
      run.worstStrain = e;
      run.worstStep = k;
      run.worstSpring = worstSpring(*s);
    }
    if (k % 2 == 0 && double(k) * m.dt > kFoldSettle) {  // every frame at 30 fps
      const double fold = outOfPlaneRms(*s, n);
      ++run.frames;
      run.folded += fold > kFoldDepth;
      run.meanFold += fold;
      run.maxFold = std::max(run.maxFold, fold);
    }
    if (k % perSecond == 0) {
      double travel = 0;  // the free (bottom, first) row of the 64-wide grid
      for (std::size_t i = 0; i < 64; ++i) {
        travel = std::max(travel, (s->position(i) - secondAgo[i]).norm());
      }
      for (std::size_t i = 0; i < n; ++i) secondAgo[i] = s->position(i);
      run.leastTravel = std::min(run.leastTravel, travel);
    }
  }
  run.meanFold /= std::max(1, run.frames);
  return run;
}

TEST(ClothDemo, WavesAndFoldsThroughTheClipWithinFivePercentStrain) {
  const ClothRun run = runCloth();
  std::printf(
      "[ cloth: max strain %.2f%% (step %lld); fold RMS mean %.3f m, max %.3f m, %d of %d "
      "frames past %.2f m; free edge moves >= %.3f m every second; worst %s ]\n",
      100 * run.worstStrain, (long long)run.worstStep, run.meanFold, run.maxFold, run.folded,
      run.frames, kFoldDepth, run.leastTravel, run.worstSpring.c_str());
  EXPECT_LE(run.worstStrain, kClothStrain)
      << "at step " << run.worstStep << ": " << run.worstSpring;
  EXPECT_GE(double(run.folded), kFoldedShare * double(run.frames));
  EXPECT_GE(run.leastTravel, kSecondTravel);
}

}  // namespace
}  // namespace flurry
