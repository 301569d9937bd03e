// media::VideoEncoder against FFmpeg's own decoders: what goes in comes back out, in the
// container, codec, size, frame count, rate and colour tags asked for.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include "media/video.h"
#include "media/yuv_dither.h"
#include "support/temp_dir.h"
#include "support/video_probe.h"

namespace flurry::media {
namespace {

namespace fs = std::filesystem;
using flurry::test::probeVideo;
using flurry::test::psnrRgb;

class Encoder : public flurry::test::TempDirTest {};

// Eight flat vertical colour bands, 40 px wide (even, so 4:2:0 chroma never straddles a band
// edge), scrolling 2 px a frame so the encoder has motion to predict.
Image colourBands(int width, int height, int frame) {
  static const std::uint8_t colours[8][3] = {{235, 235, 235}, {235, 235, 16}, {16, 235, 235},
                                             {16, 235, 16},   {235, 16, 235}, {235, 16, 16},
                                             {16, 16, 235},   {40, 40, 40}};
  Image image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* c = colours[((x + 2 * frame) / 40) % 8];
      std::uint8_t* p = image.pixel(x, y);
      p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
    }
  return image;
}

EncodeSettings settingsFor(int width, int height, double fps) {
  EncodeSettings s;
  s.inputWidth = width;
  s.inputHeight = height;
  s.fps = fps;
  return s;
}

bool encodeBands(const std::string& path, EncodeSettings s, int frames, std::string& error) {
  auto video = VideoEncoder::open(path, s, error);
  if (!video) return false;
  for (int k = 0; k < frames; ++k)
    if (Status written = video->write(colourBands(s.inputWidth, s.inputHeight, k)); !written) {
      error = written.error().message;
      return false;
    }
  if (Status finished = video->finish(path); !finished) {
    error = finished.error().message;
    return false;
  }
  return true;
}

TEST_F(Encoder, Mp4IsH264Yuv420pWithTheFramesRateAndColourTagsAsked) {
  const std::string path = (dir_ / "bands.mp4").string();
  std::string error;
  ASSERT_TRUE(encodeBands(path, settingsFor(320, 240, 30), 45, error)) << error;
  const auto info = probeVideo(path);
  ASSERT_TRUE(info.opened) << info.error;
  EXPECT_NE(info.container.find("mp4"), std::string::npos) << info.container;
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pixelFormat, "yuv420p");
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_EQ(info.frames, 45);  // fps x duration, exactly
  EXPECT_EQ(info.frameRate.num, 30);
  EXPECT_EQ(info.frameRate.den, 1);
  EXPECT_NEAR(info.streamDuration, 1.5, 1e-6);  // 45 frames of 1/30 s: to the time base
  EXPECT_EQ(info.primaries, AVCOL_PRI_BT709);
  EXPECT_EQ(info.transfer, AVCOL_TRC_BT709);
  EXPECT_EQ(info.matrix, AVCOL_SPC_BT709);
  EXPECT_EQ(info.range, AVCOL_RANGE_MPEG);
  // +faststart: the index (moov) precedes the media data (mdat), so browsers play it while
  // it downloads.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  ASSERT_NE(bytes.find("mdat"), std::string::npos);
  EXPECT_LT(bytes.find("moov"), bytes.find("mdat"));
}

// The bar: >= 35 dB at CRF 18 for a known pattern. Flat bands are the easy case for
// H.264; what the number checks is the colour path (BT.709 matrix both ways, limited range,
// no channel swap or row flip), where a mistake costs 10-20 dB.
TEST_F(Encoder, ColourBandsDecodeWithin35dBAtCrf18) {
  const std::string path = (dir_ / "bands.mp4").string();
  EncodeSettings s = settingsFor(320, 240, 30);
  s.crf = 18;
  std::string error;
  ASSERT_TRUE(encodeBands(path, s, 30, error)) << error;
  int k = 0;
  double worst = INFINITY;
  const auto info = probeVideo(path, [&](const Image& decoded) {
    worst = std::min(worst, psnrRgb(colourBands(320, 240, k++), decoded));
  });
  ASSERT_EQ(info.frames, 30);
  EXPECT_GE(worst, 35.0);
}

