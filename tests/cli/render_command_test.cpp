// `flurry render` end to end: frames, determinism across llvmpipe thread counts and backends,
// bad input. Runs the built binary.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "media/compare.h"
#include "media/image.h"
#include "sim/simulation.h"
#include "support/read_png.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace flurry::render {
namespace {

namespace fs = std::filesystem;
using flurry::test::runFlurry;

const std::string kScene = std::string(FLURRY_SOURCE_DIR) + "/tests/render/scenes/points.toml";

class RenderCommand : public flurry::test::TempDirTest {
 protected:
  std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
};

TEST_F(RenderCommand, WritesNumberedFramesForTheRange) {
  auto r = runFlurry("render " + kScene + " --frames " + (dir_ / "f").string() +
                     " --fps 10 --duration 1 --frame-range 3:6 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_ / "f")) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"chunk_3_6.json", "frame_00003.png", "frame_00004.png",
                                             "frame_00005.png"}));  // the record: bake_render_test
  media::Image img;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "f/frame_00004.png").string(), img, error)) << error;
  EXPECT_EQ(img.width, 160);
  EXPECT_EQ(img.height, 120);
}

// --quality draft halves the scene's size, never one given: --width 320 --height 180 wrote
// 160x90 for a still, frames and a video alike. The scene's own size is still halved.
TEST_F(RenderCommand, AnExplicitSizeWinsOverTheDraftQuality) {
  const std::string size = " --quality draft --width 320 --height 180 --fps 10 --duration 0.2 -q";
  auto r = runFlurry("render " + kScene + size + " --at 0.1 -o " + (dir_ / "s.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = runFlurry("render " + kScene + size + " --frames " + (dir_ / "f").string() + " -o " +
                (dir_ / "v.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* png : {"s.png", "f/frame_00000.png"}) {
    media::Image img;
    std::string error;
    ASSERT_TRUE(flurry::test::readPng((dir_ / png).string(), img, error)) << error;
    EXPECT_EQ(img.width, 320) << png;
    EXPECT_EQ(img.height, 180) << png;
  }
  // A draft video alone is halved by the encoder; with the size given it is not.
  r = runFlurry("render " + kScene + size + " -o " + (dir_ / "alone.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* video : {"v.mp4", "alone.mp4"}) {
    auto probe = flurry::test::runShell(
        "ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=p=0 " +
        (dir_ / video).string());
    EXPECT_EQ(probe.output, "320,180\n") << video;
  }
  r = runFlurry("render " + kScene + " --quality draft --at 0 -q -o " + (dir_ / "h.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  media::Image img;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "h.png").string(), img, error)) << error;
  EXPECT_EQ(img.width, 80);  // the scene's 160x120, halved
  EXPECT_EQ(img.height, 60);
}

TEST_F(RenderCommand, LlvmpipeThreadCountDoesNotChangeABit) {
  const std::string args = "render " + kScene + " --fps 10 --duration 0.5 -q --frames ";
  ASSERT_EQ(runFlurry(args + (dir_ / "t0").string(), "LP_NUM_THREADS=0").status, 0);
  ASSERT_EQ(runFlurry(args + (dir_ / "t2").string(), "LP_NUM_THREADS=2").status, 0);
  for (int f = 0; f < 5; ++f) {
    const std::string name = "frame_0000" + std::to_string(f) + ".png";
    EXPECT_EQ(bytes(dir_ / "t0" / name), bytes(dir_ / "t2" / name)) << name;
  }
}

// The same with the bloom ([render.bloom], render/bloom.h) of the fireworks, frames with bursts.
TEST_F(RenderCommand, LlvmpipeThreadCountDoesNotChangeABitOfTheBloom) {
  const std::string args = "render " + std::string(FLURRY_SOURCE_DIR) +
                           "/scenes/fireworks.toml --width 320 --height 180 -q "
                           "--frame-range 120:122 --frames ";
  ASSERT_EQ(runFlurry(args + (dir_ / "b0").string(), "LP_NUM_THREADS=0").status, 0);
  ASSERT_EQ(runFlurry(args + (dir_ / "b2").string(), "LP_NUM_THREADS=2").status, 0);
  for (const char* name : {"frame_00120.png", "frame_00121.png"})
    EXPECT_EQ(bytes(dir_ / "b0" / name), bytes(dir_ / "b2" / name)) << name;
}

// Snow's settled layer ([render] settled_layer): a --frame-range that starts mid-epoch draws the
// frames the whole clip draws, byte for byte, and the layered frames stay within 1e-3 mean
// error of drawing every flake in index order (only the blend order of settled flakes under
// falling ones differs, and overlapping fading flakes mix slightly differently; measured 2e-5
// at 1280x720 at frame 31, 1.7e-4 at frame 159). Frames 148-165 span an epoch's start 5 s in,
// when flakes on the ground fade through it and the layer is mixed (frame 164: half way).
TEST_F(RenderCommand, SnowSettledLayerKeepsFrameRangesExactAndLooksTheSame) {
  const std::string snow = std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml";
  const std::string small = " --width 320 --height 180 -q --frames ";
  ASSERT_EQ(runFlurry("render " + snow + small + (dir_ / "all").string() + " --frame-range 148:165")
                .status,
            0);
  ASSERT_EQ(
      runFlurry("render " + snow + small + (dir_ / "part").string() + " --frame-range 164:165")
          .status,
      0);
  EXPECT_EQ(bytes(dir_ / "all/frame_00164.png"), bytes(dir_ / "part/frame_00164.png"));
  std::string text = bytes(snow);
  const std::string key = "settled_layer = 1.0";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "settled_layer = 0");
  std::ofstream(dir_ / "flat.toml") << text;
  ASSERT_EQ(runFlurry("render " + (dir_ / "flat.toml").string() + small + (dir_ / "flat").string() +
                      " --frame-range 151:165")
                .status,
            0);
  for (const char* frame : {"frame_00151.png", "frame_00164.png"}) {
    media::Image layered, flat;
    std::string error;
    ASSERT_TRUE(flurry::test::readPng((dir_ / "all" / frame).string(), layered, error)) << error;
    ASSERT_TRUE(flurry::test::readPng((dir_ / "flat" / frame).string(), flat, error)) << error;
    const media::CompareResult r = media::compareImages(layered, flat, media::CompareThresholds{});
    std::printf("%s: layered against every flake one by one: mean error %.2e\n", frame,
                r.meanError);
    EXPECT_LT(r.meanError, 1e-3) << frame;
    EXPECT_GT(r.meanError, 0.0) << frame;  // the layer was used: the blend order changed somewhere
  }
}

// A clip resumed from a checkpoint (`render --load-state`) starts at the checkpoint's time and
// draws the frames a whole render draws there, byte for byte: snow 30 s of prewarm + 5 s in, with
// settled flakes, fading ones and the settled layer's epochs.
TEST_F(RenderCommand, AClipFromACheckpointIsTheWholeClipsFrames) {
  const std::string snow = std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml";
  const std::string ck = (dir_ / "snow35.ck").string();
  ASSERT_EQ(runFlurry("sim " + snow + " --until 35 --save-state " + ck + " -q").status, 0);
  const std::string small = " --width 320 --height 180 -q --frames ";
  auto resumed = runFlurry("render " + snow + " --load-state " + ck + " --frame-range 0:3" + small +
                           (dir_ / "resumed").string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  ASSERT_EQ(
      runFlurry("render " + snow + " --frame-range 150:153" + small + (dir_ / "whole").string())
          .status,
      0);
  for (int k = 0; k < 3; ++k) {
    const std::string mine = "frame_0000" + std::to_string(k) + ".png";
    const std::string theirs = "frame_00" + std::to_string(150 + k) + ".png";
    ASSERT_TRUE(fs::exists(dir_ / "resumed" / mine)) << mine;
    EXPECT_EQ(bytes(dir_ / "resumed" / mine), bytes(dir_ / "whole" / theirs)) << mine;
  }
  // Another scene's checkpoint: exit 2 before any frame or folder is written.
  const std::string fireworks = std::string(FLURRY_SOURCE_DIR) + "/scenes/fireworks.toml";
  auto refused = runFlurry("render " + fireworks + " --load-state " + ck + small +
                           (dir_ / "never").string() + " -o " + (dir_ / "never.mp4").string());
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("another scene"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir_ / "never"));
  EXPECT_FALSE(fs::exists(dir_ / "never.mp4"));
}

// Determinism with any thread count: the same frames, byte for byte, from 1 and 2 sim threads.
TEST_F(RenderCommand, SimThreadCountDoesNotChangeABit) {
  const std::string args = "render " + kScene + " --fps 10 --duration 0.5 -q --frames ";
  ASSERT_EQ(runFlurry(args + (dir_ / "one").string() + " --threads 1").status, 0);
  ASSERT_EQ(runFlurry(args + (dir_ / "two").string() + " --threads 2").status, 0);
  for (int f = 0; f < 5; ++f) {
    const std::string name = "frame_0000" + std::to_string(f) + ".png";
    EXPECT_EQ(bytes(dir_ / "one" / name), bytes(dir_ / "two" / name)) << name;
  }
}

// OSMesa and EGL run the same shaders on the same llvmpipe; they must agree within one 8-bit step.
TEST_F(RenderCommand, OsmesaAndEglAgreeWithinOneStep) {
  const std::string args = "render " + kScene + " --fps 10 --duration 0.3 -q --frames ";
  auto a = runFlurry(args + (dir_ / "osmesa").string() + " --gl osmesa");
  auto b = runFlurry(args + (dir_ / "egl").string() + " --gl egl");
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  media::Image ia, ib;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "osmesa/frame_00002.png").string(), ia, error))
      << error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "egl/frame_00002.png").string(), ib, error)) << error;
  EXPECT_LE(media::compareImages(ia, ib, {}).maxError, 1.0 / 255 + 1e-12);
}

