#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace flurry::render {
namespace {

// A pixel coordinate as an int, clamped to [-1, limit + 1] first: a box or line far outside the
// image (or not finite) costs no more than one at its edge, and its conversion is defined.
int clampedPixel(float v, int limit) {
  if (!(v > -1.0f)) return -1;
  if (!(v < float(limit) + 1.0f)) return limit + 1;
  return int(v);
}
int floorPixel(float v, int limit) {
  return clampedPixel(std::floor(v), limit);
}
int ceilPixel(float v, int limit) {
  return clampedPixel(std::ceil(v), limit);
}

// A tick loop ends after this many ticks even if its step no longer moves the value (a step
// below the value's precision); tickStep gives at most 7.
constexpr int kMaxTicks = 16;

void blendPixel(media::Image& image, int x, int y, const Eigen::Vector4f& c, float a) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || a <= 0) return;
  std::uint8_t* p = image.pixel(x, y);
  for (int k = 0; k < 3; ++k)
    p[k] = std::uint8_t(std::lround(c[k] * 255.0f * a + float(p[k]) * (1.0f - a)));
  // The coverage goes into the alpha as the text's does (render/text.cpp): on an opaque frame it
  // stays 255, on a --transparent one the chart shows where the frame has no particle.
  p[3] = std::uint8_t(std::lround(255.0f * a + float(p[3]) * (1.0f - a)));
}

// A tick step of 1, 2 or 5 times a power of ten giving 2 to `most` ticks over [lo, hi] (`most`
// from 2 to 6: as many as the axis has room for, its labels 1.2 lines apart).
double tickStep(double lo, double hi, int most) {
  const double span = std::max(hi - lo, 1e-300);
  const double unit = std::pow(10.0, std::floor(std::log10(span / 5)));
  for (double m : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (span / (m * unit) <= most) return m * unit;
  return 100 * unit;
}

// Margins of the box around its data area, px at 720 rows: the tick labels at the left (four
// digits and a point) and below, the title above.
constexpr float kMarginLeft = 3.6f * kPlotTickLabelSize, kMarginRight = 20;
constexpr float kMarginTop = 1.3f * kPlotTitleSize + 6;
constexpr float kMarginBottom = 1.25f * kPlotTickLabelSize + 12;

// The box in image pixels, `scale` image px to a px at 720 rows.
PlotBox boxInImage(const media::Image& image, const Plot& plot, float scale) {
  const float w = plot.size.x() * scale, h = plot.size.y() * scale, margin = 16 * scale;
  const Eigen::Vector2f corner = placeBlock(image, TextScale{scale, {scale, scale}}, plot.anchor,
                                            plot.atGiven, plot.at, w, h, margin);
  return {corner.x(), corner.y(), w, h};
}

}  // namespace

std::string tickLabel(double v, double step) {
  char text[32];
  if (std::abs(v) < 1e-6 * step) return "0";
  const int digits = int(std::floor(std::log10(std::abs(v))) - std::floor(std::log10(step))) + 1;
  std::snprintf(text, sizeof text, "%.*g", std::clamp(digits, 1, 12), v);
  return text;
}

namespace {

// Text at a pixel point, the given part of it on the point (sizes at 720 rows, as overlays).
void label(media::Image& image, Font& font, const std::string& text, float x, float y,
           Overlay::Anchor anchor, float size, const Eigen::Vector4f& colour, float scale) {
  Overlay o;
  o.atGiven = true;
  o.at = Eigen::Vector2f(x / scale, y / scale);
  o.anchor = anchor;
  o.size = size;
  o.color = colour;
  drawText(image, font, text, o, TextScale{scale, {scale, scale}});
}

const char* seriesTitle(const std::string& series) {
  if (series == "energy") return "energy, J";
  if (series == "kinetic") return "kinetic energy, J";
  if (series == "potential") return "potential energy, J";
  if (series == "distance") return "distance from the reference run, m";
  return "max spring strain";
}

}  // namespace

namespace {
float unitScale(int height, float scale) {
  return scale > 0 ? scale : float(height) / 720.0f;
}
}  // namespace

