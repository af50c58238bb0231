#pragma once
// Reads the charts of a prefpush HTML report back into numbers the way a reader does: each
// axis is calibrated from its tick labels alone (value printed, pixel of the tick mark), then
// the pixels of a line, band or bar map back to data.
#include <pugixml.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace prefpush::svg_test {

// The <svg id="ID"> ... </svg> element of the page, parsed on its own (the page is HTML, each
// chart is well-formed XML).
inline pugi::xml_document chart(const std::string& html, const std::string& id) {
  const std::size_t at =
      html.find("<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" id=\"" + id + "\"");
  if (at == std::string::npos) throw std::runtime_error("no chart " + id);
  const std::size_t end = html.find("</svg>", at);
  if (end == std::string::npos) throw std::runtime_error("unterminated chart " + id);
  pugi::xml_document doc;
  const auto ok = doc.load_string(html.substr(at, end + 6 - at).c_str());
  if (!ok) throw std::runtime_error("chart " + id + " is not XML: " + ok.description());
  return doc;
}

// value = offset + slope * pixel, from the ticks of class "tick-x" or "tick-y".
struct AxisMap {
  double offset = 0, slope = 0;
  double value(double pixel) const { return offset + slope * pixel; }
};

inline AxisMap axis(const pugi::xml_node& svg, bool x_axis) {
  std::vector<std::pair<double, double>> ticks;  // (pixel, value)
  const std::string cls = x_axis ? "tick-x" : "tick-y";
  for (const auto& g : svg.select_nodes(("//g[@class='" + cls + "']").c_str())) {
    const auto line = g.node().child("line");
    const double pixel = line.attribute(x_axis ? "x1" : "y1").as_double();
    ticks.emplace_back(pixel, std::stod(g.node().child("text").text().get()));
  }
  if (ticks.size() < 2) throw std::runtime_error("fewer than two " + cls + " ticks");
  const auto [p0, v0] = ticks.front();
  const auto [p1, v1] = ticks.back();
  AxisMap m;
  m.slope = (v1 - v0) / (p1 - p0);
  m.offset = v0 - m.slope * p0;
  for (const auto& [p, v] : ticks)  // the labels are evenly spaced: one linear axis
    if (std::fabs(m.value(p) - v) > 0.15 * std::fabs(m.slope))
      throw std::runtime_error(cls + " ticks are not on one line");
  return m;
}

inline std::vector<std::pair<double, double>> parse_points(const std::string& text) {
  std::vector<std::pair<double, double>> out;
  std::string s = text;
  for (char& c : s)
    if (c == ',' || c == 'M' || c == 'L' || c == 'Z') c = ' ';
  std::istringstream in(s);
  double x = 0, y = 0;
  while (in >> x >> y) out.emplace_back(x, y);
  return out;
}

// Pixel points of every <polyline> (or band <path>) of a series, in document order.
inline std::vector<std::pair<double, double>> series_points(const pugi::xml_node& svg,
                                                            const std::string& element,
                                                            const std::string& series) {
  std::vector<std::pair<double, double>> out;
  for (const auto& n :
       svg.select_nodes(("//" + element + "[@data-series=\"" + series + "\"]").c_str())) {
    const auto pts =
        parse_points(n.node().attribute(element == "polyline" ? "points" : "d").value());
    out.insert(out.end(), pts.begin(), pts.end());
  }
  return out;
}

}  // namespace prefpush::svg_test