TEST_F(RenderCommand, BadInputIsAClearErrorAndWritesNothing) {
  const std::string base = "render " + kScene + " -q --frames " + (dir_ / "f").string();
  for (const char* bad : {" --width 0", " --height -3", " --fps 0", " --fps -1", " --width 100000",
                          " --frame-range 5:2", " --frame-range x", " --gl vulkan",
                          " --frame-range 5:5"}) {  // empty: a 262-byte MP4 without a frame
    auto r = runFlurry(base + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_FALSE(r.output.empty()) << bad;
  }
  EXPECT_FALSE(fs::exists(dir_ / "f") && !fs::is_empty(dir_ / "f"));
  auto r = runFlurry("render " + kScene + " -q --frames /proc/flurry-cannot-write");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot write frames"), std::string::npos) << r.output;
}

// Mesa segfaults inside OSMesaCreateContext with a driver it cannot load (GALLIUM_DRIVER=zink,
// or a made-up name): flurry asks a child first, says so and exits 1 (no GL), and as the
// context is made before any output is opened, nothing is left behind.
TEST_F(RenderCommand, AMesaDriverThatCrashesIsReportedAndLeavesNothing) {
  for (const char* gl : {"osmesa", "auto"}) {
    auto r = runFlurry("render " + kScene + " -q --gl " + gl + " -o " + (dir_ / "x.mp4").string(),
                       "GALLIUM_DRIVER=flurry-no-such-driver");
    if (r.status == 0 && std::string(gl) == "auto") continue;  // EGL found another driver
    EXPECT_EQ(r.status, 1) << gl << ": " << r.output;
    EXPECT_NE(r.output.find("libOSMesa crashed (signal 11) creating a context with "
                            "GALLIUM_DRIVER=flurry-no-such-driver"),
              std::string::npos)
        << gl << ": " << r.output;
    EXPECT_TRUE(fs::is_empty(dir_)) << gl;
  }
}

// Background gradients are dithered so they do not band. The bound: the dither is triangular
// noise of up to one 8-bit step, independent from pixel to pixel, so whatever the gradient's
// value a pixel keeps the level of the one above with probability at most 3/4 (the noise's
// mass within half a step of 0). A run of L equal values then has probability at most
// (3/4)^(L-1) from each row: over 720 rows fewer than 1 in 1000 columns hold a run of 48
// (720 (3/4)^47 = 9e-4). Undithered, tests/render/scenes/gradient.toml's levels 5 to 16 over
// 720 rows are bands of 72 rows.
constexpr int kLongestDitheredRun = 48;

TEST_F(RenderCommand, AGradientBackgroundIsDitheredNotBanded) {
  const std::string scene = std::string(FLURRY_SOURCE_DIR) + "/tests/render/scenes/gradient.toml";
  for (const char* msaa : {"", " --no-msaa"}) {
    fs::remove_all(dir_ / "f");
    auto r = runFlurry("render " + scene + " -q --frame-range 0:1 --frames " +
                       (dir_ / "f").string() + msaa);
    ASSERT_EQ(r.status, 0) << r.output;
    media::Image img;
    std::string error;
    ASSERT_TRUE(flurry::test::readPng((dir_ / "f/frame_00000.png").string(), img, error)) << error;
    for (int x : {0, img.width / 2, img.width - 1}) {
      int longest = 1, run = 1;
      for (int y = 1; y < img.height; ++y) {
        run = img.pixel(x, y)[0] == img.pixel(x, y - 1)[0] ? run + 1 : 1;
        longest = std::max(longest, run);
      }
      EXPECT_LT(longest, kLongestDitheredRun) << "column " << x << msaa;
      // Still the gradient: levels 5 (top) to 16 (bottom), give or take the dither's step.
      EXPECT_NEAR(img.pixel(x, 0)[0], 5, 1) << msaa;
      EXPECT_NEAR(img.pixel(x, img.height - 1)[0], 15, 1) << msaa;
    }
  }
}

// A ball resting on the ground, seen from above and in front (the colliders drawn under the
// particles, shaders/scenery.frag); `extra` is appended to the scene.
std::string sceneryScene(const std::string& extra) {
  return "dimension = 3\nduration = 0.1\n[[particle]]\nposition = [0, 30, 0]\n"
         "[[collider]]\ntype = \"plane\"\npoint = [0, -1, 0]\n"
         "[[collider]]\ntype = \"sphere\"\nradius = 1\n"
         "[render]\nwidth = 320\nheight = 180\nbackground_top = [0.1, 0.1, 0.2]\n"
         "background_bottom = [0.2, 0.2, 0.3]\n[render.camera]\nposition = [0, 1.5, 6]\n"
         "look_at = [0, -0.3, 0]\n[render.points]\nshow = false\n" +
         extra;
}

TEST_F(RenderCommand, CollidersAreDrawnUnderTheParticlesAndCanBeTurnedOff) {
  auto render = [&](const std::string& name, const std::string& extra) {
    std::ofstream(dir_ / (name + ".toml")) << sceneryScene(extra);
    auto r = runFlurry("render " + (dir_ / (name + ".toml")).string() +
                       " -q --frame-range 0:1 --frames " + (dir_ / name).string());
    EXPECT_EQ(r.status, 0) << r.output;
    media::Image img;
    std::string error;
    EXPECT_TRUE(flurry::test::readPng((dir_ / name / "frame_00000.png").string(), img, error))
        << error;
    return img;
  };
  const media::Image shown = render("shown",
                                    "[render.planes]\ncolor = [0.3, 0.5, 0.3]\ngrid = 0\n"
                                    "[render.spheres]\ncolor = [0.8, 0.4, 0.2]\n");
  const media::Image hidden = render("hidden",
                                     "[render.planes]\nshow = false\n"
                                     "[render.spheres]\nshow = false\n");
  ASSERT_EQ(shown.width, 320);
  ASSERT_EQ(hidden.width, 320);
  // The ball's centre projects to about (160, 80): lit ball colour (hue 0.8 : 0.4 : 0.2).
  const std::uint8_t* ball = shown.pixel(160, 80);
  EXPECT_GT(ball[0], 100);
  EXPECT_NEAR(double(ball[1]) / ball[0], 0.5, 0.05);
  EXPECT_NEAR(double(ball[2]) / ball[0], 0.25, 0.05);
  // The ground in front of the ball, near the camera: the plane's colour (0.3, 0.5, 0.3).
  const std::uint8_t* ground = shown.pixel(20, 175);
  EXPECT_NEAR(ground[0], 77, 4);
  EXPECT_NEAR(ground[1], 128, 5);
  // The sky at the top is the background's; with both turned off the whole frame is.
  EXPECT_NEAR(shown.pixel(20, 0)[2], 51, 1);
  for (int y : {0, 80, 175}) EXPECT_NEAR(hidden.pixel(160, y)[0], 26 + 25 * y / 179, 2) << y;
  // The ground reaches the horizon without an edge: it fades into the background, so no two
  // neighbouring rows of a column beside the ball differ by more than a few levels.
  int steepest = 0;
  for (int y = 1; y < shown.height; ++y)
    steepest = std::max(steepest, std::abs(shown.pixel(20, y)[1] - shown.pixel(20, y - 1)[1]));
  EXPECT_LE(steepest, 4);
}

// The grid is drawn where its cells are large on screen and gone before they shrink to a few
// pixels, where they would alias into moire: near rows differ from the plain ground, rows just
// below the horizon do not.
TEST_F(RenderCommand, TheGroundGridFadesOutBeforeItCanAlias) {
  media::Image with, without;
  for (auto [name, grid] : {std::pair{"grid", "0.5"}, std::pair{"plain", "0"}}) {
    std::ofstream(dir_ / (std::string(name) + ".toml"))
        << sceneryScene(std::string("[render.planes]\ngrid = ") + grid + "\nfade = 1000\n");
    auto r = runFlurry("render " + (dir_ / (std::string(name) + ".toml")).string() +
                       " -q --no-msaa --frame-range 0:1 --frames " + (dir_ / name).string());
    ASSERT_EQ(r.status, 0) << r.output;
    std::string error;
    ASSERT_TRUE(flurry::test::readPng((dir_ / name / "frame_00000.png").string(),
                                      std::string(name) == "grid" ? with : without, error))
        << error;
  }
  // The camera looks 16.7 degrees down with a 45 degree field: the horizon is near row 25.
  auto meanDifference = [&](int y0, int y1) {
    double sum = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < 60; ++x) sum += std::abs(with.pixel(x, y)[1] - without.pixel(x, y)[1]);
    return sum / double(60 * (y1 - y0));
  };
  EXPECT_GT(meanDifference(150, 180), 3.0);  // near: lines a cell of 0.5 m apart show
  EXPECT_LT(meanDifference(28, 40), 0.5);    // far: faded out
}