Status checkPlotFits(const Plot& plot, int width, int height, float scale) {
  // The frame in px at 720 rows (720 x its aspect by 720 exactly for a frame's own scale).
  const double rows = scale > 0 ? height / double(scale) : 720.0;
  const double columns = scale > 0 ? width / double(scale) : 720.0 * width / height;
  std::ostringstream frame;
  frame << "the " << width << "x" << height << " frame it is drawn on, " << columns << " x " << rows
        << " px at 720 rows";
  if (plot.size.x() > columns || plot.size.y() > rows) {
    std::ostringstream why;
    why << "'size' = [" << plot.size.x() << ", " << plot.size.y() << "] px is larger than "
        << frame.str() << "; give a size of at most [" << std::floor(columns) << ", "
        << std::floor(rows) << "]";
    return badInput(why.str(), plot.sizeAt);
  }
  if (plot.atGiven &&
      !(plot.at.x() >= 0 && plot.at.x() <= columns && plot.at.y() >= 0 && plot.at.y() <= rows)) {
    std::ostringstream why;
    why << "'at' = [" << plot.at.x() << ", " << plot.at.y() << "] px is outside " << frame.str()
        << "; give a point in [0, " << std::floor(columns) << "] x [0, " << std::floor(rows) << "]";
    return badInput(why.str(), plot.atAt);
  }
  return {};
}

PlotArea plotArea(const media::Image& image, const Plot& plot, float scale, float marginLeft) {
  scale = unitScale(image.height, scale);
  marginLeft = std::max(marginLeft, kMarginLeft);
  const PlotBox b = boxInImage(image, plot, scale);
  const float left = b.left + marginLeft * scale, top = b.top + kMarginTop * scale;
  return {left, top, std::max(1.0f, b.width - (marginLeft + kMarginRight) * scale),
          std::max(1.0f, b.height - (kMarginTop + kMarginBottom) * scale)};
}

std::pair<double, double> plotRange(const std::vector<double>& y) {
  if (y.empty()) return {-1, 1};
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  if (*hi - *lo <= 1e-12 * std::max(1.0, std::abs(*hi))) return {*lo - 1, *hi + 1};
  const double pad = 0.05 * (*hi - *lo);
  return {*lo - pad, *hi + pad};
}

std::vector<Eigen::Vector2f> plotPolyline(const PlotSeries& s, const PlotArea& area) {
  std::vector<Eigen::Vector2f> out;
  if (s.t.empty()) return out;
  const auto [y0, y1] = plotRange(s.y);
  const double t0 = s.t.front(), t1 = std::max(s.t.back(), t0 + 1e-9);
  for (std::size_t i = 0; i < s.t.size(); ++i)
    out.emplace_back(area.left + float((s.t[i] - t0) / (t1 - t0)) * area.width,
                     area.top + float((y1 - s.y[i]) / (y1 - y0)) * area.height);
  return out;
}

