// Outputs for compositing and piping (issue 31): alpha through VP9/WebM and ProRes 4444/MOV,
// Matroska for any codec, `-o -` to stdout, and `flurry render --transparent` end to end, each
// checked by decoding what was written (tests/support/video_probe.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "media/image.h"
#include "media/video.h"
#include "support/read_png.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"
#include "support/video_probe.h"

namespace flurry::media {
namespace {

namespace fs = std::filesystem;
using flurry::test::probeVideo;
using flurry::test::runFlurry;
using flurry::test::runShell;

// A transparent frame (0, 0, 0, 0) with an opaque orange square (alpha 255) and a half-covered
// cyan one (alpha 128), 32 px each at 16-px-aligned places so that no 4:2:0 block or VP9 4x4
// transform straddles an edge of the square's centre region.
Image alphaSquares(int width, int height) {
  Image image(width, height);
  std::fill(image.rgba.begin(), image.rgba.end(), std::uint8_t(0));
  const auto square = [&](int x0, int y0, std::array<std::uint8_t, 4> c) {
    for (int y = y0; y < y0 + 32; ++y)
      for (int x = x0; x < x0 + 32; ++x) std::copy(c.begin(), c.end(), image.pixel(x, y));
  };
  square(32, 32, {240, 140, 20, 255});
  square(96, 32, {20, 200, 220, 128});
  return image;
}

std::string encodeSquares(const std::string& path, const std::string& codec, int frames,
                          bool alpha = true) {
  EncodeSettings s;
  s.inputWidth = 160, s.inputHeight = 96, s.fps = 30, s.codec = codec, s.alpha = alpha;
  std::string error;
  auto video = VideoEncoder::open(path, s, error);
  if (!video) return error;
  for (int k = 0; k < frames; ++k)
    if (Status ok = video->write(alphaSquares(160, 96)); !ok) return ok.error().message;
  if (Status ok = video->finish(path); !ok) return ok.error().message;
  return "";
}

class AlphaVideo : public flurry::test::TempDirTest {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // The decoded alpha at the transparent corner, the opaque square's and the half square's
  // centres, over every frame: the largest, smallest and largest distance from 128.
  struct Alphas {
    int background = 0, opaque = 255, halfError = 0;
  };
  Alphas decodeAlphas(const std::string& file, test::VideoInfo& info) const {
    Alphas a;
    info = probeVideo(file, [&](const Image& f) {
      a.background = std::max(a.background, int(f.pixel(4, 4)[3]));
      a.opaque = std::min(a.opaque, int(f.pixel(48, 48)[3]));
      a.halfError = std::max(a.halfError, std::abs(int(f.pixel(112, 48)[3]) - 128));
    });
    return a;
  }
};

// Each encoder that keeps alpha, decoded: the background and the opaque square are flat 0 and
// 255, coded exactly by both; the half square's 128 within a tolerance each.
// - VP9 (.webm) keeps alpha as a second stream beside each frame; decoded with libvpx it comes
//   back as yuva420p. 4 steps allow the quantiser's error at CRF 30 on a flat 128 (measured: 0).
// - ProRes 4444 (.mov): prores_ks writes yuva444p10le, FFmpeg's decoder gives it back at 12
//   bits. Its alpha is lossless; 1 step for the roundings 8 -> 10 bits (swscale) and 12 -> 8
//   bits (the probe's conversion).
TEST_F(AlphaVideo, WebmVp9AndMovProRes4444KeepTheFramesAlpha) {
  const struct {
    const char *file, *container, *codec, *decoded;
    int halfTolerance;
  } outputs[] = {{"a.webm", "matroska,webm", "vp9", "yuva420p", 4},
                 {"a.mov", "mov,mp4,m4a,3gp,3g2,mj2", "prores", "yuva444p12le", 1}};
  for (const auto& o : outputs) {
    ASSERT_EQ(encodeSquares(path(o.file), "", 12), "") << o.file;
    test::VideoInfo info;
    const Alphas a = decodeAlphas(path(o.file), info);
    ASSERT_TRUE(info.opened) << info.error;
    EXPECT_EQ(info.container, o.container);
    EXPECT_EQ(info.codec, o.codec);
    EXPECT_EQ(info.decodedFormat, o.decoded);
    EXPECT_EQ(info.frames, 12) << o.file;
    EXPECT_EQ(a.background, 0) << o.file;
    EXPECT_EQ(a.opaque, 255) << o.file;
    EXPECT_LE(a.halfError, o.halfTolerance) << o.file;
  }
}

// Without alpha, .mov is ProRes 4444 with no alpha plane; --crf is refused.
TEST_F(AlphaVideo, MovWithoutAlphaIsYuv444) {
  ASSERT_EQ(encodeSquares(path("o.mov"), "", 3, false), "");
  const auto info = probeVideo(path("o.mov"));
  EXPECT_EQ(info.decodedFormat, "yuv444p12le");
  EXPECT_EQ(info.frames, 3);
  EncodeSettings s;
  s.inputWidth = 64, s.inputHeight = 64, s.crf = 20;  // x264's and VP9's options: not ProRes'
  std::string error;
  EXPECT_FALSE(VideoEncoder::open(path("c.mov"), s, error));
  EXPECT_EQ(error,
            "--crf and --preset do not apply to ProRes (.mov): profile 4444 at its own "
            "quantiser");
}

// Matroska takes each codec of .mp4 and .webm; with alpha its default is VP9.
TEST_F(AlphaVideo, MkvTakesTheCodecsOfMp4AndWebm) {
  for (const char* codec : {"libx264", "libx265", "libvpx-vp9", "libvpx"}) {
    const std::string file = path(std::string(codec) + ".mkv");
    ASSERT_EQ(encodeSquares(file, codec, 5, false), "") << codec;
    const auto info = probeVideo(file);
    EXPECT_EQ(info.container, "matroska,webm") << codec;
    EXPECT_EQ(info.frames, 5) << codec;
  }
  test::VideoInfo info;
  const Alphas a = decodeAlphas(path("libvpx-vp9.mkv"), info);
  EXPECT_EQ(a.background, 255);  // no alpha asked: the black background comes back opaque
  EXPECT_EQ(a.opaque, 255);
  ASSERT_EQ(encodeSquares(path("alpha.mkv"), "", 4), "");
  const Alphas b = decodeAlphas(path("alpha.mkv"), info);
  EXPECT_EQ(info.codec, "vp9");
  EXPECT_EQ(info.decodedFormat, "yuva420p");
  EXPECT_EQ(b.background, 0);
}

// Alpha asked of an output without it is refused, with the outputs that carry it, and nothing
// is left behind.
TEST_F(AlphaVideo, AlphaIntoAnOutputWithoutItIsRefusedWithTheList) {
  for (auto [file, codec] :
       {std::pair{"a.mp4", ""}, {"a.gif", ""}, {"a.mkv", "libx264"}, {"a.webm", "libvpx"}}) {
    const std::string error = encodeSquares(path(file), codec, 1);
    EXPECT_NE(error.find("has no alpha; --transparent needs .webm (VP9), .mov (ProRes 4444), "
                         ".mkv or -o - (VP9), or PNG"),
              std::string::npos)
        << file << ": " << error;
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

// ---- flurry render --transparent and -o - ----

const std::string kScene = std::string(FLURRY_SOURCE_DIR) + "/scenes/demo_burst.toml";
const std::string kSmall = " --width 320 --height 180 ";

class TransparentRender : public AlphaVideo {
 protected:
  // demo_burst with a black background and no collider (whose scenery would be drawn under the
  // particles), in blend mode `blend` ("bloom": additive with a strong bloom): its ordinary
  // render is the transparent one over black.
  std::string blackScene(const std::string& variant) const {
    const bool bloom = variant == "bloom";
    const std::string blend = bloom ? "additive" : variant;
    std::ifstream in(kScene);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text = std::regex_replace(text, std::regex(R"(\[\[collider\]\][^\[]*)"), "");
    text = std::regex_replace(text, std::regex(R"(background_(top|bottom) = \[[^\]]*\])"),
                              "background_$1 = [0, 0, 0]");
    text =
        std::regex_replace(text, std::regex(R"(blend = "additive")"), "blend = \"" + blend + "\"");
    if (bloom) text += "\n[render.bloom]\nstrength = 4.0\nthreshold = 0.2\n";
    const std::string file = path("black_" + variant + ".toml");
    std::ofstream(file) << text;
    return file;
  }
  static Image readPng(const std::string& file) {
    Image image;
    std::string error;
    EXPECT_TRUE(test::readPng(file, image, error)) << error;
    return image;
  }
};

// The transparent still over black is the ordinary still of the same scene on a black
// background: the colour GL leaves is premultiplied, and the straight colour written is
// round(c 255 / a), which gives c back to within 1 step (the division's rounding is at most half
// a step of the straight value, a / 510 <= 0.5 of the premultiplied one, plus the final
// rounding). Both blend modes, and bloom: additive light and glow pile more colour than
// coverage, where the alpha is the brightest channel. The background is alpha 0, and there are
// particles.
TEST_F(TransparentRender, AStillOverBlackIsTheOpaqueRenderOnBlack) {
  for (const std::string blend : {"additive", "alpha", "bloom"}) {
    const std::string scene = blackScene(blend);
    const std::string args = "render " + scene + kSmall + "--at 1 -q -o ";
    ASSERT_EQ(runFlurry(args + path("t.png") + " --transparent").status, 0);
    ASSERT_EQ(runFlurry(args + path("o.png")).status, 0);
    const Image t = readPng(path("t.png")), o = readPng(path("o.png"));
    int worst = 0, transparent = 0, covered = 0;
    for (std::size_t i = 0; i < t.rgba.size(); i += 4) {
      const int a = t.rgba[i + 3];
      transparent += a == 0;
      covered += a > 0;
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs((t.rgba[i + c] * a + 127) / 255 - int(o.rgba[i + c])));
      EXPECT_EQ(o.rgba[i + 3], 255);
    }
    EXPECT_LE(worst, 1) << blend;
    EXPECT_EQ(t.pixel(0, 0)[3], 0) << blend;
    EXPECT_GT(transparent, int(t.rgba.size() / 8)) << blend;  // half the frame, at least, is sky
    EXPECT_GT(covered, 500) << blend;                         // 4,096 particles
  }
}

// Each video output that keeps alpha, decoded: a pixel format with alpha, the frame count, the
// background at alpha 0 and the most covered pixel of the PNG frame (written in the same run)
// covered in the video too. Tolerances: the background is flat 0 (exact, as above); the covered
// pixel only > 0, since VP9's 4:2:0 alpha plane is lossy on a single bright pixel.
TEST_F(TransparentRender, WebmMovAndAPipeCarryTheAlpha) {
  const std::string base = "render " + kScene + kSmall + "--duration 0.5 -q --transparent ";
  ASSERT_EQ(runFlurry(base + "--frames " + path("f") + " -o " + path("c.webm")).status, 0);
  ASSERT_EQ(runFlurry(base + "-o " + path("c.mov")).status, 0);
  const auto r = runShell(std::string(FLURRY_BINARY) + " " + base + "-o - 2>" + path("err") +
                          " | cat > " + path("pipe.mkv"));
  ASSERT_EQ(r.status, 0);
  const Image png = readPng(path("f/frame_00014.png"));
  int best = 0;
  for (int i = 0; i < png.width * png.height; ++i)
    if (png.rgba[4 * i + 3] > png.rgba[4 * best + 3]) best = i;
  ASSERT_GT(png.rgba[4 * best + 3], 128);
  const int bx = best % png.width, by = best / png.width;
  for (auto [file, format] :
       {std::pair{"c.webm", "yuva420p"}, {"c.mov", "yuva444p12le"}, {"pipe.mkv", "yuva420p"}}) {
    int background = 0, particle = 0, k = 0;
    const auto info = probeVideo(path(file), [&](const Image& f) {
      background = std::max(background, int(f.pixel(0, 0)[3]));
      if (k++ == 14) particle = f.pixel(bx, by)[3];
    });
    EXPECT_EQ(info.decodedFormat, format) << file;
    EXPECT_EQ(info.frames, 15) << file;
    EXPECT_EQ(background, 0) << file;
    EXPECT_GT(particle, 0) << file;
  }
}

// A draft --transparent video is drawn at the draft size, as its still is, not halved by the
// encoder (whose averaging of straight colours with the transparent black would darken a
// sub-pixel particle's colour as well as thin its alpha). The ProRes frame's alpha is the
// still's to within 2 steps (10-bit coding and the roundings); drawn at full size and halved by
// the encoder, a particle pixel's differed by 90 steps (measured).
TEST_F(TransparentRender, ADraftVideosAlphaIsItsStills) {
  // The scene's own size, 320x180, halved by draft (an explicit --width/--height is not).
  std::ifstream in(kScene);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text = std::regex_replace(text, std::regex(R"(\[render\]\n)"),
                            "[render]\nwidth = 320\nheight = 180\n");
  std::ofstream(path("small.toml")) << text;
  const std::string base = "render " + path("small.toml") + " --quality draft -q --transparent ";
  ASSERT_EQ(runFlurry(base + "--duration 0.5 -o " + path("d.mov")).status, 0);
  ASSERT_EQ(runFlurry(base + "--duration 0.5 --at 0.4667 -o " + path("d.png")).status, 0);
  const Image still = readPng(path("d.png"));
  int worst = 0, k = 0;
  const auto info = probeVideo(path("d.mov"), [&](const Image& f) {
    if (k++ != 14) return;
    for (std::size_t i = 3; i < f.rgba.size(); i += 4)
      worst = std::max(worst, std::abs(int(f.rgba[i]) - int(still.rgba[i])));
  });
  EXPECT_EQ(info.width, 160);
  EXPECT_EQ(info.frames, 15);
  EXPECT_LE(worst, 2);
}

// -o - writes Matroska to stdout and nothing else there: no file, no temporary; the summary
// goes to stderr, naming stdout.
TEST_F(TransparentRender, StdoutGetsOnlyTheMatroskaStream) {
  const auto r = runShell("cd " + dir_.string() + " && " + FLURRY_BINARY + " render " + kScene +
                          kSmall + "--duration 0.2 -o - 2>err > out.mkv");
  ASSERT_EQ(r.status, 0);
  std::ifstream in(path("out.mkv"), std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "\x1a\x45\xdf\xa3");  // EBML: the stream starts at byte 0
  const auto info = probeVideo(path("out.mkv"));
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.frames, 6);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"err", "out.mkv"}));
  std::ifstream log(path("err"));
  const std::string err((std::istreambuf_iterator<char>(log)), {});
  EXPECT_NE(err.find("stdout (Matroska): 6 frames (0.20 s at 30 fps), 320x180 libx264"),
            std::string::npos)
      << err;
}

