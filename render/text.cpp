#include "render/text.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "base/fnv.h"
#include "io/output_file.h"
#include "render/truetype_check.h"

#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#include <stb/stb_truetype.h>

namespace flurry::render {

struct Font::Info {
  stbtt_fontinfo font;
};

namespace {

// Blends `colour` with coverage a (0..1) over the pixel; the frame stays opaque.
void blend(std::uint8_t* p, const Eigen::Vector4f& colour, float a) {
  for (int c = 0; c < 3; ++c)
    p[c] = std::uint8_t(std::lround(colour[c] * 255.0f * a + float(p[c]) * (1.0f - a)));
  p[3] = std::uint8_t(std::lround(255.0f * a + float(p[3]) * (1.0f - a)));
}

void fillBox(media::Image& image, int x0, int y0, int x1, int y1, const Eigen::Vector4f& colour) {
  x0 = std::max(0, x0), y0 = std::max(0, y0);
  x1 = std::min(image.width, x1), y1 = std::min(image.height, y1);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) blend(image.pixel(x, y), colour, colour[3]);
}

void blitGlyph(media::Image& image, const Font::Glyph& g, int x0, int y0,
               const Eigen::Vector4f& colour) {
  for (int y = 0; y < g.height; ++y) {
    const int py = y0 + y;
    if (py < 0 || py >= image.height) continue;
    for (int x = 0; x < g.width; ++x) {
      const int px = x0 + x;
      const std::uint8_t c = g.coverage[std::size_t(y) * std::size_t(g.width) + std::size_t(x)];
      if (px < 0 || px >= image.width || c == 0) continue;
      blend(image.pixel(px, py), colour, colour[3] * float(c) / 255.0f);
    }
  }
}

std::vector<std::u32string> splitLines(const std::u32string& text) {
  std::vector<std::u32string> lines(1);
  for (char32_t c : text) {
    if (c == U'\n')
      lines.emplace_back();
    else
      lines.back() += c;
  }
  return lines;
}

float lineWidth(Font& font, const std::u32string& line, float size) {
  float w = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    w += font.glyph(line[i], size).advance;
    if (i + 1 < line.size()) w += font.kerning(line[i], line[i + 1], size);
  }
  return w;
}

}  // namespace

Font::~Font() = default;

std::uint64_t Font::fileHash(const std::string& path) {
  Result<std::vector<unsigned char>> bytes = io::readFile(path, kMaxFontBytes, "font");
  return bytes ? fnv1a(bytes->data(), bytes->size()) : 0;
}

Result<std::shared_ptr<Font>> Font::load(const std::string& path, std::uint64_t expectedHash) {
  // A regular file (a FIFO would block the read) of at most kMaxFontBytes.
  Result<std::vector<unsigned char>> read = io::readFile(path, kMaxFontBytes, "font");
  if (!read)
    return badInput(read.error().message + "; give a TrueType file (.ttf) as [render] font");
  std::vector<std::uint8_t> bytes = std::move(*read);
  const std::uint64_t hash = fnv1a(bytes.data(), bytes.size());
  if (expectedHash != 0 && hash != expectedHash) {
    char text[80];
    std::snprintf(text, sizeof text, "FNV-1a %016llx, expected %016llx",
                  static_cast<unsigned long long>(hash),
                  static_cast<unsigned long long>(expectedHash));
    return badInput(path + ": not the DejaVu Sans of fonts-dejavu-core 2.37 (" + text +
                    "); install that package, or give [render] font");
  }
  return fromBytes(std::move(bytes), path);
}

Result<std::shared_ptr<Font>> Font::fromBytes(std::vector<std::uint8_t> bytes,
                                              const std::string& name) {
  std::shared_ptr<Font> font(new Font());
  font->bytes_ = std::move(bytes);
  // stb_truetype reads wherever the file's offsets point: the font is proved safe first.
  const std::string wrong = checkTrueType(font->bytes_.data(), font->bytes_.size());
  if (!wrong.empty())
    return badInput(name + ": not a usable TrueType font (" + wrong +
                    "); give a .ttf file as [render] font");
  font->info_ = std::make_unique<Info>();
  if (!stbtt_InitFont(&font->info_->font, font->bytes_.data(), 0))
    return badInput(name + ": not a usable TrueType font (stb_truetype refuses it)" +
                    "; give a .ttf file as [render] font");
  return font;
}