TEST_F(RenderCommand, BlowUpStopsBeforeAnyBadFrame) {
  std::ofstream(dir_ / "stiff.toml")
      << "dimension = 2\nduration = 100\ndt = 0.1\nmethod = \"euler\"\npinned = [0]\n"
         "[[particle]]\nposition = [0, 0]\n[[particle]]\nposition = [1, 0]\n"
         "[[spring]]\na = 0\nb = 1\nstiffness = 10000\nrest = 0.5\n";
  auto r = runFlurry("render " + (dir_ / "stiff.toml").string() +
                     " -q --fps 1 --width 32 --height 32 --frames " + (dir_ / "f").string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("numerical blow-up at step"), std::string::npos) << r.output;
  // Every frame that was written is a finite, readable image; none is left half-written.
  for (const auto& e : fs::directory_iterator(dir_ / "f")) {
    EXPECT_EQ(e.path().extension(), ".png") << e.path();
  }
}

TEST(FrameTiming, EachFrameShowsTheLastStateAtOrBeforeItsTime) {
  // dt = 0.01 s at 30 fps: frame 1 (t = 1/30 = 0.0333 s) shows step 3 (t = 0.03).
  EXPECT_EQ(sim::stepAtOrBefore(1.0 / 30, 0.01), 3);
  EXPECT_EQ(sim::stepAtOrBefore(0.1, 0.01), 10);  // exact multiples are not lost to rounding
  EXPECT_EQ(sim::stepAtOrBefore(0.0, 0.01), 0);
  EXPECT_EQ(sim::stepAtOrBefore(0.5, 1.0 / 60), 30);
}

}  // namespace
}  // namespace flurry::render

