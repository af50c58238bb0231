#pragma once
// What the report's charts share: the frame (plot area under a title and a legend), the axes
// with their ticks, and the legend. Used by xy_chart and bar_chart.
#include <optional>
#include <string>
#include <vector>

#include "report/scale.hpp"

namespace prefpush::report {

struct LegendItem {
  enum class Kind { line, dot, ring, cross, box };
  std::string name, colour;
  Kind kind = Kind::line;
  std::string dash;
  double x = 0, y = 0;  // placed by make_frame
};

struct Frame {
  int width = 640, height = 340;
  double left = 0, right = 0, top = 0, bottom = 0;  // the plot area in pixels
  std::string title, x_label, y_label;
  std::vector<LegendItem> legend;
};

// Lays the legend out in rows under the title and leaves the rest to the plot.
// `left_margin` is room for the y tick labels (bar charts need more for their category names).
Frame make_frame(int width, int height, const std::string& title, const std::string& x_label,
                 const std::string& y_label, std::vector<LegendItem> legend,
                 double left_margin = 62);

struct Axis {
  LinearScale scale;
  std::vector<double> ticks;
  double step = 1;
};

// Ticks for the extent (whole-number steps if `integer`), the domain widened to the outer
// ticks unless fixed ends are given (then ticks outside them are dropped).
Axis make_axis(const Extent& extent, bool integer, double r0, double r1,
               std::optional<double> fixed_lo = {}, std::optional<double> fixed_hi = {});

// <svg ...> with its <title>, the font and the plot's clip path "<id>-plot".
std::string open_svg(const Frame& f, const std::string& id, const std::string& title);
// Grid, ticks with labels, axis titles and the chart title.
std::string draw_axes(const Frame& f, const Axis& x, const Axis& y);
// Only the y axis (a bar chart's x axis holds categories, drawn by the chart).
std::string draw_value_axis_x(const Frame& f, const Axis& x);
std::string draw_legend(const Frame& f);

}  // namespace prefpush::report
