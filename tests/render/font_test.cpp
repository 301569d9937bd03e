// A [render] font file that is cut short or corrupted is refused before stb_truetype reads it
// (render/truetype_check.h): "FILE: not a usable TrueType font (what is wrong)", never a crash.
// CPU only, no GL.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "render/text.h"
#include "render/truetype_check.h"

namespace flurry::render {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> dejaVu() {
  std::ifstream in(kDefaultFontPath, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class BadFont : public testing::Test {
 protected:
  void SetUp() override {
    bytes_ = dejaVu();
    ASSERT_GT(bytes_.size(), 200000u) << kDefaultFontPath;
    dir_ = fs::temp_directory_path() / ("flurry_font_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::vector<std::uint8_t>& bytes, const std::string& name) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return path;
  }
  // The table record of `tag` in the directory: its offset field's position in the file.
  std::size_t record(const char* tag) const {
    const std::size_t tables = std::size_t(bytes_[4]) << 8 | bytes_[5];
    for (std::size_t i = 0; i < tables; ++i)
      if (std::equal(tag, tag + 4, bytes_.begin() + std::ptrdiff_t(12 + 16 * i)))
        return 12 + 16 * i + 8;
    ADD_FAILURE() << "no table " << tag;
    return 0;
  }
  std::uint32_t u32(std::size_t at) const {
    return std::uint32_t(bytes_[at]) << 24 | std::uint32_t(bytes_[at + 1]) << 16 |
           std::uint32_t(bytes_[at + 2]) << 8 | bytes_[at + 3];
  }
  std::uint32_t u16(std::size_t at) const {
    return std::uint32_t(bytes_[at]) << 8 | bytes_[at + 1];
  }
  bool longLoca() const { return u16(u32(record("head")) + 50) == 1; }
  // Where glyph g's record starts in the file.
  std::size_t glyphAt(std::size_t g) const {
    const std::size_t loca = u32(record("loca")), glyf = u32(record("glyf"));
    return glyf + (longLoca() ? u32(loca + 4 * g) : 2 * u16(loca + 2 * g));
  }
  static void put16(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    b[at] = std::uint8_t(v >> 8), b[at + 1] = std::uint8_t(v);
  }
  static void put32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    put16(b, at, v >> 16), put16(b, at + 2, v & 0xffff);
  }
  // Loads `bytes` as a font and expects the refusal, its text containing `why`.
  void expectRefused(const std::vector<std::uint8_t>& bytes, const std::string& name,
                     const std::string& why) const {
    const std::string path = write(bytes, name);
    auto font = Font::load(path, 0);
    ASSERT_FALSE(font) << name << " was loaded";
    const std::string& message = font.error().message;
    EXPECT_EQ(message.rfind(path + ": not a usable TrueType font (", 0), 0u) << message;
    EXPECT_NE(message.find(why), std::string::npos) << name << ": " << message;
  }

  std::vector<std::uint8_t> bytes_;
  fs::path dir_;
};

TEST(TrueTypeCheck, DejaVuSansIsUsableAndDrawsAsBefore) {
  const std::vector<std::uint8_t> bytes = dejaVu();
  EXPECT_EQ(checkTrueType(bytes.data(), bytes.size()), "");
  auto font = Font::load(kDefaultFontPath, kDefaultFontHash);
  ASSERT_TRUE(font) << font.error().message;
  const Font::Glyph& a = (*font)->glyph(U'A', 24);
  EXPECT_GT(a.width, 10);
  EXPECT_GT(a.advance, 10);
  // A code point the font lacks is its missing glyph (index 0), not a read past 'hmtx'.
  EXPECT_EQ((*font)->glyph(U'\U0010FFFD', 24).coverage, (*font)->glyph(U'\uE000', 24).coverage);
}

// The finding of issue 29: the first 500 to 200,000 bytes of DejaVu Sans crashed in Font::load
// (stb_truetype read past the buffer); 12 and 100 bytes were refused.
TEST_F(BadFont, EveryTruncationIsRefusedSayingWhatIsCutShort) {
  for (std::size_t length :
       {std::size_t(0), std::size_t(11), std::size_t(12), std::size_t(100), std::size_t(500),
        std::size_t(1000), std::size_t(5000), std::size_t(20000), std::size_t(100000),
        std::size_t(200000), bytes_.size() / 2, bytes_.size() - 1}) {
    const std::vector<std::uint8_t> cut(bytes_.begin(), bytes_.begin() + std::ptrdiff_t(length));
    const std::string why =
        length < 12    ? "shorter than the 12-byte header"
        : length < 400 ? "table directory"
                       : "runs past the end of the " + std::to_string(length) + "-byte file";
    expectRefused(cut, "cut_" + std::to_string(length) + ".ttf", why);
  }
}

TEST_F(BadFont, CorruptOffsetsAndCountsAreRefusedNamingTheTable) {
  std::vector<std::uint8_t> b = bytes_;
  put32(b, record("glyf"), 0xfffffff0u);
  expectRefused(b, "glyf_offset.ttf", "table 'glyf' (bytes 4294967280 to");
  b = bytes_;
  put32(b, record("cmap") + 4, 3);  // 'cmap' 3 bytes long
  expectRefused(b, "cmap_length.ttf", "'cmap' is cut short");
  b = bytes_;
  put16(b, u32(record("hhea")) + 34, 0);  // numberOfHMetrics: stb reads hmtx[-1]
  expectRefused(b, "hmetrics.ttf", "'hhea' gives 0 horizontal metrics");
  b = bytes_;
  put16(b, u32(record("hhea")) + 6, 3000);  // descent above the ascent: a scale of 1/0 or less
  expectRefused(b, "descent.ttf", "not above its descent");
  b = bytes_;
  put16(b, u32(record("maxp")) + 4, 65535);  // more glyphs than 'loca' holds
  expectRefused(b, "glyph_count.ttf", "is cut short");
  b = bytes_;
  const std::size_t loca = u32(record("loca"));
  if (longLoca())  // glyph 37 starts after glyph 38
    put32(b, loca + 4 * 37, u32(loca + 4 * 39));
  else
    put16(b, loca + 2 * 37, u16(loca + 2 * 39));
  expectRefused(b, "loca_order.ttf", "'loca' puts glyph 38");
  b = bytes_;
  if (longLoca())  // the end of the last glyph past 'glyf'
    put32(b, loca + 4 * u16(u32(record("maxp")) + 4), 0x7fffffff);
  else
    put16(b, loca + 2 * u16(u32(record("maxp")) + 4), 0xffff);
  expectRefused(b, "loca_end.ttf", "past the end of the");
}

// A composite glyph that uses itself made stb recurse without end.
TEST_F(BadFont, ACompositeGlyphThatUsesItselfIsRefused) {
  std::vector<std::uint8_t> b = bytes_;
  const std::size_t glyphs = u16(u32(record("maxp")) + 4);
  for (std::size_t g = 1; g < glyphs; ++g) {
    const std::size_t at = glyphAt(g);
    if (at == glyphAt(g + 1) || !(b[at] & 0x80)) continue;  // empty, or not a composite
    put16(b, at + 12, std::uint32_t(g));                    // its first component: itself
    expectRefused(b, "cycle.ttf", "glyph " + std::to_string(g) + " is a component of itself");
    return;
  }
  FAIL() << "DejaVu Sans has no composite glyph";
}

// Bytes flipped anywhere in the tables stb reads first: each file is refused with a message or
// loaded and drawn; none crashes (the sanitizer lane and fuzz_font check every read).
TEST_F(BadFont, RandomlyCorruptedFontsAreRefusedOrDrawnNeverCrash) {
  std::mt19937 random(29);
  const std::uint32_t directoryAndMetrics = u32(record("cmap"));  // the first table's bytes too
  int refused = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> b = bytes_;
    for (int k = 0; k < 4; ++k) b[random() % (directoryAndMetrics + 4096)] = std::uint8_t(random());
    auto font = Font::load(write(b, "random.ttf"), 0);
    if (!font) {
      ++refused;
      continue;
    }
    for (char32_t c : std::u32string(U"Ag ω Δ\u0100"))
      (void)(*font)->glyph(c, 20), (void)(*font)->kerning(c, U'A', 20);
  }
  EXPECT_GT(refused, 0);
}

// A font that is no regular file is refused before it is opened for reading: a FIFO with no
// writer hung the read, a device would be read until memory ran out.
TEST_F(BadFont, AFifoOrADeviceIsRefusedWithoutReadingIt) {
  const std::string fifo = (dir_ / "font.ttf").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {fifo, std::string("/dev/zero")}) {
    Result<std::shared_ptr<Font>> font = Font::load(path, 0);
    ASSERT_FALSE(font) << path;
    EXPECT_NE(font.error().message.find(path + ": is a "), std::string::npos)
        << font.error().message;
    EXPECT_NE(font.error().message.find(", not a font"), std::string::npos) << font.error().message;
  }
}

}  // namespace
}  // namespace flurry::render