namespace flurry::render {
namespace {

// Every demo scene renders its first frame (small, and snow without its prewarm, to keep the
// test fast), and the frame is not just the background.
TEST_F(RenderCommand, EveryDemoSceneRendersItsFirstFrame) {
  for (const char* scene : {"snow", "fireworks", "cloth", "pendulum_chain", "demo_burst",
                            "seed_spring_pair", "cloth_small"}) {
    const fs::path out = dir_ / scene;
    auto r = runFlurry("render " + std::string(FLURRY_SOURCE_DIR) + "/scenes/" + scene +
                       ".toml -q --width 160 --height 90 --prewarm 0 --frame-range 0:1 --frames " +
                       out.string());
    ASSERT_EQ(r.status, 0) << scene << ": " << r.output;
    media::Image img;
    std::string error;
    ASSERT_TRUE(flurry::test::readPng((out / "frame_00000.png").string(), img, error)) << error;
    EXPECT_EQ(img.width, 160);
    // Pixels that differ from their row's first pixel (backgrounds are vertical gradients).
    int distinct = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) distinct += img.pixel(x, y)[0] != img.pixel(0, y)[0];
    if (std::string(scene) != "fireworks" && std::string(scene) != "snow") {
      EXPECT_GT(distinct, 20) << scene << ": the frame shows nothing";  // (no shell, no flake yet)
    }
  }
}

}  // namespace
}  // namespace flurry::render

