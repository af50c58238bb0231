#pragma once
// An x-y chart as inline SVG: lines with an optional band (mean +- s.e.), point sets (a
// scatter), vertical highlight bands at chosen x (e.g. the duels a vote disagreed with) and
// dashed reference lines. Every tick is <g class="tick-x|tick-y"><line/><text>value</text></g>
// and every line <polyline data-series="name" points="x,y ...">, so a reader (or a test) maps
// pixels back to data from the labels alone.
#include <optional>
#include <string>
#include <vector>

namespace prefpush::report {

struct LineSeries {
  std::string name;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  // band around the line; empty = none
  int colour = 0;
  bool markers = false;  // a dot at every point
};

struct PointSet {
  enum class Shape { dot, ring, cross };
  std::string name;
  std::vector<double> x, y;
  std::vector<std::string> notes;  // a <title> tooltip per point (may be empty)
  std::string colour = "#0072B2";
  Shape shape = Shape::dot;
  double radius = 3.5;
};

struct RefLine {
  std::string name;
  double y = 0;
};

struct XYChart {
  std::string id;  // unique in the page (clip path)
  std::string title, x_label, y_label;
  std::vector<LineSeries> lines;
  std::vector<PointSet> points;
  std::vector<double> x_marks;  // vertical bands one x unit wide, centred on each value
  std::string x_marks_name;     // legend entry of the bands
  std::string x_marks_colour = "#D55E00";
  std::vector<RefLine> y_refs;
  std::optional<double> y_lo, y_hi;  // fixed ends of the y domain
  bool integer_x = false;            // ticks at whole numbers only
  bool diagonal = false;             // the y = x line (learned against designed)
  int width = 640, height = 340;
};

std::string render_svg(const XYChart& chart);

}  // namespace prefpush::report