// x264 writes the options it ran with into the stream (an SEI message: "x264 - core N - ...
// options: ... psy=0 ... crf=19.0 ... aq=2:1.00"), so the test reads them from the file rather
// than trusting the dictionary handed to avcodec_open2 (an option it does not know is ignored).
std::string x264Options(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const auto at = bytes.find("options: ");
  if (at == std::string::npos) return "";
  return " " + bytes.substr(at + 9, bytes.find('\0', at) - at - 9) + " ";
}

// The final quality's x264 setting, chosen by SSIM against the frames (docs/performance.md,
// 2026-12-16): slow, tune ssim (psy-rd off, auto-variance AQ), CRF 19; --crf replaces the CRF
// and keeps the tune; draft keeps x264's psy-rd and variance AQ and drops its dead zone.
TEST_F(Encoder, FinalX264IsTunedForSsimAtCrf19AndCrfReplacesItsCrf) {
  const auto optionsFor = [&](Quality quality, int crf) {
    const std::string path = (dir_ / "bands.mp4").string();
    EncodeSettings s = settingsFor(64, 64, 30);
    s.quality = quality;
    s.crf = crf;
    std::string error;
    EXPECT_TRUE(encodeBands(path, s, 2, error)) << error;
    return x264Options(path);
  };
  const std::string chosen = optionsFor(Quality::Final, -1);
  EXPECT_NE(chosen.find(" psy=0 "), std::string::npos) << chosen;
  EXPECT_NE(chosen.find(" aq=2:1.00 "), std::string::npos) << chosen;
  EXPECT_NE(chosen.find(" crf=19.0 "), std::string::npos) << chosen;
  EXPECT_NE(chosen.find(" subme=8 "), std::string::npos) << chosen;  // preset slow's
  const std::string crf25 = optionsFor(Quality::Final, 25);
  EXPECT_NE(crf25.find(" crf=25.0 "), std::string::npos) << crf25;
  EXPECT_NE(crf25.find(" psy=0 "), std::string::npos) << crf25;
  const std::string draft = optionsFor(Quality::Draft, -1);
  EXPECT_NE(draft.find(" psy=1 "), std::string::npos) << draft;
  EXPECT_NE(draft.find(" aq=1:1.00 "), std::string::npos) << draft;
  EXPECT_NE(draft.find(" crf=23.0 "), std::string::npos) << draft;
  // No dead zone at draft, so that faint flakes keep their coefficients (issue 30).
  EXPECT_NE(draft.find(" deadzone=0,0 "), std::string::npos) << draft;
  EXPECT_EQ(chosen.find(" deadzone=0,0 "), std::string::npos) << chosen;
}

TEST_F(Encoder, WebmIsVp9) {
  const std::string path = (dir_ / "bands.webm").string();
  EncodeSettings s = settingsFor(160, 120, 24);
  s.quality = Quality::Draft;
  std::string error;
  ASSERT_TRUE(encodeBands(path, s, 24, error)) << error;
  const auto info = probeVideo(path);
  ASSERT_TRUE(info.opened) << info.error;
  EXPECT_NE(info.container.find("webm"), std::string::npos) << info.container;
  EXPECT_EQ(info.codec, "vp9");
  EXPECT_EQ(info.frames, 24);
  EXPECT_NEAR(info.streamDuration, 1.0, 0.002);  // WebM keeps milliseconds
}

TEST_F(Encoder, GifHasEveryFrameOnePaletteAndLoops) {
  const std::string path = (dir_ / "bands.gif").string();
  std::string error;
  ASSERT_TRUE(encodeBands(path, settingsFor(160, 120, 25), 20, error)) << error;
  double worst = INFINITY;
  int k = 0;
  const auto info = probeVideo(path, [&](const Image& decoded) {
    worst = std::min(worst, psnrRgb(colourBands(160, 120, k++), decoded));
  });
  ASSERT_TRUE(info.opened) << info.error;
  EXPECT_EQ(info.codec, "gif");
  EXPECT_EQ(info.frames, 20);
  // Eight colours fit a 256-colour palette: the bands come back all but exactly.
  EXPECT_GE(worst, 40.0);
  // The loop flag: the NETSCAPE2.0 application extension with loop count 0 (forever).
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const auto at = bytes.find("NETSCAPE2.0");
  ASSERT_NE(at, std::string::npos);
  ASSERT_GT(bytes.size(), at + 15);
  EXPECT_EQ(bytes[at + 11], 3);  // sub-block size
  EXPECT_EQ(bytes[at + 12], 1);  // loop sub-block id
  EXPECT_EQ(bytes[at + 13], 0);  // loop count, little-endian 16 bits: 0 = forever
  EXPECT_EQ(bytes[at + 14], 0);
}