// The overlays are drawn after the read-back, with their coverage in the alpha: a plot's box (85%
// black) and a --title box show on a transparent frame. The plot golden's scene has two charts
// in the right-hand corners; its pixel (300, 10) is inside the top one's box, (2, 90) is sky.
TEST_F(TransparentRender, PlotsAndTitlesShowOnATransparentFrame) {
  const std::string scene = std::string(FLURRY_SOURCE_DIR) + "/tests/render/scenes/plot.toml";
  ASSERT_EQ(runFlurry("render " + scene + kSmall + "--at 2.5 -q --transparent --title T -o " +
                      path("p.png"))
                .status,
            0);
  const Image image = readPng(path("p.png"));
  EXPECT_EQ(image.pixel(2, 90)[3], 0);
  EXPECT_GE(image.pixel(300, 10)[3], 216);  // the box's 0.85 of 255, less a step of rounding
  EXPECT_GE(image.pixel(160, 4)[3], 139);   // the title's box, 0.55 of 255, less a step
}

// method = "auto" through a pipe: the choice is made and not cached (there is no output file
// to put "FILE.method.json" beside; it was "-.method.json" in the working folder).
TEST_F(TransparentRender, AnAutoMethodThroughAPipeLeavesNoCacheFile) {
  std::ofstream(path("s.toml")) << "dimension = 2\nduration = 1.0\ndt = 0.5\nmethod = \"auto\"\n"
                                   "tolerance = 1e-3\n[[particle]]\nposition = [-2, 0]\n"
                                   "velocity = [0, 3]\nmass = 1\n";
  const auto r = runShell("cd " + dir_.string() + " && " + FLURRY_BINARY +
                          " render s.toml --width 64 --height 64 --duration 0.2 -q -o - 2>err "
                          "> o.mkv");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(probeVideo(path("o.mkv")).frames, 6);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"err", "o.mkv", "s.toml"}));
}

// --transparent where the alpha would be lost is refused before anything is simulated, saying
// which outputs carry alpha; with no -o the default output is .webm, which does.
TEST_F(TransparentRender, OutputsWithoutAlphaAreRefused) {
  const std::string base = "render " + kScene + kSmall + "--duration 0.2 -q --transparent ";
  auto r = runFlurry(base + "-o " + path("c.mp4"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("c.mp4: libx264 has no alpha; --transparent needs .webm (VP9), .mov "
                          "(ProRes 4444), .mkv or -o - (VP9), or PNG"),
            std::string::npos)
      << r.output;
  r = runFlurry(base + "-o - --codec libx264");
  EXPECT_NE(r.output.find("-o - (Matroska): libx264 has no alpha"), std::string::npos) << r.output;
  r = runFlurry(base + "-o " + path("s.png") + " --sheet 2x2");
  EXPECT_NE(r.output.find("--transparent is for a clip, a still or --frames, not --sheet or "
                          "--compare"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::is_empty(dir_));
  r = runFlurry(base, "cd " + dir_.string() + " &&");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(probeVideo(path("out/demo_burst.webm")).decodedFormat, "yuva420p");
}

}  // namespace
}  // namespace flurry::media
