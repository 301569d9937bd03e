// What stb_truetype (Debian's libstb-dev, 2022-09) reads, and where it is proved in bounds here:
//   stbtt_InitFont            the table directory, 'head' +50, 'maxp' +4, 'cmap' and the
//                             encoding record it keeps (the last Unicode one)   checkDirectory,
//                                                                               checkMetrics,
//                                                                               checkCmap
//   stbtt_FindGlyphIndex      the cmap subtable (formats 0, 4, 6, 12, 13)       checkSubtable
//   stbtt_GetGlyphHMetrics    'hhea' +34 and 'hmtx' for a glyph < numGlyphs     checkMetrics
//   stbtt_GetGlyphKernAdvance 'GPOS' pair adjustments, or else 'kern'           checkGpos,
//   checkKern stbtt_GetGlyphBitmap      'loca', the glyph's 'glyf' record, its components
//   checkLoca, checkGlyphs
// Each check mirrors the reads of stb's code (not the OpenType spec's wider rules), so a font
// that passes is one stb reads inside the buffer; offsets are computed in 64 bits.
#include "render/truetype_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

namespace flurry::render {
namespace {

// The first failure found, thrown from deep in a check and caught by checkTrueType (as the scene
// reader's fail()): each check is then a straight list of requirements.
struct Unusable {
  std::string why;
};
[[noreturn]] void unusable(std::string why) {
  throw Unusable{std::move(why)};
}
std::string num(std::uint64_t v) {
  return std::to_string(v);
}

struct Table {
  std::string name;  // for messages: "'glyf'", "glyph 12"
  std::uint64_t offset = 0, length = 0;
};

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : d_(data), n_(size) {}
  std::size_t size() const { return n_; }
  // Big-endian reads at an offset already checked to lie inside the file.
  std::uint8_t u8(std::uint64_t at) const { return d_[at]; }
  std::uint16_t u16(std::uint64_t at) const { return std::uint16_t(d_[at] << 8 | d_[at + 1]); }
  std::int16_t s16(std::uint64_t at) const { return std::int16_t(u16(at)); }
  std::uint32_t u32(std::uint64_t at) const {
    return std::uint32_t(u16(at)) << 16 | std::uint32_t(u16(at + 2));
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
};

// Throws unless `count` bytes at `at` (relative to the table's start) lie inside table t.
void need(const Table& t, std::uint64_t at, std::uint64_t count, const char* what) {
  if (at + count <= t.length) return;
  unusable(t.name + " is cut short: its " + what + " needs bytes " + num(at) + " to " +
           num(at + count) + " of a table of " + num(t.length));
}

std::string printableTag(const Bytes& b, std::uint64_t at) {
  std::string tag;
  for (int k = 0; k < 4; ++k) {
    const char c = char(b.u8(at + std::uint64_t(k)));
    tag += c >= 32 && c < 127 ? c : '?';
  }
  return tag;
}

// The header and the table directory; each tag's first record (the one stb finds).
std::map<std::string, Table> checkDirectory(const Bytes& b) {
  if (b.size() < 12)
    unusable(num(b.size()) + " bytes, shorter than the 12-byte header of a TrueType file");
  const std::uint32_t version = b.u32(0);
  if (version == 0x74746366)  // "ttcf"
    unusable("a font collection (.ttc); give one TrueType font (.ttf)");
  if (version == 0x4f54544f)  // "OTTO"
    unusable("CFF outlines (OpenType .otf), which flurry does not read; give a TrueType font");
  if (version != 0x00010000 && version != 0x74727565) {  // 1.0 or "true"
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08x", version);
    unusable(std::string("no TrueType header (it starts with ") + hex + ", not 00010000)");
  }
  const std::uint64_t tables = b.u16(4), directoryEnd = 12 + 16 * tables;
  if (directoryEnd > b.size())
    unusable("its table directory lists " + num(tables) + " tables, " + num(directoryEnd) +
             " bytes, but the file has " + num(b.size()));
  std::map<std::string, Table> out;
  for (std::uint64_t i = 0; i < tables; ++i) {
    const std::uint64_t record = 12 + 16 * i;
    const std::string tag = printableTag(b, record);
    const Table t{"'" + tag + "'", b.u32(record + 8), b.u32(record + 12)};
    if (t.offset < directoryEnd)
      unusable("table " + t.name + " starts at byte " + num(t.offset) +
               ", inside the table directory");
    if (t.offset + t.length > b.size())
      unusable("table " + t.name + " (bytes " + num(t.offset) + " to " + num(t.offset + t.length) +
               ") runs past the end of the " + num(b.size()) + "-byte file");
    out.emplace(tag, t);
  }
  return out;
}

const Table& required(const std::map<std::string, Table>& tables, const char* tag) {
  auto found = tables.find(tag);
  if (found == tables.end()) unusable(std::string("it has no '") + tag + "' table");
  return found->second;
}

// A view of one table: reads relative to its start, each checked first.
class TableReader {
 public:
  TableReader(const Bytes& b, const Table& t) : b_(b), t_(t) {}
  const Table& table() const { return t_; }
  std::uint16_t u16(std::uint64_t at, const char* what) const {
    need(t_, at, 2, what);
    return b_.u16(t_.offset + at);
  }
  std::int16_t s16(std::uint64_t at, const char* what) const { return std::int16_t(u16(at, what)); }
  std::uint32_t u32(std::uint64_t at, const char* what) const {
    need(t_, at, 4, what);
    return b_.u32(t_.offset + at);
  }
  std::uint8_t u8(std::uint64_t at, const char* what) const {
    need(t_, at, 1, what);
    return b_.u8(t_.offset + at);
  }