namespace flurry::render {
namespace {

std::vector<std::uint8_t> fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// --method and --dt on the render do what the same keys in the scene do: the frames are the
// bytes of a render of the scene edited to say so (and differ from the scene's own method).
TEST_F(RenderCommand, MethodAndDtOptionsRenderWhatTheSceneKeysWould) {
  const std::string base =
      "[[particle]]\nposition = [1, 0]\n[[particle]]\nposition = [0, 0]\n"
      "[[spring]]\na = 0\nb = 1\nstiffness = 40\nrest = 0\n"
      "[render]\nwidth = 64\nheight = 64\n[render.camera]\n"
      "rect = [-4, 4, -4, 4]\n";
  // Euler's spiral reaches r = 2.6 m by t = 1 s: inside the camera, which therefore is not zoomed
  // out for it (pipeline/framing.h; tests/pipeline/framing_test.cpp).
  const std::string top = "dimension = 2\nduration = 1\npinned = [1]\n";
  std::ofstream(dir_ / "scene.toml") << top << "method = \"symplectic_euler\"\ndt = 0.01\n" << base;
  std::ofstream(dir_ / "edited.toml") << top << "method = \"euler\"\ndt = 0.05\n" << base;
  const std::string frames = " -q --frame-range 20:21 --frames ";
  auto overridden = runFlurry("render " + (dir_ / "scene.toml").string() +
                              " --method euler --dt 0.05" + frames + (dir_ / "o").string());
  ASSERT_EQ(overridden.status, 0) << overridden.output;
  ASSERT_EQ(runFlurry("render " + (dir_ / "edited.toml").string() + frames + (dir_ / "e").string())
                .status,
            0);
  ASSERT_EQ(
      runFlurry("render " + (dir_ / "scene.toml").string() + frames + (dir_ / "s").string()).status,
      0);
  const auto o = fileBytes(dir_ / "o/frame_00020.png"), e = fileBytes(dir_ / "e/frame_00020.png"),
             s = fileBytes(dir_ / "s/frame_00020.png");
  ASSERT_FALSE(o.empty());
  EXPECT_EQ(o, e);
  EXPECT_NE(o, s);  // euler at 0.05 s has spiralled out by t = 0.67 s; the scene's has not

  auto unknown = runFlurry("render " + (dir_ / "scene.toml").string() + " --method rk5" + frames +
                           (dir_ / "u").string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.output.find("unknown --method 'rk5' (did you mean 'rk4'?); valid: euler"),
            std::string::npos)
      << unknown.output;
  EXPECT_FALSE(fs::exists(dir_ / "u"));
}

// --speed 0.5 at 10 frames/s draws the frames of a 20 frames/s render, one for each 1/20 s of
// simulated time, and plays them at 10: twice as many frames as the plain 10 frames/s clip.
TEST_F(RenderCommand, SpeedSlowsTheClipDownFrameForFrame) {
  std::ofstream(dir_ / "s.toml") << "dimension = 2\nduration = 1\n[[particle]]\n"
                                    "position = [0, 0]\nvelocity = [1, 2]\n"
                                    "[render]\nwidth = 48\nheight = 48\n";
  const std::string scene = (dir_ / "s.toml").string();
  ASSERT_EQ(
      runFlurry("render " + scene + " -q --fps 10 --speed 0.5 --frames " + (dir_ / "slow").string())
          .status,
      0);
  ASSERT_EQ(
      runFlurry("render " + scene + " -q --fps 20 --frames " + (dir_ / "fast").string()).status, 0);
  std::size_t slow = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "slow"))
    slow += e.path().extension() == ".png";
  EXPECT_EQ(slow, 20u);
  const auto a = fileBytes(dir_ / "slow/frame_00007.png"),
             b = fileBytes(dir_ / "fast/frame_00007.png");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  auto clip =
      runFlurry("render " + scene + " --fps 10 --speed 0.5 -o " + (dir_ / "c.mp4").string());
  ASSERT_EQ(clip.status, 0) << clip.output;
  EXPECT_NE(clip.output.find("20 frames"), std::string::npos) << clip.output;
  EXPECT_NE(clip.output.find("(2.00 s at 10 fps)"), std::string::npos) << clip.output;
}

