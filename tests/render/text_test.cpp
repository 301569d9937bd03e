// Text on frames (render/text.h, render/text_template.h): templates, glyphs and placement, on the
// CPU and without GL.
#include "render/text.h"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "render/plot.h"
#include "render/text_template.h"

namespace flurry::render {
namespace {

const std::vector<std::string_view> kNames = {"t", "method", "dt"};

TEST(TextTemplate, FillsPlaceholdersWithTheirFormats) {
  std::string why;
  std::size_t at = 0;
  auto t = parseTextTemplate("{method}, dt = {dt} s, t = {t:.2f} s {{x}}", kNames, why, at);
  ASSERT_TRUE(t) << why;
  auto value = [](const std::string& name) {
    TextValue v;
    if (name == "method") v.isText = true, v.text = "rk4";
    if (name == "dt") v.number = 0.01;
    if (name == "t") v.number = 1.23456;
    return v;
  };
  EXPECT_EQ(expandTextTemplate(*t, value), "rk4, dt = 0.01 s, t = 1.23 s {x}");
}

TEST(TextTemplate, RefusesUnknownNamesBadFormatsAndStrayBraces) {
  std::string why;
  std::size_t at = 0;
  EXPECT_FALSE(parseTextTemplate("t = {tt}", kNames, why, at));
  EXPECT_EQ(why, "unknown placeholder {tt}; known: t, method, dt");
  EXPECT_EQ(at, 4u);
  EXPECT_FALSE(parseTextTemplate("{t:2f}", kNames, why, at));
  EXPECT_NE(why.find("must be .Nf, .Ne, .Ng"), std::string::npos) << why;
  EXPECT_FALSE(parseTextTemplate("a } b", kNames, why, at));
  EXPECT_EQ(at, 2u);
  EXPECT_FALSE(parseTextTemplate("a { b", kNames, why, at));
}

TEST(Utf8, DecodesGreekAndReplacesBrokenBytes) {
  EXPECT_EQ(decodeUtf8("Δt ω"), std::u32string(U"Δt ω"));
  EXPECT_EQ(decodeUtf8("a\xff"
                       "b\xce"),
            std::u32string(U"a\uFFFDb\uFFFD"));
}

class Text : public testing::Test {
 protected:
  void SetUp() override {
    auto f = Font::load(kDefaultFontPath, kDefaultFontHash);
    ASSERT_TRUE(f) << f.error().message;
    font_ = *f;
  }
  // The box around the pixels that differ from the black background.
  static std::array<int, 4> inkBox(const media::Image& image) {
    std::array<int, 4> b = {image.width, image.height, -1, -1};
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (image.pixel(x, y)[0] != 0)
          b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
    return b;
  }
  static media::Image black(int w, int h) {
    media::Image image(w, h);
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
  }
  std::shared_ptr<Font> font_;
};

// At 720 rows a 24 px overlay anchored top left starts one margin (0.6 size) in; anchored bottom
// right it ends one margin from the corner. Half the height, half of everything.
TEST_F(Text, AnchorsPlaceTheTextAtTheCornersScaledWithTheHeight) {
  Overlay o;
  o.size = 24;
  for (int height : {720, 360}) {
    const float s = float(height) / 720;
    media::Image image = black(height * 16 / 9, height);
    drawText(image, *font_, "Hg", o);
    auto b = inkBox(image);
    EXPECT_NEAR(b[0], 14.4 * s, 2.5) << height;  // H's left bearing is ~2 px
    EXPECT_NEAR(b[1], 14.4 * s, 3.0 * s + 1) << height;
    image = black(height * 16 / 9, height);
    o.anchor = Overlay::Anchor::BottomRight;
    drawText(image, *font_, "Hg", o);
    b = inkBox(image);
    EXPECT_NEAR(b[2], image.width - 14.4 * s, 3.0) << height;
    EXPECT_GT(b[3], image.height - 14.4 * s - 8 * s) << height;
    EXPECT_LT(b[3], image.height - 14.4 * s + 1) << height;
    o.anchor = Overlay::Anchor::TopLeft;
  }
}

// Greek comes from the font's own glyphs, not its missing-glyph box.
TEST_F(Text, GreekLettersHaveTheirOwnGlyphs) {
  const Font::Glyph omega = font_->glyph(U'ω', 24), delta = font_->glyph(U'Δ', 24);
  const Font::Glyph missing = font_->glyph(U'\uE000', 24);  // private use: not in DejaVu Sans
  EXPECT_GT(omega.width, 5);
  EXPECT_NE(omega.coverage, missing.coverage);
  EXPECT_NE(delta.coverage, missing.coverage);
  EXPECT_NE(omega.coverage, delta.coverage);
}

TEST_F(Text, TheSameTextGivesTheSameBytesAndABoxBehindIt) {
  Overlay o;
  o.box = true;
  o.boxColor = {0.5f, 0.5f, 0.5f, 1};
  media::Image a = black(320, 180), b = black(320, 180);
  drawText(a, *font_, "t = 1.00 s", o);
  drawText(b, *font_, "t = 1.00 s", o);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.pixel(3, 3)[0], 128);  // the box reaches past the text's corner
  EXPECT_EQ(a.pixel(300, 100)[0], 0);
}

TEST(FontFile, AnUnreadableOrDifferentFontIsRefusedWithWhatToDo) {
  auto missing = Font::load("/no/such/font.ttf", 0);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/no/such/font.ttf: cannot read the font"),
            std::string::npos);
  auto other = Font::load("/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf", kDefaultFontHash);
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("not the DejaVu Sans of fonts-dejavu-core 2.37"),
            std::string::npos)
      << other.error().message;
  EXPECT_EQ(Font::fileHash(kDefaultFontPath), kDefaultFontHash);
}

TEST(PlotTicks, LabelsHaveTheDigitsTheirStepNeeds) {
  EXPECT_EQ(tickLabel(0.999998, 1e-6), "0.999998");  // "%.3g" gave "1" for every tick
  EXPECT_EQ(tickLabel(1.0, 1e-6), "1");
  EXPECT_EQ(tickLabel(15, 5), "15");
  EXPECT_EQ(tickLabel(0.25, 0.05), "0.25");
  EXPECT_EQ(tickLabel(2e-17, 0.5), "0");  // a tick at zero summed from steps
  EXPECT_EQ(tickLabel(-4, 2), "-4");
  EXPECT_EQ(tickLabel(3e6, 1e6), "3e+06");
}

}  // namespace
}  // namespace flurry::render