 private:
  const Bytes& b_;
  const Table& t_;
};

struct Metrics {
  int glyphs = 0;
  int locaFormat = 0;
};

// head, maxp, hhea and hmtx: what stb reads for the scale, the line metrics and each glyph's
// advance.
Metrics checkMetrics(const Bytes& b, const std::map<std::string, Table>& tables) {
  const TableReader head(b, required(tables, "head")), maxp(b, required(tables, "maxp"));
  const TableReader hhea(b, required(tables, "hhea")), hmtx(b, required(tables, "hmtx"));
  Metrics m;
  m.locaFormat = head.u16(50, "indexToLocFormat");
  if (m.locaFormat > 1)
    unusable("'head' gives indexToLocFormat " + num(std::uint64_t(m.locaFormat)) + ", not 0 or 1");
  m.glyphs = maxp.u16(4, "numGlyphs");
  if (m.glyphs == 0) unusable("'maxp' says it has no glyphs");
  const int ascent = hhea.s16(4, "ascent"), descent = hhea.s16(6, "descent");
  if (ascent <= descent)  // stb scales by height / (ascent - descent)
    unusable("'hhea' gives an ascent (" + std::to_string(ascent) + ") not above its descent (" +
             std::to_string(descent) + ")");
  const std::uint64_t longMetrics = hhea.u16(34, "numberOfHMetrics"),
                      glyphs = std::uint64_t(m.glyphs);
  if (longMetrics == 0 || longMetrics > glyphs)
    unusable("'hhea' gives " + num(longMetrics) + " horizontal metrics for " + num(glyphs) +
             " glyphs (1 to " + num(glyphs) + " would be right)");
  need(hmtx.table(), 0, 4 * longMetrics + 2 * (glyphs - longMetrics), "metrics of every glyph");
  return m;
}

// Each glyph's byte range in 'glyf', from 'loca': ascending and inside 'glyf'.
std::vector<std::uint64_t> checkLoca(const Bytes& b, const std::map<std::string, Table>& tables,
                                     const Metrics& m) {
  const TableReader loca(b, required(tables, "loca"));
  const Table& glyf = required(tables, "glyf");
  const std::uint64_t entry = m.locaFormat == 0 ? 2 : 4, glyphs = std::uint64_t(m.glyphs);
  need(loca.table(), 0, entry * (glyphs + 1), "offset of every glyph");
  std::vector<std::uint64_t> out(glyphs + 1);
  for (std::uint64_t g = 0; g <= glyphs; ++g) {
    out[g] = entry == 2 ? 2 * std::uint64_t(loca.u16(2 * g, "offset"))
                        : std::uint64_t(loca.u32(4 * g, "offset"));
    if (g > 0 && out[g] < out[g - 1])
      unusable("'loca' puts glyph " + num(g) + " at " + num(out[g]) + ", before glyph " +
               num(g - 1) + " (at " + num(out[g - 1]) + ")");
    if (out[g] > glyf.length)
      unusable("'loca' puts glyph " + num(g) + " at " + num(out[g]) + ", past the end of the " +
               num(glyf.length) + "-byte 'glyf'");
  }
  return out;
}

// What a glyph adds to a composite that uses it: its points, the box of every coordinate stb
// stores for it (the origin too: stb's lines and moves carry a control point of 0, 0), and the
// components of a composite.
struct Component {
  int glyph = 0;
  double matrix[6] = {1, 0, 0,
                      1, 0, 0};  // stb's mtx: x' = m (a x + c y + e), y' = n (b x + d y + f)
};
struct GlyphFacts {
  std::int64_t points = 0;
  double box[4] = {0, 0, 0, 0};  // x0, y0, x1, y1
  std::vector<Component> components;
  int depth = 0;  // of its components' nesting: 0 for a simple glyph
  int state = 0;  // composites: 0 not yet expanded, 1 being expanded, 2 done
};

void include(GlyphFacts& f, double x, double y) {
  f.box[0] = std::min(f.box[0], x), f.box[1] = std::min(f.box[1], y);
  f.box[2] = std::max(f.box[2], x), f.box[3] = std::max(f.box[3], y);
}

std::string glyphName(std::uint64_t g) {
  return "glyph " + num(g);
}

// The coordinates of a simple glyph, decoded as stb decodes them (int16 deltas summed, the sum
// stored as int16), for the box. `flags` are its points' flags; `at` the first x byte.
void decodeCoordinates(const TableReader& glyf, std::uint64_t at,
                       const std::vector<std::uint8_t>& flags, GlyphFacts& f) {
  std::vector<std::int16_t> xs(flags.size());
  std::int32_t x = 0, y = 0;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    const std::uint8_t fl = flags[i];
    if (fl & 2) {
      const int dx = glyf.u8(at++, "x coordinates");
      x += (fl & 16) ? dx : -dx;
    } else if (!(fl & 16)) {
      x += glyf.s16(at, "x coordinates");
      at += 2;
    }
    xs[i] = std::int16_t(x);
  }
  for (std::size_t i = 0; i < flags.size(); ++i) {
    const std::uint8_t fl = flags[i];
    if (fl & 4) {
      const int dy = glyf.u8(at++, "y coordinates");
      y += (fl & 32) ? dy : -dy;
    } else if (!(fl & 32)) {
      y += glyf.s16(at, "y coordinates");
      at += 2;
    }
    include(f, xs[i], std::int16_t(y));
  }
}

// A glyph of contours, at `at` in 'glyf', with `contours` > 0.
void checkSimpleGlyph(const TableReader& glyf, std::uint64_t g, std::uint64_t at, int contours,
                      GlyphFacts& f) {
  std::vector<std::uint64_t> ends(static_cast<std::size_t>(contours));
  for (int j = 0; j < contours; ++j) {
    ends[std::size_t(j)] = glyf.u16(at + 10 + 2 * std::uint64_t(j), "contour end points");
    if (j > 0 && ends[std::size_t(j)] <= ends[std::size_t(j - 1)])
      unusable(glyphName(g) + "'s contour end points are not ascending");
  }
  const std::uint64_t points = ends.back() + 1, code = at + 12 + 2 * std::uint64_t(contours);
  std::uint64_t p = code + glyf.u16(code - 2, "instruction length");
  std::vector<std::uint8_t> flags(points);
  std::uint8_t flag = 0, repeat = 0;
  for (std::uint64_t i = 0; i < points; ++i) {  // stb's flag loop, byte for byte
    if (repeat == 0) {
      flag = glyf.u8(p++, "point flags");
      if (flag & 8) repeat = glyf.u8(p++, "point flags");
    } else {
      --repeat;
    }
    flags[i] = flag;
  }
  // stb starts a contour whose first point is off the curve from its second point: a contour of
  // one off-curve point has none (the last one's would be read past the points).
  for (int j = 0; j < contours; ++j) {
    const std::uint64_t first = j == 0 ? 0 : ends[std::size_t(j - 1)] + 1;
    if (first == ends[std::size_t(j)] && !(flags[first] & 1))
      unusable(glyphName(g) + " has a contour of one off-curve point");
  }
  decodeCoordinates(glyf, p, flags, f);
  f.points = std::int64_t(points) + 2 * contours;  // stb's bound on the vertices it makes
}

// A composite glyph's component records, at `at` in 'glyf', each checked and noted in f.
void checkCompositeGlyph(const TableReader& glyf, std::uint64_t g, std::uint64_t at, int glyphs,
                         GlyphFacts& f) {
  std::uint64_t p = at + 10;
  std::uint16_t flags = 0;
  do {
    Component c;
    flags = glyf.u16(p, "component flags");
    c.glyph = glyf.u16(p + 2, "component glyph index");
    p += 4;
    if (!(flags & 2))  // stb asserts: placing by matching points is not implemented
      unusable(glyphName(g) + " places a component by matching points, which stb cannot do");
    if (c.glyph >= glyphs)
      unusable(glyphName(g) + " uses glyph " + num(std::uint64_t(c.glyph)) + " of a font of " +
               num(std::uint64_t(glyphs)) + " glyphs");
    double* mtx = c.matrix;
    if (flags & 1) {
      mtx[4] = glyf.s16(p, "component offset"), mtx[5] = glyf.s16(p + 2, "component offset");
      p += 4;
    } else {
      mtx[4] = std::int8_t(glyf.u8(p, "component offset"));
      mtx[5] = std::int8_t(glyf.u8(p + 1, "component offset"));
      p += 2;
    }
    const int scales = (flags & 8) ? 1 : (flags & 64) ? 2 : (flags & 128) ? 4 : 0;
    double s[4] = {0, 0, 0, 0};
    for (int k = 0; k < scales; ++k) s[k] = glyf.s16(p + 2 * std::uint64_t(k), "scale") / 16384.0;
    p += 2 * std::uint64_t(scales);
    if (scales == 1) mtx[0] = mtx[3] = s[0], mtx[1] = mtx[2] = 0;
    if (scales == 2) mtx[0] = s[0], mtx[3] = s[1], mtx[1] = mtx[2] = 0;
    if (scales == 4) mtx[0] = s[0], mtx[1] = s[1], mtx[2] = s[2], mtx[3] = s[3];
    f.components.push_back(c);
  } while (flags & 32);
}

// A composite's points and box, its components expanded (each once: facts are memoised). stb
// stores each transformed coordinate as int16 (a float-to-short conversion, undefined past
// +-32767); the box is linear in the component's, so its corners bound every point.
void expand(std::vector<GlyphFacts>& facts, std::size_t g, int depth) {
  GlyphFacts& f = facts[g];
  if (f.state == 2) return;
  if (f.state == 1) unusable(glyphName(g) + " is a component of itself");
  if (depth > kMaxComponentDepth)
    unusable(glyphName(g) + "'s components nest more than " + num(kMaxComponentDepth) + " deep");
  f.state = 1;
  for (const Component& c : f.components) {
    expand(facts, std::size_t(c.glyph), depth + 1);
    const GlyphFacts& part = facts[std::size_t(c.glyph)];
    f.depth = std::max(f.depth, part.depth + 1);
    if (f.depth > kMaxComponentDepth)
      unusable(glyphName(g) + "'s components nest more than " + num(kMaxComponentDepth) + " deep");
    f.points += part.points;
    if (f.points > kMaxGlyphPoints)
      unusable(glyphName(g) + " expands to more than " + num(kMaxGlyphPoints) + " points");
    const double* t = c.matrix;
    const double m = std::sqrt(t[0] * t[0] + t[1] * t[1]), n = std::sqrt(t[2] * t[2] + t[3] * t[3]);
    for (int corner = 0; corner < 4; ++corner) {
      const double x = part.box[corner & 1 ? 2 : 0], y = part.box[corner & 2 ? 3 : 1];
      const double px = m * (t[0] * x + t[2] * y + t[4]), py = n * (t[1] * x + t[3] * y + t[5]);
      // 1 unit below the limit: stb's float arithmetic may differ from this double's by ~0.01.
      if (!(std::abs(px) <= 32766 && std::abs(py) <= 32766))
        unusable(glyphName(g) + " moves or scales glyph " + num(std::uint64_t(c.glyph)) +
                 " past the 16-bit coordinates stb stores");
      include(f, std::floor(px), std::floor(py));
      include(f, std::ceil(px), std::ceil(py));
    }
  }
  f.state = 2;
}

// Every glyph's record (any glyph may be drawn: a text is the user's), then every composite's
// components, expanded.
void checkGlyphs(const Bytes& b, const std::map<std::string, Table>& tables, const Metrics& m,
                 const std::vector<std::uint64_t>& loca) {
  const TableReader glyf(b, required(tables, "glyf"));
  std::vector<GlyphFacts> facts(std::size_t(m.glyphs));
  for (std::uint64_t g = 0; g < std::uint64_t(m.glyphs); ++g) {
    const std::uint64_t at = loca[g], end = loca[g + 1];
    if (at == end) continue;  // an empty glyph: stb reads nothing of it
    if (end - at < 10)
      unusable(glyphName(g) + " is " + num(end - at) + " bytes, less than its header");
    // The record ends where the next glyph starts: reads past `end` are refused as past 'glyf'.
    const Table own{glyphName(g) + " of 'glyf'", glyf.table().offset + at, end - at};
    const TableReader record(b, own);
    const int contours = record.s16(0, "contour count");
    if (record.s16(2, "box") > record.s16(6, "box") || record.s16(4, "box") > record.s16(8, "box"))
      unusable(glyphName(g) + "'s box has its minimum above its maximum");
    if (contours > 0) checkSimpleGlyph(record, g, 0, contours, facts[g]);
    if (contours < 0) checkCompositeGlyph(record, g, 0, m.glyphs, facts[g]);
    if (contours >= 0) facts[g].state = 2;
  }
  for (std::size_t g = 0; g < facts.size(); ++g) expand(facts, g, 0);
}

}  // namespace