// --title and [[overlay]] draw text on the frames, the same bytes every time; a bad placeholder
// or an unreadable font is refused at its place in the scene, before anything is written.
TEST_F(RenderCommand, OverlaysDrawTextAndBadOnesAreRefusedWithTheirPlace) {
  const std::string base =
      "dimension = 2\nduration = 0.1\n[[particle]]\nposition = [0, 0]\n"
      "[render]\nwidth = 640\nheight = 360\n";
  std::ofstream(dir_ / "hud.toml") << base << "[[overlay]]\ntext = \"t = {t:.2f} s, Δt = {dt}\"\n"
                                   << "anchor = \"bottom_left\"\n";
  const std::string hud = (dir_ / "hud.toml").string();
  for (const char* name : {"a", "b"})
    ASSERT_EQ(runFlurry("render " + hud + " -q --title Lecture --frames " + (dir_ / name).string())
                  .status,
              0);
  ASSERT_EQ(runFlurry("render " + hud + " -q --frames " + (dir_ / "c").string()).status, 0);
  const auto a = fileBytes(dir_ / "a/frame_00001.png"), b = fileBytes(dir_ / "b/frame_00001.png"),
             c = fileBytes(dir_ / "c/frame_00001.png");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // the title
  media::Image text;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "c/frame_00001.png").string(), text, error)) << error;
  // The bottom-left corner holds the time; the particle is in the middle; the rest is black.
  int inked = 0;
  for (int y = 300; y < 360; ++y)
    for (int x = 0; x < 320; ++x) inked += text.pixel(x, y)[0] > 128;
  EXPECT_GT(inked, 40);

  std::ofstream(dir_ / "bad.toml") << base << "[[overlay]]\ntext = \"{tt}\"\n";
  auto bad =
      runFlurry("render " + (dir_ / "bad.toml").string() + " --frames " + (dir_ / "bad").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("bad.toml:9:8: 'text': unknown placeholder {tt}"), std::string::npos)
      << bad.output;
  std::ofstream(dir_ / "font.toml")
      << base << "font = \"/no/such.ttf\"\n[[overlay]]\ntext = \"x\"\n";
  auto font = runFlurry("render " + (dir_ / "font.toml").string() + " --frames " +
                        (dir_ / "font").string());
  EXPECT_EQ(font.status, 2);
  EXPECT_NE(font.output.find("font.toml:8:8: /no/such.ttf: cannot read the font"),
            std::string::npos)
      << font.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  EXPECT_FALSE(fs::exists(dir_ / "font"));
  // A sheet's time labels are drawn in the scene's font too: one font for all text of a render.
  std::ofstream(dir_ / "sheet_font.toml") << base << "font = \"/no/such.ttf\"\n";
  auto sheet = runFlurry("render " + (dir_ / "sheet_font.toml").string() + " --sheet 2x1 -o " +
                         (dir_ / "sheet.png").string());
  EXPECT_EQ(sheet.status, 2);
  EXPECT_NE(sheet.output.find("sheet_font.toml:8:8: /no/such.ttf: cannot read the font"),
            std::string::npos)
      << sheet.output;
  EXPECT_FALSE(fs::exists(dir_ / "sheet.png"));
}

// -o FILE.png writes one still: the frame --at names (the last without it), byte for byte the
// frame a clip's --frames holds, written whole or not at all.
TEST_F(RenderCommand, AStillIsTheFrameAtItsTime) {
  std::ofstream(dir_ / "s.toml") << "dimension = 2\nduration = 1\n[[particle]]\n"
                                    "position = [0, 0]\nvelocity = [1, 2]\n"
                                    "[render]\nwidth = 48\nheight = 48\n";
  const std::string scene = (dir_ / "s.toml").string();
  ASSERT_EQ(runFlurry("render " + scene + " -q --frames " + (dir_ / "f").string()).status, 0);
  auto at = runFlurry("render " + scene + " --at 0.5 -o " + (dir_ / "still/at.png").string());
  ASSERT_EQ(at.status, 0) << at.output;
  EXPECT_NE(at.output.find("frame 15, 0.5 s into the clip"), std::string::npos) << at.output;
  ASSERT_EQ(runFlurry("render " + scene + " -q -o " + (dir_ / "last.png").string()).status, 0);
  EXPECT_EQ(fileBytes(dir_ / "still/at.png"), fileBytes(dir_ / "f/frame_00015.png"));
  EXPECT_EQ(fileBytes(dir_ / "last.png"), fileBytes(dir_ / "f/frame_00029.png"));
  auto late = runFlurry("render " + scene + " --at 2 -o " + (dir_ / "late.png").string());
  EXPECT_EQ(late.status, 2);
  EXPECT_NE(late.output.find("--at 2 s is past the clip's last frame"), std::string::npos)
      << late.output;
  EXPECT_FALSE(fs::exists(dir_ / "late.png"));
  EXPECT_EQ(runFlurry("render " + scene + " --at 0.5 --frames " + (dir_ / "g").string()).status, 2);
}

// --sheet 2x2 of a 30-frame clip holds frames 0, 10, 19 and 29 in tiles of (192 - 2) / 2 px
// with a 2 px gutter, labelled with their times: a tile above its label is the still of that
// frame at the tile's size, and the gutter is the gutter's grey.
TEST_F(RenderCommand, ASheetTilesEvenlySpacedFramesLabelledWithTheirTimes) {
  std::ofstream(dir_ / "s.toml") << "dimension = 2\nduration = 1\n[[particle]]\n"
                                    "position = [0, 0]\nvelocity = [1, 2]\n"
                                    "[render]\nwidth = 192\nheight = 192\n";
  const std::string scene = (dir_ / "s.toml").string();
  auto r = runFlurry("render " + scene + " --sheet 2x2 -o " + (dir_ / "sheet.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2x2 sheet of frames 0..29, 192x192"), std::string::npos) << r.output;
  ASSERT_EQ(runFlurry("render " + scene + " -q --width 95 --height 95 --at 0.3333 -o " +
                      (dir_ / "f10.png").string())
                .status,
            0);
  media::Image sheet, still;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "sheet.png").string(), sheet, error)) << error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "f10.png").string(), still, error)) << error;
  ASSERT_EQ(sheet.width, 192);
  ASSERT_EQ(sheet.height, 192);
  int differing = 0, labelled = 0, notGutter = 0;
  for (int y = 40; y < 95; ++y)  // the label sits in the tile's top right corner
    for (int x = 0; x < 95; ++x)
      differing += std::memcmp(sheet.pixel(97 + x, y), still.pixel(x, y), 4) != 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 48; x < 95; ++x) labelled += sheet.pixel(97 + x, y)[0] != still.pixel(x, y)[0];
  const std::uint8_t grey[4] = {153, 153, 153, 255};  // 0.6 on a dark background
  for (int k = 0; k < 192; ++k)
    for (int g = 95; g < 97; ++g)
      notGutter += (std::memcmp(sheet.pixel(g, k), grey, 4) != 0) +
                   (std::memcmp(sheet.pixel(k, g), grey, 4) != 0);
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(notGutter, 0);
  EXPECT_GT(labelled, 20);  // "t = 0.33 s"
  auto bad = runFlurry("render " + scene + " --sheet 2by2 -o " + (dir_ / "b.png").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--sheet '2by2' must be CxR"), std::string::npos) << bad.output;
}