TEST_F(Encoder, DraftHalvesTheSizeAndOddSizesRoundToEven) {
  const std::string path = (dir_ / "small.mp4").string();
  EncodeSettings s = settingsFor(322, 242, 30);
  s.quality = Quality::Draft;
  s.width = 161;  // the encoder rounds 4:2:0 sizes down to even
  s.height = 121;
  std::string error;
  ASSERT_TRUE(encodeBands(path, s, 3, error)) << error;
  const auto info = probeVideo(path);
  EXPECT_EQ(info.width, 160);
  EXPECT_EQ(info.height, 120);
}

// scenes/fireworks.toml's sky, the darkest and shallowest gradient of the demo scenes, as the
// renderer draws it (shaders/background.frag): top (0, 0, 0.02) to bottom (0.02, 0.02, 0.06),
// plus triangular noise of one 8-bit step the same in R, G and B, fixed from frame to frame.
// Sparks move through the left quarter so that the encoder has motion to code.
constexpr double kSkyTop[3] = {0.0, 0.0, 0.02}, kSkyBottom[3] = {0.02, 0.02, 0.06};

Image ditheredSky(int width, int height, int frame) {
  Image image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double up = 1.0 - double(y) / (height - 1), noise = triangularNoise(7, x, y);
      std::uint8_t* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c)
        p[c] = std::uint8_t(std::clamp(
            std::lround(255 * (kSkyBottom[c] + (kSkyTop[c] - kSkyBottom[c]) * up) + noise), 0L,
            255L));
      p[3] = 255;
    }
  for (int k = 0; k < 12; ++k) {
    const int cx = (37 * k + 5 * frame) % (width / 4), cy = (53 * k + 11 * frame) % height;
    for (int y = std::max(0, cy - 1); y <= std::min(height - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= cx + 1; ++x) std::fill_n(image.pixel(x, y), 3, 230);
  }
  return image;
}

// BT.709 luma in limited range, in 8-bit steps, of a colour in [0, 1].
double lumaSteps(const double (&c)[3]) {
  return 16 + 219 * (0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]);
}

// The longest run of equal luma down any column of the right three quarters, over all frames.
int longestFlatRun(const std::string& path, int& height) {
  int longest = 0;
  probeVideo(path, {}, [&](const flurry::test::Plane& y) {
    height = y.height;
    for (int x = y.width / 4; x < y.width; x += y.width / 16) {
      for (int row = 1, run = 1; row < y.height; ++row) {
        run = y.at(x, row) == y.at(x, row - 1) ? run + 1 : 1;
        longest = std::max(longest, run);
      }
    }
  });
  return longest;
}

// Gradients survive the encoder (issue 30). The sky's luma falls by dY = 4.7 steps from bottom
// to top, so undithered, or with the dither flattened by the encoder, it decodes as bands of
// H / dY rows: 153 at 720 rows, 77 at draft's 360 (measured before the YUV dither: runs of 160
// and 104). Dithered, a run is a stretch where the noise happened to agree, much shorter than a
// band (34 and 14 here; 26 and 30 on a 2 s fireworks clip). The bound, half a band, lies between
// the two: a step half a band tall on a dark sky is a band the eye sees. (The PNG test's kind of
// bound, from the noise's probabilities, does not carry over: what x264 leaves of the noise is not
// independent from pixel to pixel.)
TEST_F(Encoder, ADarkGradientDecodesWithoutBandsAtFinalAndDraft) {
  const double dY = lumaSteps(kSkyBottom) - lumaSteps(kSkyTop);
  for (Quality quality : {Quality::Final, Quality::Draft}) {
    const bool draft = quality == Quality::Draft;
    EncodeSettings s = settingsFor(1280, 720, 30);
    s.quality = quality;
    s.width = draft ? 640 : 0;  // as pipeline::openVideo halves a draft
    s.height = draft ? 360 : 0;
    const std::string path = (dir_ / "sky.mp4").string();
    std::string error;
    auto video = VideoEncoder::open(path, s, error);
    ASSERT_TRUE(video) << error;
    for (int k = 0; k < 30; ++k) ASSERT_TRUE(video->write(ditheredSky(1280, 720, k)));
    ASSERT_TRUE(video->finish(path));
    int height = 0;
    const int longest = longestFlatRun(path, height);
    ASSERT_EQ(height, draft ? 360 : 720);
    EXPECT_LT(longest, height / dY / 2)
        << (draft ? "draft" : "final") << ": a band of " << height / dY << " rows undithered";
  }
}

