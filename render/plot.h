// A chart over the frame: a series against time (energy, strain, ...) as a polyline with axes,
// tick labels and a cursor at the frame's time, drawn on the CPU after read-back like the text
// (render/text.h). The series is the whole clip's, known before the first frame.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/error.h"
#include "media/image.h"
#include "render/text.h"
#include "render/view.h"

namespace flurry::render {

struct PlotSeries {
  std::vector<double> t, y;  // s, and the value at each time (ascending t)
};

// A plot's sizes and `at` are in px at 720 rows: `scale` image px each (a frame's height / 720,
// taken for a scale of 0; a --compare or --sheet tile's is its text scale, pipeline/tile_layout.h,
// so that a chart that fits the frame fits its tile).
//
// Whether the plot fits the frame it is drawn on, width x height px: its size no larger than the
// frame and its `at` inside it, both in px at 720 rows (the frame is width / scale by
// height / scale of them). BadInput at the plot's `size` or `at` key, with both figures.
Status checkPlotFits(const Plot& plot, int width, int height, float scale = 0);

// Sizes of a chart's text, px at 720 rows like an overlay's: they scale with the frame, so that
// a draft (640x360) chart is the final one at half size, its digits and capitals 10 px tall at half
// coverage (at least 10 px, issue 30: at 15 and 17 px they were 6 px tall at draft and hard to
// read).
inline constexpr float kPlotTickLabelSize = 32, kPlotTitleSize = 32;

// The data area of a plot in image pixels (the box less its margins for the tick labels).
struct PlotArea {
  float left = 0, top = 0, width = 0, height = 0;
};
// `marginLeft`: px at 720 rows left of the area for the tick labels, at least the default's
// (3.6 labels' heights); drawPlot widens it to its widest label.
PlotArea plotArea(const media::Image& image, const Plot& plot, float scale = 0,
                  float marginLeft = 0);

// A plot's whole box, px at 720 rows, on a frame `columns` x `rows` px at 720 rows.
struct PlotBox {
  float left = 0, top = 0, width = 0, height = 0;
};
PlotBox plotBox(const Plot& plot, float columns, float rows = 720);
bool intersects(const PlotBox& a, const PlotBox& b);

// The plots laid out on a width x height frame: those sharing an anchor (and not placed by `at`)
// are stacked away from the frame's edge, the first at the anchor, each next one beyond the
// previous with a margin between, each then placed by its `at` (its top-left corner). Issue 30:
// two top_right plots were drawn over each other, silently. A stack longer than the frame is
// kept stacked, its last plots partly out of the frame, and named in `overflow`.
std::vector<Plot> stackPlots(std::vector<Plot> plots, int width, int height,
                             std::vector<std::size_t>* overflow = nullptr, float scale = 0);

// WCAG 2's contrast: relative luminance of an sRGB colour (each channel linearised), and the
// ratio (L1 + 0.05) / (L2 + 0.05) of the lighter to the darker, 1 to 21.
inline constexpr double kMinInkContrast = 4.5;  // WCAG's figure for normal text
double relativeLuminance(const Eigen::Vector3f& srgb);
double contrastRatio(const Eigen::Vector3f& a, const Eigen::Vector3f& b);

// The panel's colour over `under`: the translucent box blended as the pixels are (in sRGB).
Eigen::Vector3f panelOver(const Eigen::Vector4f& box, const Eigen::Vector3f& under);

// `ink` mixed toward white or black (whichever contrasts more) by the least multiple of 1/64
// that reaches kMinInkContrast against every one of `panels`: a chart's blue on a panel over a
// light background was 1.1:1 (issue 30). An ink that already reaches it is returned as is.
Eigen::Vector4f legibleInk(const Eigen::Vector4f& ink, const std::vector<Eigen::Vector3f>& panels);

// The plot with its curve and axis inks legible on its panel over a background from `top` to
// `bottom` (a gradient's ends; equal for a flat colour).
Plot withLegibleInk(Plot plot, const Eigen::Vector3f& top, const Eigen::Vector3f& bottom);

// The axis range of y: its extent padded by 5%, or +-1 around a constant series.
std::pair<double, double> plotRange(const std::vector<double>& y);

// A tick's number with the digits its step needs: ticks 0.999998 and 0.999999 of a nearly
// constant energy read as such, not all as "1" (as "%.3g" wrote them).
std::string tickLabel(double v, double step);

// The series' points in image pixels within `area` (t from its first to its last time).
std::vector<Eigen::Vector2f> plotPolyline(const PlotSeries& s, const PlotArea& area);

// An anti-aliased line of `width` px from a to b, blended over the image.
void drawLine(media::Image& image, Eigen::Vector2f a, Eigen::Vector2f b,
              const Eigen::Vector4f& colour, float width);

// The whole plot: box, axes, ticks with labels, the polyline, and the cursor at time `now`.
void drawPlot(media::Image& image, Font& font, const PlotSeries& s, const Plot& plot, double now,
              float scale = 0);

}  // namespace flurry::render
