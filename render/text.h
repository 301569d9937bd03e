// Text on frames: UTF-8 drawn from a TrueType font (stb_truetype) onto an media::Image on the CPU,
// after the frame is read back, so it is the same bytes on every GL and costs only the pixels it
// covers. Each glyph is rasterised once per size and kept (the font's glyph cache).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "media/image.h"
#include "render/view.h"

namespace flurry::render {

// The default font, from Debian's fonts-dejavu-core 2.37: its bytes are checked (FNV-1a) so that
// goldens do not drift with another version.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr std::uint64_t kDefaultFontHash = 0xadadfef763426946ull;

class Font {
 public:
  // A glyph's bitmap may have this many pixels (4096 x 4096); a larger one is not drawn.
  static constexpr double kMaxGlyphPixels = 4096.0 * 4096.0;
  // Reads a TrueType file. `expectedHash` != 0: refuses a file with other bytes. A file that
  // stb_truetype cannot read safely (render/truetype_check.h) is BadInput, saying what is wrong.
  static Result<std::shared_ptr<Font>> load(const std::string& path, std::uint64_t expectedHash);
  // The same from a file's bytes; `name` stands for the file in messages (the fuzz target's way).
  static Result<std::shared_ptr<Font>> fromBytes(std::vector<std::uint8_t> bytes,
                                                 const std::string& name);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  // The FNV-1a hash of a file's bytes (0 if it cannot be read).
  static std::uint64_t fileHash(const std::string& path);

  struct Glyph {
    int width = 0, height = 0, left = 0, top = 0;  // bitmap and its offset from the pen, px
    float advance = 0;                             // px
    std::vector<std::uint8_t> coverage;            // width x height, 0..255
  };
  const Glyph& glyph(char32_t codepoint, float sizePx);
  float kerning(char32_t a, char32_t b, float sizePx) const;
  // Ascent (above the baseline) and the distance between baselines, px.
  float ascent(float sizePx) const;
  float lineHeight(float sizePx) const;

 private:
  Font() = default;
  // The glyph stb draws for a code point; 0 (the missing glyph) past the font's glyphs.
  int glyphIndex(char32_t codepoint) const;
  struct Info;
  std::unique_ptr<Info> info_;
  std::vector<std::uint8_t> bytes_;
  std::map<std::pair<char32_t, int>, Glyph> glyphs_;  // by code point and size in 1/64 px
};

// UTF-8 to code points; a malformed byte becomes U+FFFD.
std::u32string decodeUtf8(const std::string& text);

// How an overlay's sizes and its `at` (px at 720 rows) map onto an image: `size` multiplies the
// text's size and margins, `at` each axis of an `at` position. A frame's is image.height / 720
// for all three; a tile's (--compare, --sheet: pipeline/tile_layout.h) is the whole frame's
// shrunk by the tile's share, so text that fits the frame fits its tile.
struct TextScale {
  float size = 1;
  Eigen::Vector2f at{1, 1};
};
TextScale frameTextScale(const media::Image& image);

// A block's box in image pixels, [x0, x1) x [y0, y1).
struct TextBox {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The top-left corner, in image pixels, of a block of width x height px placed as an overlay or
// a plot says: `at` (px at 720 rows) when given, else the anchor's corner or edge of the image,
// `margin` px in; the anchor names the part of the block that sits on that point.
Eigen::Vector2f placeBlock(const media::Image& image, Overlay::Anchor anchor, bool atGiven,
                           const Eigen::Vector2f& at, float width, float height, float margin);
Eigen::Vector2f placeBlock(const media::Image& image, const TextScale& scale,
                           Overlay::Anchor anchor, bool atGiven, const Eigen::Vector2f& at,
                           float width, float height, float margin);

// The box drawText covers with `text` in `image` (its backing box, with the pad, if it has one).
TextBox measureText(const media::Image& image, Font& font, const std::string& text,
                    const Overlay& style, const TextScale& scale);

// Draws `text` (lines split at '\n') onto `image` as the overlay places and colours it, its size
// and position scaled by `scale` (a frame's: image.height / 720).
void drawText(media::Image& image, Font& font, const std::string& text, const Overlay& style);
void drawText(media::Image& image, Font& font, const std::string& text, const Overlay& style,
              const TextScale& scale);

}  // namespace flurry::render