void drawLine(media::Image& image, Eigen::Vector2f a, Eigen::Vector2f b,
              const Eigen::Vector4f& colour, float width) {
  const float r = 0.5f * width + 1;
  const int x0 = floorPixel(std::min(a.x(), b.x()) - r, image.width),
            x1 = ceilPixel(std::max(a.x(), b.x()) + r, image.width);
  const int y0 = floorPixel(std::min(a.y(), b.y()) - r, image.height),
            y1 = ceilPixel(std::max(a.y(), b.y()) + r, image.height);
  const Eigen::Vector2f d = b - a;
  const float length2 = std::max(d.squaredNorm(), 1e-12f);
  for (int y = std::max(0, y0); y <= std::min(image.height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(image.width - 1, x1); ++x) {
      const Eigen::Vector2f p(float(x) + 0.5f, float(y) + 0.5f);
      const float u = std::clamp((p - a).dot(d) / length2, 0.0f, 1.0f);
      const float dist = (p - (a + u * d)).norm();
      blendPixel(image, x, y, colour,
                 colour[3] * std::clamp(0.5f * width + 0.5f - dist, 0.0f, 1.0f));
    }
}

namespace {

// The chart's axes' spans: values y0..y1 (plotRange's) and times t0..t1 (the series').
struct PlotSpans {
  double y0, y1, t0, t1;
};

// The backing box (with room left and below the area for the tick labels) and the two axes.
void drawFrame(media::Image& image, const PlotArea& a, const Plot& plot, float line, float scale) {
  const PlotBox box = boxInImage(image, plot, scale);
  const float bx = box.left, by = box.top, bw = box.width, bh = box.height;
  // Clipped to the image before the loop: a box of 1e9 px spun for minutes (issue 29).
  const int x0 = std::max(0, clampedPixel(bx, image.width)),
            x1 = std::min(image.width, clampedPixel(bx + bw, image.width));
  const int y0 = std::max(0, clampedPixel(by, image.height)),
            y1 = std::min(image.height, clampedPixel(by + bh, image.height));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) blendPixel(image, x, y, plot.boxColor, plot.boxColor[3]);
  const Eigen::Vector2f origin(a.left, a.top + a.height), right(a.left + a.width, a.top + a.height);
  drawLine(image, origin, right, plot.axisColor, line);
  drawLine(image, origin, Eigen::Vector2f(a.left, a.top), plot.axisColor, line);
}

// The y axis's tick step for a data area `height` px tall: as many ticks as labels fit, 2 to 6.
double yTickStep(const PlotSpans& r, float height, float labelPx) {
  return tickStep(r.y0, r.y1, std::clamp(int(height / (1.2f * labelPx)), 2, 6));
}

// The left margin (px at 720 rows) the widest y tick label needs: its width, the 7 px gap to
// the axis and 4 px of the panel beyond it. A nearly constant energy's "0.999995" ran off the
// panel's left edge at the default margin, light ink on the light scene.
float labelMargin(const media::Image& image, Font& font, const PlotSpans& r, float height,
                  float scale) {
  const double ty = yTickStep(r, height, kPlotTickLabelSize * scale);
  Overlay o;
  o.size = kPlotTickLabelSize;
  float widest = 0;
  int ticks = 0;
  for (double v = std::ceil(r.y0 / ty) * ty; v <= r.y1 && ticks < kMaxTicks; v += ty, ++ticks) {
    const TextBox b =
        measureText(image, font, tickLabel(v, ty), o, TextScale{scale, {scale, scale}});
    widest = std::max(widest, b.x1 - b.x0);
  }
  return widest / scale + 7 + 4;
}

// Ticks at 1-2-5 steps on both axes, each with its number.
void drawTicks(media::Image& image, Font& font, const PlotArea& a, const Plot& plot,
               const PlotSpans& r, float line, float scale) {
  const float labelPx = kPlotTickLabelSize * scale;
  const double ty = yTickStep(r, a.height, labelPx);
  const double tt = tickStep(r.t0, r.t1, std::clamp(int(a.width / (3 * labelPx)), 2, 6));
  int ticks = 0;
  for (double v = std::ceil(r.y0 / ty) * ty; v <= r.y1 && ticks < kMaxTicks; v += ty, ++ticks) {
    const float py = a.top + float((r.y1 - v) / (r.y1 - r.y0)) * a.height;
    drawLine(image, {a.left - 4 * scale, py}, {a.left, py}, plot.axisColor, line);
    label(image, font, tickLabel(v, ty), a.left - 7 * scale, py, Overlay::Anchor::Right,
          kPlotTickLabelSize, plot.axisColor, scale);
  }
  ticks = 0;
  for (double v = std::ceil(r.t0 / tt) * tt; v <= r.t1 + 1e-9 && ticks < kMaxTicks;
       v += tt, ++ticks) {
    const float px = a.left + float((v - r.t0) / (r.t1 - r.t0)) * a.width;
    drawLine(image, {px, a.top + a.height}, {px, a.top + a.height + 4 * scale}, plot.axisColor,
             line);
    label(image, font, tickLabel(v, tt), px, a.top + a.height + 6 * scale, Overlay::Anchor::Top,
          kPlotTickLabelSize, plot.axisColor, scale);
  }
}

}  // namespace

void drawPlot(media::Image& image, Font& font, const PlotSeries& s, const Plot& plot, double now,
              float scale) {
  scale = unitScale(image.height, scale);
  const float line = std::max(1.0f, 1.5f * scale);
  const auto [y0, y1] = plotRange(s.y);
  const double t0 = s.t.empty() ? 0 : s.t.front(),
               t1 = s.t.empty() ? 1 : std::max(s.t.back(), t0 + 1e-9);
  const PlotSpans spans{y0, y1, t0, t1};
  const PlotArea a =
      plotArea(image, plot, scale,
               labelMargin(image, font, spans, plotArea(image, plot, scale).height, scale));
  drawFrame(image, a, plot, line, scale);
  drawTicks(image, font, a, plot, spans, line, scale);
  // The title from the box's left edge (not the area's): a long one has the box's whole width.
  const float titleLeft = boxInImage(image, plot, scale).left + 12 * scale;
  label(image, font, plot.title.empty() ? seriesTitle(plot.series) : plot.title, titleLeft,
        a.top - 6 * scale, Overlay::Anchor::BottomLeft, kPlotTitleSize, plot.axisColor, scale);
  const std::vector<Eigen::Vector2f> points = plotPolyline(s, a);
  // The curve a little wider than the axes, and at least 2 px: a 1 px line has few pixels of full
  // ink, its contrast lost to the anti-aliasing at draft size.
  const float curve = std::max(2.0f, 2.5f * scale);
  for (std::size_t i = 1; i < points.size(); ++i)
    drawLine(image, points[i - 1], points[i], plot.color, curve);
  const float cx = a.left + float(std::clamp((now - t0) / (t1 - t0), 0.0, 1.0)) * a.width;
  Eigen::Vector4f cursor = plot.axisColor;
  cursor[3] *= 0.6f;
  drawLine(image, {cx, a.top}, {cx, a.top + a.height}, cursor, line);
}

