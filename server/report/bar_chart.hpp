#pragma once
// Horizontal bars as inline SVG, one row per category (e.g. the share of agreeing votes per
// subset of cost terms, or each method's recommended cost), with optional +- error whiskers.
// Bars start at 0; each is <rect class="bar" data-label="name">.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace prefpush::report {

struct Bar {
  std::string label;
  double value = 0;
  double error = NAN;  // whisker half-length; NaN = none
  std::string colour = "#0072B2";
  std::string note;  // tooltip and the text after the bar
};

struct BarChart {
  std::string id, title, x_label;
  std::vector<Bar> bars;
  std::optional<double> x_lo, x_hi;
  std::optional<double> x_ref;  // a dashed vertical line (e.g. share 0.5: a coin)
  std::string x_ref_name;
  int width = 640;
};

std::string render_svg(const BarChart& chart);

}  // namespace prefpush::report