// The dither rounds without bias: a plane at 20.25 steps comes out at 20.25 on average, within
// 0.04, three standard errors of a mean of 64 x 64 samples that spread by 0.87 steps (the
// noise's 2 / sqrt(6) and the rounding's 1 / sqrt(12)); over the levels its amplitude reaches
// (18 to 22 for 2 steps); and with the same pattern every time.
TEST(YuvDither, RoundsWithoutBiasOverTheLevelsItsAmplitudeReaches) {
  const int n = 64;
  const std::vector<std::uint16_t> plane(n * n, std::uint16_t(20 * 256 + 64));
  std::vector<std::uint8_t> out(n * n), again(n * n);
  PlaneDither(0, n, n, 2.0).apply(plane.data(), n, out.data(), n);
  PlaneDither(0, n, n, 2.0).apply(plane.data(), n, again.data(), n);
  EXPECT_EQ(out, again);
  double sum = 0;
  for (std::uint8_t v : out) {
    sum += v;
    EXPECT_GE(v, 18);
    EXPECT_LE(v, 22);
  }
  EXPECT_NEAR(sum / (n * n), 20.25, 0.04);
}

// The messages and help texts read the container table; these are their words.
TEST(VideoContainers, ListsAndTheExtensionCheckReadTheTable) {
  EXPECT_EQ(videoExtensionList(),
            ".mp4 (H.264), .webm (VP9), .mov (ProRes 4444), .mkv (H.264 or VP9), .gif");
  EXPECT_EQ(videoExtensionList(" or "),
            ".mp4 (H.264), .webm (VP9), .mov (ProRes 4444), .mkv (H.264 or VP9) or .gif");
  EXPECT_EQ(videoExtensions(" or "), ".mp4, .webm, .mov, .mkv or .gif");
  EXPECT_EQ(videoCodecList(),
            "libx264 or libx265 (.mp4), libvpx-vp9 or libvpx (.webm), prores_ks (.mov), libx264 "
            "or libx265 or libvpx-vp9 or libvpx (.mkv), gif (.gif)");
  for (const VideoContainer& c : kVideoContainers) {
    const std::string name(c.name);
    EXPECT_EQ(containerFor("out/clip." + name), name);
    std::string upper = name;
    for (char& ch : upper) ch = char(std::toupper(static_cast<unsigned char>(ch)));
    EXPECT_EQ(containerFor("CLIP." + upper), name);
    ASSERT_FALSE(codecsFor(name).empty()) << name;
    EXPECT_EQ(codecsFor(name).front(), c.codecs[0]) << name;  // the default
  }
  EXPECT_EQ(containerFor("-"), "mkv");  // stdout
  EXPECT_EQ(containerFor("clip.avi"), "");
  EXPECT_EQ(containerFor("clip.png"), "");
  EXPECT_TRUE(codecsFor("avi").empty());
}

// docs/commands.md names each container: in `flurry render`'s synopsis, in the --codec row with
// its encoders, and with a paragraph of its own under **Formats.**.
TEST(VideoContainers, DocsCommandsNamesEachContainerAndItsCodecs) {
  std::ifstream in(std::string(FLURRY_SOURCE_DIR) + "/docs/commands.md");
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(docs.empty());
  std::string synopsis = "flurry render SCENE [-o FILE", codecRow = "| `--codec C` | ";
  for (std::size_t k = 0; k < kVideoContainers.size(); ++k) {
    const VideoContainer& c = kVideoContainers[k];
    const std::string ext = std::string(".").append(c.name);
    synopsis += ext + "|";
    std::string codecs;
    for (std::string_view codec : c.codecs)
      if (!codec.empty()) codecs += (codecs.empty() ? "`" : ", `") + std::string(codec) + "`";
    codecRow += (k ? "; " : "") + codecs + " (" + ext + ")";
    const std::string paragraph =
        "\n- `" + ext + "`: " + (c.stream.empty() ? "" : std::string(c.stream) + " (");
    EXPECT_NE(docs.find(paragraph), std::string::npos) << paragraph;
  }
  EXPECT_NE(docs.find(synopsis + ".png]"), std::string::npos) << synopsis;
  EXPECT_NE(docs.find(codecRow + " | by extension |"), std::string::npos) << codecRow;
}