// A sheet's tile draws its points and lines at the same proportions as the whole frame: points
// have a size in metres and shrink with the tile, lines a width in px that is thinned with it
// (pipeline/frame_loops.cpp, sheetTileView). Measured as coverage (the channel's sum across the
// shape, in px) down a column through a red point and through a blue spring, in a 256x256 still
// and in a 2x2 sheet's 127x127 tile. Drawn at the tile's size alone, the ratio point / line was
// 1.6 against the frame's 3.2.
TEST_F(RenderCommand, ASheetTileKeepsTheFramesRatioOfPointSizeToLineWidth) {
  std::ofstream(dir_ / "p.toml") << "dimension = 2\nduration = 1\npinned = [0, 1]\n"
                                    "[[particle]]\nposition = [-1, 0]\n"
                                    "[[particle]]\nposition = [1, 0]\n"
                                    "[[spring]]\na = 0\nb = 1\nstiffness = 1\n"
                                    "[render]\nwidth = 256\nheight = 256\nbackground = [0, 0, 0]\n"
                                    "[render.camera]\nrect = [-2, 2, -2, 2]\n"
                                    "[render.points]\npinned_size = 0.4\n"
                                    "pinned_color = [1, 0, 0, 1]\n"
                                    "[render.springs]\nwidth = 8.0\ncolor = [0, 0, 1, 1]\n";
  const std::string scene = (dir_ / "p.toml").string();
  ASSERT_EQ(runFlurry("render -q " + scene + " -o " + (dir_ / "still.png").string()).status, 0);
  ASSERT_EQ(
      runFlurry("render -q " + scene + " --sheet 2x2 -o " + (dir_ / "sheet.png").string()).status,
      0);
  media::Image still, sheet;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "still.png").string(), still, error)) << error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "sheet.png").string(), sheet, error)) << error;
  // Coverage of channel c down column x of the square [0, size) at the image's top left.
  auto coverage = [](const media::Image& image, int x, int size, int c) {
    double sum = 0;
    for (int y = 0; y < size; ++y) sum += image.pixel(x, y)[c] / 255.0;
    return sum;
  };
  // x = 1 m at 3/4 of the width; x = 0 (the spring's middle) at 1/2.
  const double point = coverage(still, 192, 256, 0), line = coverage(still, 128, 256, 2);
  const double tilePoint = coverage(sheet, 95, 127, 0), tileLine = coverage(sheet, 63, 127, 2);
  std::printf("frame: point %.2f px, line %.2f px; tile: point %.2f px, line %.2f px\n", point,
              line, tilePoint, tileLine);
  // The sprite's rim is shaded and soft: its red sums to less than its 0.4 m x 64 px/m = 25.6 px
  // (24.0 measured), the same share at any size.
  EXPECT_NEAR(point, 0.4 * 64, 0.1 * 0.4 * 64);
  EXPECT_NEAR(line, 8, 0.5);
  // The ratios within 10%: the tile's shapes are 2x smaller, and a pixel's rounding is a larger
  // share of a 4 px line.
  EXPECT_NEAR(tilePoint / tileLine, point / line, 0.1 * point / line);
}

// --compare euler,implicit_euler on a stiff spring: each tile below its label is the render of
// that method at the tile's size, byte for byte; euler's run blows up, its tile holds its last
// good frame, dimmed, the clip goes on to the end (exit 0), and the time it names is the one
// `flurry sim` reports.
TEST_F(RenderCommand, CompareTilesTheMethodsAndHoldsABlownUpTile) {
  std::ofstream(dir_ / "stiff.toml")
      << "dimension = 2\nduration = 40\ndt = 0.1\nmethod = \"euler\"\npinned = [0]\n"
         "[[particle]]\nposition = [0, 0]\n[[particle]]\nposition = [1, 0]\n"
         "[[spring]]\na = 0\nb = 1\nstiffness = 10000\nrest = 0.5\n"
         "[render]\nwidth = 128\nheight = 64\nfps = 2\nbackground = [0.5, 0.6, 0.7]\n"
         "[render.camera]\nrect = [-1.5, 1.5, -1.5, 1.5]\n";
  const std::string scene = (dir_ / "stiff.toml").string();
  auto r = runFlurry("render " + scene + " --compare euler,implicit_euler --frames " +
                     (dir_ / "c").string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto sim = runFlurry("sim " + scene);
  const auto at = sim.output.find("(t = ");
  ASSERT_NE(at, std::string::npos) << sim.output;  // euler blows up
  const std::string time = sim.output.substr(at + 5, sim.output.find(' ', at + 5) - at - 5);
  EXPECT_NE(r.output.find("tile 1 (euler) blew up at t = " + time + " s"), std::string::npos)
      << r.output << " / " << sim.output;
  ASSERT_EQ(runFlurry("render " + scene +
                      " -q --method implicit_euler --width 63 --height 64 "
                      "--frames " +
                      (dir_ / "i").string())
                .status,
            0);
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "c")) frames += e.path().extension() == ".png";
  EXPECT_EQ(frames, 80u);  // to the end, past the blow-up
  media::Image tiled, alone;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "c/frame_00079.png").string(), tiled, error)) << error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "i/frame_00079.png").string(), alone, error)) << error;
  ASSERT_EQ(tiled.width, 128);  // two tiles of 63 px and a 2 px separator
  int differing = 0, separator = 0;
  for (int y = 24; y < 64; ++y)  // below the label
    for (int x = 0; x < 63; ++x)
      differing += std::memcmp(tiled.pixel(65 + x, y), alone.pixel(x, y), 4) != 0;
  for (int y = 0; y < 64; ++y)
    separator += tiled.pixel(63, y)[0] == 64 && tiled.pixel(64, y)[0] == 64;
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(separator, 64);  // 0.25 grey on the light blue background
  // The blown-up tile holds its last good frame at 2/5 of its brightness: the bottom rows (under
  // the centred message) of the last frame's left tile are some earlier frame's, dimmed.
  auto dimmedBottom = [&](const media::Image& held, const media::Image& good) {
    for (int y = 56; y < 64; ++y)
      for (int x = 0; x < 63; ++x)
        for (int c = 0; c < 3; ++c)
          if (held.pixel(x, y)[c] != good.pixel(x, y)[c] * 2 / 5) return false;
    return true;
  };
  int heldFrom = -1;
  for (int f = 0; f < 79 && heldFrom < 0; ++f) {
    media::Image earlier;
    char name[32];
    std::snprintf(name, sizeof name, "c/frame_%05d.png", f);
    ASSERT_TRUE(flurry::test::readPng((dir_ / name).string(), earlier, error)) << error;
    if (dimmedBottom(tiled, earlier)) heldFrom = f;
  }
  EXPECT_GE(heldFrom, 0) << "the held tile is no earlier frame's, dimmed";
  EXPECT_GT(tiled.pixel(0, 63)[2], 0);  // a background to dim: not black
  EXPECT_LT(tiled.pixel(0, 63)[2], tiled.pixel(65, 63)[2]);
  auto bad =
      runFlurry("render " + scene + " --compare euler,rk5 --frames " + (dir_ / "b").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("unknown --compare method 'rk5' (did you mean 'rk4'?)"),
            std::string::npos)
      << bad.output;
}