namespace {

// The Unicode subtable stb keeps (the last platform-0 or Microsoft Unicode record), per format.
void checkSubtable(const TableReader& cmap, std::uint64_t s) {
  const std::uint16_t format = cmap.u16(s, "subtable format");
  if (format == 0) {
    const std::uint64_t bytes = cmap.u16(s + 2, "format 0 length");
    if (bytes > 6) need(cmap.table(), s, bytes, "format 0 glyph array");
  } else if (format == 6) {
    need(cmap.table(), s, 10 + 2 * std::uint64_t(cmap.u16(s + 8, "format 6 count")),
         "format 6 glyph array");
  } else if (format == 12 || format == 13) {
    need(cmap.table(), s, 16 + 12 * std::uint64_t(cmap.u32(s + 12, "group count")), "groups");
  } else if (format == 4) {
    const std::uint64_t segments = cmap.u16(s + 6, "segment count") >> 1;
    // stb's binary search takes its steps from the header: only the values the segment count
    // implies keep it inside the arrays (to an index below the segment count).
    std::uint64_t range = 1, selector = 0;
    while (range * 2 <= segments) range *= 2, ++selector;
    if (segments == 0 || cmap.u16(s + 8, "searchRange") >> 1 != range ||
        cmap.u16(s + 10, "entrySelector") != selector ||
        cmap.u16(s + 12, "rangeShift") >> 1 != segments - range)
      unusable("its format 4 'cmap' has a search header that does not fit its " + num(segments) +
               " segments");
    need(cmap.table(), s, 16 + 8 * segments, "format 4 segments");
    for (std::uint64_t k = 0; k < segments; ++k) {
      const std::uint64_t last = cmap.u16(s + 14 + 2 * k, "segment end");
      const std::uint64_t first = cmap.u16(s + 16 + 2 * segments + 2 * k, "segment start");
      const std::uint64_t idRange = s + 16 + 6 * segments + 2 * k;
      const std::uint64_t offset = cmap.u16(idRange, "idRangeOffset");
      if (offset != 0 && first <= last)
        need(cmap.table(), idRange + offset, 2 * (last - first + 1), "format 4 glyph array");
    }
  } else {
    unusable("its Unicode 'cmap' is of format " + num(format) +
             ", which stb cannot read (0, 4, 6, 12 or 13 would be)");
  }
}

void checkCmap(const Bytes& b, const std::map<std::string, Table>& tables) {
  const TableReader cmap(b, required(tables, "cmap"));
  const std::uint64_t records = cmap.u16(2, "number of subtables");
  need(cmap.table(), 4, 8 * records, "encoding records");
  std::uint64_t chosen = 0;
  bool found = false;
  for (std::uint64_t i = 0; i < records; ++i) {  // stb's choice: the last Unicode record
    const std::uint64_t r = 4 + 8 * i;
    const std::uint16_t platform = cmap.u16(r, "platform"), encoding = cmap.u16(r + 2, "encoding");
    if (platform == 0 || (platform == 3 && (encoding == 1 || encoding == 10)))
      chosen = cmap.u32(r + 4, "subtable offset"), found = true;
  }
  if (!found) unusable("its 'cmap' has no Unicode subtable");
  checkSubtable(cmap, chosen);
}

// The coverage table at `at`: the largest coverage index stb can return for a glyph below
// `glyphs`, or -1 when it returns none.
std::int64_t checkCoverage(const TableReader& gpos, std::uint64_t at, int glyphs) {
  const std::uint16_t format = gpos.u16(at, "coverage format");
  const std::uint64_t count = format == 1 || format == 2 ? gpos.u16(at + 2, "coverage count") : 0;
  if (format == 1) {
    need(gpos.table(), at + 4, 2 * count, "coverage glyphs");
    return std::int64_t(count) - 1;
  }
  if (format != 2) return -1;
  need(gpos.table(), at + 4, 6 * count, "coverage ranges");
  std::int64_t most = -1;
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::int64_t first = gpos.u16(at + 4 + 6 * k, "range"),
                       last = std::min<std::int64_t>(gpos.u16(at + 6 + 6 * k, "range"), glyphs - 1);
    if (first <= last) most = std::max(most, gpos.u16(at + 8 + 6 * k, "range") + last - first);
  }
  return most;
}

