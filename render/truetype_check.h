// stb_truetype trusts every offset, count and index in a font file: a truncated or corrupted
// .ttf makes it read (and write) outside the buffer. checkTrueType proves, before stb sees the
// bytes, that every read stb makes for the calls render::Font makes lies inside the file:
// stbtt_InitFont, stbtt_FindGlyphIndex, stbtt_GetGlyphHMetrics, stbtt_GetGlyphKernAdvance,
// stbtt_GetGlyphBitmap(Box), stbtt_GetFontVMetrics and stbtt_ScaleForPixelHeight, for glyph
// indices below maxp's numGlyphs (render::Font maps every other index to glyph 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace flurry::render {

// Larger font files are refused (the largest CJK fonts are about 20 MB); it also keeps every
// offset stb computes in an int.
inline constexpr std::size_t kMaxFontBytes = std::size_t(256) << 20;
// A composite glyph's components may nest this deep (maxp's maxComponentDepth is 1 to 3 in
// real fonts); a deeper (or cyclic) reference is refused, as stb would recurse without end.
inline constexpr int kMaxComponentDepth = 8;
// A glyph, its components expanded, may have this many points: stb allocates and rasterises
// them all, so a composite that references the same large glyph many times at each of several
// levels would otherwise cost without bound.
inline constexpr std::int64_t kMaxGlyphPoints = std::int64_t(1) << 18;

// Empty when stb can read the font safely; otherwise what is wrong, e.g. "table 'glyf' (offset
// 1234, 5678 bytes) runs past the end of the 4000-byte file".
std::string checkTrueType(const std::uint8_t* data, std::size_t size);

}  // namespace flurry::render