int Font::glyphIndex(char32_t codepoint) const {
  // checkTrueType proved stb's reads for glyphs below numGlyphs only; a cmap may map a code
  // point to any index (format 12 to any 32-bit one), and such a glyph is the missing glyph.
  const int g = stbtt_FindGlyphIndex(&info_->font, int(codepoint));
  return g >= 0 && g < info_->font.numGlyphs ? g : 0;
}

const Font::Glyph& Font::glyph(char32_t codepoint, float sizePx) {
  const auto key = std::make_pair(codepoint, int(std::lround(sizePx * 64)));
  auto found = glyphs_.find(key);
  if (found != glyphs_.end()) return found->second;
  Glyph g;
  const stbtt_fontinfo* f = &info_->font;
  const float scale = stbtt_ScaleForPixelHeight(f, sizePx);
  const int index = glyphIndex(codepoint);
  int advance = 0, bearing = 0;
  stbtt_GetGlyphHMetrics(f, index, &advance, &bearing);
  g.advance = float(advance) * scale;
  // stb allocates width x height in an int, from the glyph's own box: a box far larger than the
  // size asked for (a font's wrong box, or a glyph at thousands of px) is not drawn.
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  stbtt_GetGlyphBitmapBox(f, index, scale, scale, &x0, &y0, &x1, &y1);
  if (double(x1 - x0) * double(y1 - y0) > kMaxGlyphPixels)
    return glyphs_.emplace(key, std::move(g)).first->second;
  unsigned char* bitmap =
      stbtt_GetGlyphBitmap(f, scale, scale, index, &g.width, &g.height, &g.left, &g.top);
  if (bitmap) g.coverage.assign(bitmap, bitmap + std::size_t(g.width) * std::size_t(g.height));
  stbtt_FreeBitmap(bitmap, nullptr);
  return glyphs_.emplace(key, std::move(g)).first->second;
}

float Font::kerning(char32_t a, char32_t b, float sizePx) const {
  const stbtt_fontinfo* f = &info_->font;
  return float(stbtt_GetGlyphKernAdvance(f, glyphIndex(a), glyphIndex(b))) *
         stbtt_ScaleForPixelHeight(f, sizePx);
}

float Font::ascent(float sizePx) const {
  int ascent = 0, descent = 0, gap = 0;
  stbtt_GetFontVMetrics(&info_->font, &ascent, &descent, &gap);
  return float(ascent) * stbtt_ScaleForPixelHeight(&info_->font, sizePx);
}

float Font::lineHeight(float sizePx) const {
  int ascent = 0, descent = 0, gap = 0;
  stbtt_GetFontVMetrics(&info_->font, &ascent, &descent, &gap);
  return float(ascent - descent + gap) * stbtt_ScaleForPixelHeight(&info_->font, sizePx);
}

std::u32string decodeUtf8(const std::string& text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const int length = c < 0x80         ? 1
                       : (c >> 5) == 6  ? 2
                       : (c >> 4) == 14 ? 3
                       : (c >> 3) == 30 ? 4
                                        : 0;
    char32_t cp = length == 1 ? c : length == 2 ? c & 0x1f : length == 3 ? c & 0x0f : c & 0x07;
    bool ok = length > 0 && i + std::size_t(length) <= text.size();
    for (int k = 1; ok && k < length; ++k) {
      const unsigned char next = static_cast<unsigned char>(text[i + std::size_t(k)]);
      ok = (next >> 6) == 2;
      cp = cp << 6 | (next & 0x3f);
    }
    out += ok ? cp : U'\uFFFD';
    i += ok ? std::size_t(length) : 1;
  }
  return out;
}