void checkClassDef(const TableReader& gpos, std::uint64_t at) {
  const std::uint16_t format = gpos.u16(at, "class definition format");
  if (format == 1)
    need(gpos.table(), at + 6, 2 * std::uint64_t(gpos.u16(at + 4, "class count")), "classes");
  if (format == 2)
    need(gpos.table(), at + 4, 6 * std::uint64_t(gpos.u16(at + 2, "class ranges")), "classes");
}

// One pair-adjustment subtable at `at`, as stb's stbtt__GetGlyphGPOSInfoAdvance reads it.
void checkPairSubtable(const TableReader& gpos, std::uint64_t at, int glyphs) {
  const std::uint16_t format = gpos.u16(at, "pair format");
  const std::int64_t covered = checkCoverage(gpos, at + gpos.u16(at + 2, "coverage"), glyphs);
  if (covered < 0 || (format != 1 && format != 2)) return;
  if (gpos.u16(at + 4, "value format") != 4 || gpos.u16(at + 6, "value format") != 0) return;
  if (format == 2) {
    checkClassDef(gpos, at + gpos.u16(at + 8, "class definition"));
    checkClassDef(gpos, at + gpos.u16(at + 10, "class definition"));
    const std::uint64_t classes1 = gpos.u16(at + 12, "class count"),
                        classes2 = gpos.u16(at + 14, "class count");
    need(gpos.table(), at + 16, 2 * classes1 * classes2, "class pair values");
    return;
  }
  // stb reads the pair set's offset and count for any coverage index, then checks the index.
  const std::uint64_t sets = gpos.u16(at + 8, "pair set count");
  for (std::uint64_t k = 0; k <= std::uint64_t(covered); ++k) {
    const std::uint64_t set = at + gpos.u16(at + 10 + 2 * k, "pair set offset");
    const std::uint64_t pairs = gpos.u16(set, "pair count");
    if (k < sets) need(gpos.table(), set + 2, 4 * pairs, "pair values");
  }
}

