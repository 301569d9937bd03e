// Image comparison (`flurry compare` and its library), idiff conventions.
#include "media/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <tuple>
#include <vector>

#include "media/image.h"
#include "support/read_png.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"

namespace flurry::media {
namespace {

namespace fs = std::filesystem;
using flurry::test::runFlurry;

// A busy test card: gradients in every channel.
Image testCard(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = std::uint8_t(x * 255 / w);
      p[1] = std::uint8_t(y * 255 / h);
      p[2] = std::uint8_t((x + y) % 200 + 20);
      p[3] = 255;
    }
  return img;
}

class Compare : public flurry::test::TempDirTest {
 protected:
  std::string save(const Image& img, const std::string& name) {
    std::string error;
    const Status written = writePng(img, (dir_ / name).string());
    EXPECT_TRUE(written) << written.error().message;
    return (dir_ / name).string();
  }
};

TEST_F(Compare, IdenticalImagesPass) {
  Image a = testCard(160, 120);
  CompareResult r = compareImages(a, a, {});
  EXPECT_EQ(r.verdict, Verdict::Pass);
  EXPECT_EQ(r.maxError, 0);
  EXPECT_TRUE(std::isinf(r.psnr));
  EXPECT_EQ(runFlurry("compare " + save(a, "a.png") + " " + save(a, "a2.png")).status, 0);
}

TEST_F(Compare, OneStepChangePassesWithTheDefaults) {
  Image a = testCard(160, 120), b = a;
  for (std::size_t i = 0; i < b.rgba.size(); i += 4)
    b.rgba[i] = std::uint8_t(b.rgba[i] ^ 1);  // +-1
  CompareResult r = compareImages(a, b, {});
  EXPECT_EQ(r.verdict, Verdict::Pass);
  EXPECT_NEAR(r.maxError, 1.0 / 255, 1e-12);
  // Both opaque, so over R, G, B as ImageMagick: 1/255 in one of three channels everywhere,
  // RMS = (1/255)/sqrt(3), PSNR = 20 log10(255 sqrt(3)) = 52.92 dB (over RGBA it read 54.15).
  EXPECT_EQ(r.statChannels, 3);
  EXPECT_NEAR(r.psnr, 20 * std::log10(255 * std::sqrt(3.0)), 1e-6);
  // A translucent pixel: the alpha channel counts, over four channels.
  Image c = a, d = b;
  c.rgba[3] = d.rgba[3] = 128;
  CompareResult withAlpha = compareImages(c, d, {});
  EXPECT_EQ(withAlpha.statChannels, 4);
  EXPECT_NEAR(withAlpha.psnr, 20 * std::log10(510.0), 1e-6);
  EXPECT_EQ(runFlurry("compare " + save(a, "a.png") + " " + save(b, "b.png")).status, 0);
}

TEST_F(Compare, FiveByFiveRedSquareFailsAtAnySize) {
  for (auto [w, h] : {std::pair{160, 120}, std::pair{1280, 720}}) {
    Image a = testCard(w, h), b = a;
    for (int y = 40; y < 45; ++y)
      for (int x = 70; x < 75; ++x) {
        std::uint8_t* p = b.pixel(x, y);
        p[0] = 255, p[1] = 0, p[2] = 0;
      }
    CompareResult r = compareImages(a, b, {});
    EXPECT_EQ(r.verdict, Verdict::Fail) << w << "x" << h;
    EXPECT_EQ(r.failPixels, 25);
    const std::string pa = save(a, "a.png"), pb = save(b, "b.png");
    auto run = runFlurry("compare " + pa + " " + pb + " --diff " + (dir_ / "d.png").string());
    EXPECT_EQ(run.status, 2) << run.output;
    Image diff;
    std::string error;
    ASSERT_TRUE(flurry::test::readPng((dir_ / "d.png").string(), diff, error)) << error;
    EXPECT_GT(diff.pixel(72, 42)[0], 200);  // the heat map shows the square
    EXPECT_EQ(diff.pixel(10, 10)[0], 0);    // and nothing elsewhere
  }
}

TEST_F(Compare, ThresholdsAndPercentagesDecideTheVerdict) {
  Image a = testCard(100, 100), b = a;
  for (int x = 0; x < 100; ++x)
    b.pixel(x, 0)[1] = std::uint8_t(b.pixel(x, 0)[1] + 5);  // 1% of pixels, 5 steps
  CompareThresholds t;
  t.warn = 0.01;  // 5/255 = 0.0196 > warn
  t.fail = 0.05;
  EXPECT_EQ(compareImages(a, b, t).verdict, Verdict::Warning);
  t.warnPercent = 2;  // 1% above warn is allowed now
  EXPECT_EQ(compareImages(a, b, t).verdict, Verdict::Pass);
  t.fail = 0.01;
  EXPECT_EQ(compareImages(a, b, t).verdict, Verdict::Fail);
  t.failPercent = 1.5;
  EXPECT_EQ(compareImages(a, b, t).verdict, Verdict::Pass);
  t.hardFail = 0.015;
  EXPECT_EQ(compareImages(a, b, t).verdict, Verdict::Fail);
  const std::string pa = save(a, "a.png"), pb = save(b, "b.png");
  EXPECT_EQ(runFlurry("compare " + pa + " " + pb).status, 1);  // warning with the defaults
  EXPECT_EQ(runFlurry("compare " + pa + " " + pb + " --warnpercent 5").status, 0);
  EXPECT_EQ(runFlurry("compare " + pa + " " + pb + " --fail 0.01").status, 2);
}

TEST_F(Compare, SizesDifferExitsThreeAndUnreadableFour) {
  const std::string a = save(testCard(16, 16), "a.png"), b = save(testCard(16, 17), "b.png");
  EXPECT_EQ(runFlurry("compare " + a + " " + b).status, 3);
  EXPECT_EQ(runFlurry("compare " + a + " " + (dir_ / "missing.png").string()).status, 4);
  std::ofstream(dir_ / "fake.png") << "this is not a PNG";
  auto r = runFlurry("compare " + a + " " + (dir_ / "fake.png").string());
  EXPECT_EQ(r.status, 4);
  EXPECT_NE(r.output.find("not a readable image"), std::string::npos) << r.output;
}

// A 16x16 PNG whose header is rewritten to declare w x h (stb does not check the CRC): the
// size is refused from the header, before anything of that size is allocated.
TEST_F(Compare, ADeclaredSizeTheFileCannotHoldIsRefusedFromTheHeader) {
  const std::string a = save(testCard(16, 16), "a.png");
  for (auto [w, h, says] : {std::tuple{16000u, 16000u, "more than its"},
                            std::tuple{20000u, 20000u, "more than flurry reads"}}) {
    std::fstream f(a, std::ios::in | std::ios::out | std::ios::binary);
    const unsigned char size[8] = {
        std::uint8_t(w >> 24), std::uint8_t(w >> 16), std::uint8_t(w >> 8), std::uint8_t(w),
        std::uint8_t(h >> 24), std::uint8_t(h >> 16), std::uint8_t(h >> 8), std::uint8_t(h)};
    f.seekp(16);  // IHDR's width and height, big-endian
    f.write(reinterpret_cast<const char*>(size), 8);
    f.close();
    auto r = runFlurry("compare " + a + " " + a);
    EXPECT_EQ(r.status, 4) << r.output;
    EXPECT_NE(r.output.find("declares " + std::to_string(w) + "x"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
  }
}

TEST_F(Compare, AnUnwritableDiffIsBadInputNotAnUnreadableImage) {
  const std::string a = save(testCard(16, 16), "a.png");
  auto r = runFlurry("compare " + a + " " + a + " --diff /proc/flurry-no/diff.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("choose a writable path for --diff"), std::string::npos) << r.output;
}

TEST_F(Compare, TheOutputSaysWhichChannelsTheStatisticsCover) {
  const std::string a = save(testCard(16, 16), "a.png");
  EXPECT_NE(runFlurry("compare " + a + " " + a).output.find("(over R, G, B: both opaque)"),
            std::string::npos);
  EXPECT_NE(runFlurry("compare --json " + a + " " + a).output.find("\"stats_over\": \"RGB\""),
            std::string::npos);
}

// The bytes of a file of the fuzz corpus (fuzz/corpus/).
std::vector<std::uint8_t> corpusFile(const std::string& name) {
  std::ifstream in(std::string(FLURRY_SOURCE_DIR) + "/fuzz/corpus/" + name, std::ios::binary);
  EXPECT_TRUE(in) << name;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// compare reads PNG only. stb_image's JPEG decoder wrote past a Huffman table on the fuzz
// finding crash-jpeg-huffman-overflow (UBSan, index 257 of 257), so no JPEG is decoded at all,
// a valid one neither; both are refused as unreadable with the input's name.
TEST(ImageReader, DecodesPngAndRefusesJpeg) {
  Image image;
  std::string error;
  const std::vector<std::uint8_t> png = corpusFile("png/rgba_4x4.png");
  ASSERT_TRUE(flurry::test::decodePng(png.data(), png.size(), "rgba_4x4.png", image, error))
      << error;
  ASSERT_EQ(image.width, 4);
  ASSERT_EQ(image.height, 4);
  const std::uint8_t* p = image.pixel(1, 2);  // written as (60 x, 60 y, 128, 255 - 10 x y)
  EXPECT_EQ(std::vector<int>(p, p + 4), (std::vector<int>{60, 120, 128, 235}));
  for (const std::string name : {"png/tiny.jpg", "png/crash-jpeg-huffman-overflow"}) {
    const std::vector<std::uint8_t> bytes = corpusFile(name);
    EXPECT_FALSE(flurry::test::decodePng(bytes.data(), bytes.size(), name, image, error)) << name;
    EXPECT_EQ(error.rfind(name + ": not a readable image", 0), 0u) << error;
  }
}

// An empty IDAT chunk is legal PNG. stb_image copied one that came before any image data into
// its unallocated buffer, memcpy(NULL, p, 0) (UBSan, fuzz finding crash-png-empty-idat, which
// the fuzz lane replays), so the reader drops empty IDATs: the image must come out the same,
// and the reproducer, which is no image, refused with its name.
TEST(ImageReader, EmptyIdatChunksChangeNothing) {
  const std::vector<std::uint8_t> png = corpusFile("png/rgba_4x4.png");
  const std::uint8_t emptyIdat[12] = {0, 0, 0, 0, 'I', 'D', 'A', 'T', 0x35, 0xaf, 0x06, 0x1e};
  const auto idat = png.begin() + 33, iend = png.end() - 12;  // after the signature and IHDR
  std::vector<std::uint8_t> padded(png.begin(), idat);
  padded.insert(padded.end(), emptyIdat, emptyIdat + 12);
  padded.insert(padded.end(), idat, iend);
  padded.insert(padded.end(), emptyIdat, emptyIdat + 12);
  padded.insert(padded.end(), iend, png.end());
  Image plain, withEmpty;
  std::string error;
  ASSERT_TRUE(flurry::test::decodePng(png.data(), png.size(), "plain", plain, error)) << error;
  ASSERT_TRUE(flurry::test::decodePng(padded.data(), padded.size(), "padded", withEmpty, error))
      << error;
  EXPECT_EQ(withEmpty.width, 4);
  EXPECT_EQ(withEmpty.rgba, plain.rgba);
  // The second reproducer ends in an empty IDAT whose CRC is cut off (CI fuzz lane, session 9):
  // the sanitizer lane fails here if such a chunk reaches stb_image.
  for (const char* name : {"png/crash-png-empty-idat", "png/crash-png-empty-idat-cut-crc"}) {
    const std::vector<std::uint8_t> crash = corpusFile(name);
    EXPECT_FALSE(flurry::test::decodePng(crash.data(), crash.size(), "crash", withEmpty, error))
        << name;
    EXPECT_EQ(error.rfind("crash: not a readable image", 0), 0u) << error;
  }
}

// A chunk declaring more data than the file holds is refused before stb_image sees it: stb
// grew its buffer to the declared length first, 2 GB for the 189-byte fuzz finding
// oom-png-idat-length (libFuzzer: malloc(2147483648)).
TEST(ImageReader, ChunkLongerThanTheFileIsRefusedUpFront) {
  const std::vector<std::uint8_t> oom = corpusFile("png/oom-png-idat-length");
  Image image;
  std::string error;
  EXPECT_FALSE(flurry::test::decodePng(oom.data(), oom.size(), "oom", image, error));
  EXPECT_EQ(error,
            "oom: not a readable image (chunk IDAT of 1347179589 bytes at byte 61 runs past "
            "the end of the file)");
}

TEST_F(Compare, JsonIsOneParseableObject) {
  Image a = testCard(32, 32), b = a;
  b.pixel(3, 4)[2] = 0;
  auto r = runFlurry("compare --json " + save(a, "a.png") + " " + save(b, "b.png"));
  EXPECT_EQ(r.status, 2);
  // Flat object of "key": value pairs: numbers, strings, null or a two-number array.
  std::string s = r.output;
  while (!s.empty() && std::isspace((unsigned char)s.back())) s.pop_back();
  ASSERT_EQ(s.front(), '{');
  ASSERT_EQ(s.back(), '}');
  EXPECT_NE(s.find("\"verdict\": \"FAIL\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"max_pixel\": [3, 4]"), std::string::npos) << s;
  EXPECT_NE(s.find("\"fail_pixels\": 1"), std::string::npos) << s;
  int depth = 0, quotes = 0;
  for (char c : s) {
    if (c == '"') ++quotes;
    if (quotes % 2) continue;
    depth += (c == '{' || c == '[') - (c == '}' || c == ']');
    ASSERT_GE(depth, 0);
  }
  EXPECT_EQ(depth, 0);
  EXPECT_EQ(quotes % 2, 0);
}

}  // namespace
}  // namespace flurry::media