TEST_F(Encoder, BadExtensionCodecOrPresetListsTheValidOnes) {
  std::string error;
  EXPECT_FALSE(VideoEncoder::open((dir_ / "clip.avi").string(), settingsFor(64, 64, 30), error));
  EXPECT_NE(error.find(".mp4 (H.264), .webm (VP9), .mov (ProRes 4444), .mkv (H.264 or VP9), .gif"),
            std::string::npos)
      << error;
  EncodeSettings s = settingsFor(64, 64, 30);
  s.codec = "libx264";
  EXPECT_FALSE(VideoEncoder::open((dir_ / "clip.webm").string(), s, error));
  EXPECT_NE(error.find("libvpx-vp9, libvpx"), std::string::npos) << error;
  s.codec = "";
  s.preset = "warp";
  EXPECT_FALSE(VideoEncoder::open((dir_ / "clip.mp4").string(), s, error));
  EXPECT_NE(error.find("veryfast"), std::string::npos) << error;
  EXPECT_TRUE(fs::is_empty(dir_));  // nothing opened, nothing left
}

TEST_F(Encoder, AFrameOfAnotherSizeIsAnErrorAndNothingIsLeft) {
  const std::string path = (dir_ / "clip.mp4").string();
  std::string error;
  {
    auto video = VideoEncoder::open(path, settingsFor(64, 64, 30), error);
    ASSERT_TRUE(video) << error;
    ASSERT_TRUE(video->write(colourBands(64, 64, 0)));
    const Status wrongSize = video->write(colourBands(32, 64, 1));
    ASSERT_FALSE(wrongSize);
    error = wrongSize.error().message;
    EXPECT_NE(error.find("32x64"), std::string::npos) << error;
  }  // abandoned: the temporary goes
  EXPECT_TRUE(fs::is_empty(dir_));
}

// Nice values of this process's threads by thread id, from /proc/self/task/ID/stat (field 19;
// the fields are counted after the command name's closing parenthesis, which may hold spaces).
std::map<int, int> threadNiceValues() {
  std::map<int, int> nice;
  for (const auto& task : fs::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "stat");
    const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 1));
    std::string field;
    for (int k = 3; k <= 19 && fields >> field; ++k)
      if (k == 19) nice[std::stoi(task.path().filename().string())] = std::stoi(field);
  }
  return nice;
}

TEST_F(Encoder, ThreadNiceMakesTheEncodersThreadsNicerNotTheCallerAndNotTheBits) {
  const auto before = threadNiceValues();
  const int self = before.at(int(gettid()));
  EncodeSettings s = settingsFor(320, 240, 30);
  s.threadNice = 3;
  std::string error;
  const std::string nicer = (dir_ / "nicer.mp4").string(), plain = (dir_ / "plain.mp4").string();
  auto video = VideoEncoder::open(nicer, s, error);
  ASSERT_TRUE(video) << error;
  const auto during = threadNiceValues();
  EXPECT_EQ(during.at(int(gettid())), self);  // the caller keeps its own
  int started = 0;
  for (const auto& [id, nice] : during) {
    if (before.count(id)) continue;
    ++started;
    EXPECT_EQ(nice, std::min(19, self + 3)) << "thread " << id;
  }
  // x264 starts frame and lookahead threads on a machine with more than one core.
  if (std::thread::hardware_concurrency() > 1) {
    EXPECT_GT(started, 0);
  }
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(video->write(colourBands(320, 240, k)));
  ASSERT_TRUE(video->finish(nicer));
  video.reset();
  s.threadNice = 0;
  ASSERT_TRUE(encodeBands(plain, s, 20, error)) << error;
  std::ifstream a(nicer, std::ios::binary), b(plain, std::ios::binary);
  const std::string bytesA((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string bytesB((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(bytesA.empty());
  EXPECT_TRUE(bytesA == bytesB) << "the nice value changed the encoded bytes";
}

}  // namespace
}  // namespace flurry::media