void checkGpos(const TableReader& gpos, int glyphs) {
  if (gpos.u16(0, "version") != 1 || gpos.u16(2, "version") != 0) return;  // stb ignores it
  const std::uint64_t list = gpos.u16(8, "lookup list");
  const std::uint64_t lookups = gpos.u16(list, "lookup count");
  for (std::uint64_t i = 0; i < lookups; ++i) {
    const std::uint64_t lookup = list + gpos.u16(list + 2 + 2 * i, "lookup offset");
    const std::uint16_t type = gpos.u16(lookup, "lookup type");
    const std::uint64_t subtables = gpos.u16(lookup + 4, "subtable count");
    if (type != 2) continue;
    for (std::uint64_t k = 0; k < subtables; ++k)
      checkPairSubtable(gpos, lookup + gpos.u16(lookup + 6 + 2 * k, "subtable offset"), glyphs);
  }
}

void checkKern(const TableReader& kern) {
  if (kern.u16(2, "table count") < 1 || kern.u16(8, "coverage") != 1) return;  // stb ignores it
  need(kern.table(), 18, 6 * std::uint64_t(kern.u16(10, "pair count")), "pairs");
}

}  // namespace

std::string checkTrueType(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxFontBytes)
    return num(size) + " bytes, more than the " + num(kMaxFontBytes) + " a font may have";
  const Bytes b(data, size);
  try {
    const std::map<std::string, Table> tables = checkDirectory(b);
    const Metrics m = checkMetrics(b, tables);
    checkCmap(b, tables);
    checkGlyphs(b, tables, m, checkLoca(b, tables, m));
    // stb kerns from GPOS when the font has one, else from 'kern'.
    if (auto gpos = tables.find("GPOS"); gpos != tables.end())
      checkGpos(TableReader(b, gpos->second), m.glyphs);
    else if (auto kern = tables.find("kern"); kern != tables.end())
      checkKern(TableReader(b, kern->second));
  } catch (const Unusable& e) {
    return e.why;
  }
  return {};
}

}  // namespace flurry::render