PlotBox plotBox(const Plot& plot, float columns, float rows) {
  media::Image frame;  // no pixels: placeBlock reads only the size, in px at 720 rows
  frame.width = int(std::lround(columns));
  frame.height = int(std::lround(rows));
  return boxInImage(frame, plot, 1);
}

bool intersects(const PlotBox& a, const PlotBox& b) {
  return a.left < b.left + b.width && b.left < a.left + a.width && a.top < b.top + b.height &&
         b.top < a.top + a.height;
}

std::vector<Plot> stackPlots(std::vector<Plot> plots, int width, int height,
                             std::vector<std::size_t>* overflow, float scale) {
  constexpr float kGap = 16;  // px at 720 rows, the margin a plot keeps from the frame's edge
  scale = unitScale(height, scale);
  const float columns = float(width) / scale, rows = float(height) / scale;
  std::vector<float> reach(9, -1);  // per anchor: how far from its edge the stack reaches
  for (std::size_t k = 0; k < plots.size(); ++k) {
    Plot& p = plots[k];
    if (p.atGiven) continue;
    PlotBox box = plotBox(p, columns, rows);
    const int anchor = int(p.anchor), row = anchor / 3;
    if (reach[anchor] >= 0)  // the bottom row's stacks grow upward, the others downward
      box.top = row == 2 ? rows - reach[anchor] - kGap - box.height : reach[anchor] + kGap;
    reach[anchor] = row == 2 ? rows - box.top : box.top + box.height;
    if (overflow && (box.top < 0 || box.top + box.height > rows)) overflow->push_back(k);
    p.anchor = Overlay::Anchor::TopLeft;
    p.atGiven = true;
    p.at = {box.left, box.top};
  }
  return plots;
}

double relativeLuminance(const Eigen::Vector3f& srgb) {
  double l = 0;
  const double weight[3] = {0.2126, 0.7152, 0.0722};
  for (int k = 0; k < 3; ++k) {
    const double c = std::clamp(double(srgb[k]), 0.0, 1.0);
    l += weight[k] * (c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  }
  return l;
}

double contrastRatio(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double la = relativeLuminance(a), lb = relativeLuminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

Eigen::Vector3f panelOver(const Eigen::Vector4f& box, const Eigen::Vector3f& under) {
  return box.head<3>() * box[3] + under * (1 - box[3]);
}

namespace {

double leastContrast(const Eigen::Vector3f& ink, const std::vector<Eigen::Vector3f>& panels) {
  double least = 21;
  for (const Eigen::Vector3f& p : panels) least = std::min(least, contrastRatio(ink, p));
  return least;
}

}  // namespace

Eigen::Vector4f legibleInk(const Eigen::Vector4f& ink, const std::vector<Eigen::Vector3f>& panels) {
  const Eigen::Vector3f colour = ink.head<3>();
  const Eigen::Vector3f white = Eigen::Vector3f::Ones(), black = Eigen::Vector3f::Zero();
  const Eigen::Vector3f toward =
      leastContrast(white, panels) >= leastContrast(black, panels) ? white : black;
  constexpr int kSteps = 64;  // the mix's resolution: a shift of at most 1/64 more than needed
  for (int k = 0; k <= kSteps; ++k) {
    const float t = float(k) / kSteps;
    const Eigen::Vector3f mixed = (1 - t) * colour + t * toward;
    if (leastContrast(mixed, panels) >= kMinInkContrast || k == kSteps)
      return {mixed.x(), mixed.y(), mixed.z(), ink[3]};
  }
  return ink;  // not reached: k == kSteps returns
}

Plot withLegibleInk(Plot plot, const Eigen::Vector3f& top, const Eigen::Vector3f& bottom) {
  const std::vector<Eigen::Vector3f> panels = {panelOver(plot.boxColor, top),
                                               panelOver(plot.boxColor, bottom)};
  plot.color = legibleInk(plot.color, panels);
  plot.axisColor = legibleInk(plot.axisColor, panels);
  return plot;
}

}  // namespace flurry::render