TextScale frameTextScale(const media::Image& image) {
  const float s = float(image.height) / 720.0f;
  return {s, {s, s}};
}

Eigen::Vector2f placeBlock(const media::Image& image, Overlay::Anchor anchor, bool atGiven,
                           const Eigen::Vector2f& at, float width, float height, float margin) {
  return placeBlock(image, frameTextScale(image), anchor, atGiven, at, width, height, margin);
}

Eigen::Vector2f placeBlock(const media::Image& image, const TextScale& scale,
                           Overlay::Anchor anchor, bool atGiven, const Eigen::Vector2f& at,
                           float width, float height, float margin) {
  const int column = int(anchor) % 3, row = int(anchor) / 3;  // Overlay::Anchor's order
  auto along = [&](int k, float extent) {
    return k == 0 ? margin : k == 1 ? 0.5f * extent : extent - margin;
  };
  const float x = atGiven ? at.x() * scale.at.x() : along(column, float(image.width));
  const float y = atGiven ? at.y() * scale.at.y() : along(row, float(image.height));
  return {x - 0.5f * float(column) * width, y - 0.5f * float(row) * height};
}

namespace {

// Where drawText puts a text: its lines, their widths, the size and the block's top-left corner.
struct TextLayout {
  std::vector<std::u32string> lines;
  std::vector<float> widths;
  float size = 0, width = 0, height = 0, left = 0, top = 0;
};

TextLayout layoutText(const media::Image& image, Font& font, const std::string& text,
                      const Overlay& style, const TextScale& scale) {
  TextLayout t;
  t.size = std::max(1.0f, style.size * scale.size);
  t.lines = splitLines(decodeUtf8(text));
  for (const auto& line : t.lines)
    t.width = std::max(t.width, t.widths.emplace_back(lineWidth(font, line, t.size)));
  t.height = font.lineHeight(t.size) * float(t.lines.size());
  const Eigen::Vector2f corner = placeBlock(image, scale, style.anchor, style.atGiven, style.at,
                                            t.width, t.height, 0.6f * t.size);
  t.left = corner.x(), t.top = corner.y();
  return t;
}

// The backing box's pad around the text, px.
float boxPad(float size) {
  return 0.3f * size;
}

}  // namespace

TextBox measureText(const media::Image& image, Font& font, const std::string& text,
                    const Overlay& style, const TextScale& scale) {
  const TextLayout t = layoutText(image, font, text, style, scale);
  const float pad = style.box ? boxPad(t.size) : 0;
  return {t.left - pad, t.top - pad, t.left + t.width + pad, t.top + t.height + pad};
}

void drawText(media::Image& image, Font& font, const std::string& text, const Overlay& style) {
  drawText(image, font, text, style, frameTextScale(image));
}

void drawText(media::Image& image, Font& font, const std::string& text, const Overlay& style,
              const TextScale& scale) {
  const TextLayout t = layoutText(image, font, text, style, scale);
  const float size = t.size, left = t.left, top = t.top, width = t.width, height = t.height;
  const int column = int(style.anchor) % 3;  // lines align left, centred or right
  if (style.box) {
    const float pad = boxPad(size);
    fillBox(image, int(std::lround(left - pad)), int(std::lround(top - pad)),
            int(std::lround(left + width + pad)), int(std::lround(top + height + pad)),
            style.boxColor);
  }
  for (std::size_t l = 0; l < t.lines.size(); ++l) {
    const std::u32string& line = t.lines[l];
    float pen = left + 0.5f * float(column) * (width - t.widths[l]);
    const int baseline =
        int(std::lround(top + font.ascent(size) + float(l) * font.lineHeight(size)));
    for (std::size_t i = 0; i < line.size(); ++i) {
      const Font::Glyph& g = font.glyph(line[i], size);
      blitGlyph(image, g, int(std::lround(pen)) + g.left, baseline + g.top, style.color);
      pen += g.advance + (i + 1 < line.size() ? font.kerning(line[i], line[i + 1], size) : 0);
    }
  }
}

}  // namespace flurry::render