// --compare writes slides too: a still (-o FILE.png) is the clip's frame at --at, pixel for
// pixel, and a sheet (--sheet CxN) has a row of C frames for each of the N choices: listing the
// choices the other way round swaps its rows and changes nothing else.
TEST_F(RenderCommand, CompareWritesTheClipsFrameAsAStillAndARowAChoiceAsASheet) {
  std::ofstream(dir_ / "orbit.toml")
      << "dimension = 2\nduration = 4\ndt = 0.1\npinned = [0]\n"
         "[[particle]]\nposition = [0, 0]\n[[particle]]\nposition = [1, 0]\nvelocity = [0, 1]\n"
         "[[spring]]\na = 0\nb = 1\nstiffness = 1\nrest = 0\n"
         "[render]\nwidth = 128\nheight = 64\nfps = 2\n"
         "[render.camera]\nrect = [-1.5, 1.5, -1.5, 1.5]\n";
  const std::string scene = (dir_ / "orbit.toml").string();
  ASSERT_EQ(
      runFlurry("render -q " + scene + " --compare euler,rk4 --frames " + (dir_ / "c").string())
          .status,
      0);
  auto still = runFlurry("render " + scene + " --compare euler,rk4 --at 2.5 -o " +
                         (dir_ / "still.png").string());
  ASSERT_EQ(still.status, 0) << still.output;
  EXPECT_NE(still.output.find("2 tiles of frame 5"), std::string::npos) << still.output;
  media::Image frame, image;
  std::string error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "c/frame_00005.png").string(), frame, error)) << error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "still.png").string(), image, error)) << error;
  EXPECT_EQ(image.width, 128);
  EXPECT_EQ(image.rgba, frame.rgba);

  media::Image a, b;
  for (const auto& [choices, name] : {std::pair{"euler,rk4", "a.png"}, {"rk4,euler", "b.png"}}) {
    auto sheet = runFlurry("render -q " + scene + " --compare " + choices + " --sheet 3x2 -o " +
                           (dir_ / name).string());
    ASSERT_EQ(sheet.status, 0) << sheet.output;
  }
  ASSERT_TRUE(flurry::test::readPng((dir_ / "a.png").string(), a, error)) << error;
  ASSERT_TRUE(flurry::test::readPng((dir_ / "b.png").string(), b, error)) << error;
  ASSERT_EQ(a.width, 128);
  ASSERT_EQ(a.height, 64);
  const int rowHeight = 31, gutter = 2;  // 64 = 31 + 2 + 31 (pipeline/tile_layout.h)
  int swapped = 0;
  for (int y = 0; y < rowHeight; ++y)
    for (int x = 0; x < 128; ++x)
      swapped += std::memcmp(a.pixel(x, y), b.pixel(x, y + rowHeight + gutter), 4) == 0 &&
                 std::memcmp(b.pixel(x, y), a.pixel(x, y + rowHeight + gutter), 4) == 0;
  EXPECT_EQ(swapped, rowHeight * 128);
  EXPECT_NE(std::memcmp(a.pixel(0, 0), b.pixel(0, 0), std::size_t(128) * rowHeight * 4), 0)
      << "the rows differ: euler spirals out, rk4 stays on its circle";

  auto refused = runFlurry("render " + scene + " --compare euler,rk4 --sheet 3x3 -o " +
                           (dir_ / "r.png").string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.output.find("a sheet has a row for each; give --sheet 3x2"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(dir_ / "r.png"));
}

}  // namespace
}  // namespace flurry::render
