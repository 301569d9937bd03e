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

// Whether the plot fits the frame it is drawn on, width x height px: its size no larger than the
// frame and its `at` inside it, both in px at 720 rows (the frame is 720 x width / height by 720
// of them). BadInput at the plot's `size` or `at` key, with both figures.
Status checkPlotFits(const Plot& plot, int width, int height);

// The data area of a plot in image pixels (the box less its margins for the tick labels).
struct PlotArea {
  float left = 0, top = 0, width = 0, height = 0;
};
PlotArea plotArea(const media::Image& image, const Plot& plot);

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
void drawPlot(media::Image& image, Font& font, const PlotSeries& s, const Plot& plot, double now);

}  // namespace flurry::render
