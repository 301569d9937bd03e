// The font loader (render::Font, stb_truetype behind render/truetype_check.h) on arbitrary bytes:
// a font, whose glyphs, advances and kerning then draw, or an error naming the input; never a
// crash, a read outside the bytes or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "render/text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto font = flurry::render::Font::fromBytes(std::vector<std::uint8_t>(data, data + size),
                                              "fuzz.ttf");
  if (!font) {
    const std::string message = font.error().message;
    if (message.rfind("fuzz.ttf: not a usable TrueType font (", 0) != 0) {
      std::fprintf(stderr, "fuzz_font: error without the input's name: '%s'\n", message.c_str());
      std::abort();
    }
    return 0;
  }
  // What a frame's text asks of a font: ASCII, Greek, a code point past the BMP and one no font
  // has, at an overlay's and a tick label's sizes, with kerning between neighbours.
  const std::u32string text = U"Ag\u0394\u03c9\uFFFD\U0001F600\U0010FFFD";
  for (float size : {1.0f, 15.0f, 40.0f}) {
    (*font)->ascent(size), (*font)->lineHeight(size);
    for (std::size_t i = 0; i < text.size(); ++i) {
      (*font)->glyph(text[i], size);
      if (i + 1 < text.size()) (*font)->kerning(text[i], text[i + 1], size);
    }
  }
  return 0;
}
