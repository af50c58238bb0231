#include "report/chart_frame.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report/text.hpp"

namespace prefpush::report {

Frame make_frame(int width, int height, const std::string& title, const std::string& x_label,
                 const std::string& y_label, std::vector<LegendItem> legend, double left_margin) {
  Frame f;
  f.width = width, f.height = height;
  f.title = title, f.x_label = x_label, f.y_label = y_label;
  f.left = left_margin;
  f.right = width - 16;
  double x = f.left, y = 38;
  for (auto& item : legend) {
    const double w = 40 + 7.0 * static_cast<double>(item.name.size());
    if (x + w > f.right && x > f.left) x = f.left, y += 17;
    item.x = x, item.y = y;
    x += w;
  }
  f.top = legend.empty() ? 30 : y + 14;
  f.bottom = height - (x_label.empty() ? 26 : 42);
  f.legend = std::move(legend);
  return f;
}

Axis make_axis(const Extent& extent, bool integer, double r0, double r1,
               std::optional<double> fixed_lo, std::optional<double> fixed_hi) {
  Axis a;
  double lo = extent.empty ? 0 : extent.lo, hi = extent.empty ? 1 : extent.hi;
  if (fixed_lo) lo = *fixed_lo;
  if (fixed_hi) hi = *fixed_hi;
  const int target = std::max(2, static_cast<int>(std::fabs(r1 - r0) / 70));
  a.ticks = nice_ticks(lo, hi, target);
  a.step = a.ticks.size() > 1 ? a.ticks[1] - a.ticks[0] : 1;
  if (integer && a.step < 1) {
    a.ticks.clear();
    for (double t = std::floor(lo); t <= std::ceil(hi) + 1e-9; t += 1) a.ticks.push_back(t);
    if (a.ticks.size() < 2) a.ticks.push_back(a.ticks.back() + 1);
    a.step = 1;
  }
  double d0 = a.ticks.front(), d1 = a.ticks.back();
  if (fixed_lo || fixed_hi) {
    if (fixed_lo) d0 = *fixed_lo;
    if (fixed_hi) d1 = *fixed_hi;
    std::vector<double> kept;
    for (double t : a.ticks)
      if (t >= d0 - 1e-9 * std::fabs(a.step) && t <= d1 + 1e-9 * std::fabs(a.step))
        kept.push_back(t);
    a.ticks = kept;
  }
  a.scale = {d0, d1, r0, r1};
  return a;
}

std::string open_svg(const Frame& f, const std::string& id, const std::string& title) {
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" id=\"" << escape(id)
    << "\" viewBox=\"0 0 " << f.width << " " << f.height << "\" width=\"" << f.width
    << "\" height=\"" << f.height << "\" role=\"img\" aria-label=\"" << escape(title)
    << "\" font-family=\"system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif\" "
       "font-size=\"12\">\n";
  o << "<title>" << escape(title) << "</title>\n";
  o << "<defs><clipPath id=\"" << escape(id) << "-plot\"><rect x=\"" << px(f.left) << "\" y=\""
    << px(f.top) << "\" width=\"" << px(f.right - f.left) << "\" height=\"" << px(f.bottom - f.top)
    << "\"/></clipPath></defs>\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << f.width << "\" height=\"" << f.height
    << "\" fill=\"#fff\"/>\n";
  o << "<text class=\"title\" x=\"" << px(f.left)
    << "\" y=\"18\" font-size=\"14\" "
       "font-weight=\"600\">"
    << escape(f.title) << "</text>\n";
  return o.str();
}

std::string draw_value_axis_x(const Frame& f, const Axis& x) {
  std::ostringstream o;
  for (double t : x.ticks) {
    const std::string p = px(x.scale(t));
    o << "<line class=\"grid\" x1=\"" << p << "\" x2=\"" << p << "\" y1=\"" << px(f.top)
      << "\" y2=\"" << px(f.bottom) << "\" stroke=\"#e6e6e6\"/>\n";
    o << "<g class=\"tick-x\"><line x1=\"" << p << "\" x2=\"" << p << "\" y1=\"" << px(f.bottom)
      << "\" y2=\"" << px(f.bottom + 4) << "\" stroke=\"#333\"/><text x=\"" << p << "\" y=\""
      << px(f.bottom + 16) << "\" text-anchor=\"middle\">" << tick_label(t, x.step)
      << "</text></g>\n";
  }
  if (!f.x_label.empty())
    o << "<text class=\"x-label\" x=\"" << px((f.left + f.right) / 2) << "\" y=\""
      << px(f.bottom + 34) << "\" text-anchor=\"middle\">" << escape(f.x_label) << "</text>\n";
  o << "<line x1=\"" << px(f.left) << "\" x2=\"" << px(f.right) << "\" y1=\"" << px(f.bottom)
    << "\" y2=\"" << px(f.bottom) << "\" stroke=\"#333\"/>\n";
  return o.str();
}

std::string draw_axes(const Frame& f, const Axis& x, const Axis& y) {
  std::ostringstream o;
  o << draw_value_axis_x(f, x);
  for (double t : y.ticks) {
    const std::string p = px(y.scale(t));
    o << "<line class=\"grid\" x1=\"" << px(f.left) << "\" x2=\"" << px(f.right) << "\" y1=\"" << p
      << "\" y2=\"" << p << "\" stroke=\"#e6e6e6\"/>\n";
    o << "<g class=\"tick-y\"><line x1=\"" << px(f.left - 4) << "\" x2=\"" << px(f.left)
      << "\" y1=\"" << p << "\" y2=\"" << p << "\" stroke=\"#333\"/><text x=\"" << px(f.left - 7)
      << "\" y=\"" << px(y.scale(t) + 4) << "\" text-anchor=\"end\">" << tick_label(t, y.step)
      << "</text></g>\n";
  }
  if (!f.y_label.empty()) {
    const double cy = (f.top + f.bottom) / 2;
    o << "<text class=\"y-label\" x=\"14\" y=\"" << px(cy) << "\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 14 " << px(cy) << ")\">" << escape(f.y_label) << "</text>\n";
  }
  o << "<line x1=\"" << px(f.left) << "\" x2=\"" << px(f.left) << "\" y1=\"" << px(f.top)
    << "\" y2=\"" << px(f.bottom) << "\" stroke=\"#333\"/>\n";
  return o.str();
}

std::string draw_legend(const Frame& f) {
  std::ostringstream o;
  o << "<g class=\"legend\">\n";
  for (const auto& item : f.legend) {
    const double x = item.x, y = item.y;
    o << "<g class=\"legend-item\">";
    switch (item.kind) {
      case LegendItem::Kind::line:
        o << "<line x1=\"" << px(x) << "\" x2=\"" << px(x + 22) << "\" y1=\"" << px(y - 4)
          << "\" y2=\"" << px(y - 4) << "\" stroke=\"" << item.colour << "\" stroke-width=\"2\"";
        if (!item.dash.empty()) o << " stroke-dasharray=\"" << item.dash << "\"";
        o << "/>";
        break;
      case LegendItem::Kind::dot:
        o << "<circle cx=\"" << px(x + 11) << "\" cy=\"" << px(y - 4) << "\" r=\"4\" fill=\""
          << item.colour << "\"/>";
        break;
      case LegendItem::Kind::ring:
        o << "<circle cx=\"" << px(x + 11) << "\" cy=\"" << px(y - 4)
          << "\" r=\"4.5\" fill=\"none\" stroke-width=\"2\" stroke=\"" << item.colour << "\"/>";
        break;
      case LegendItem::Kind::cross:
        o << "<path d=\"M" << px(x + 7) << "," << px(y - 8) << " L" << px(x + 15) << "," << px(y)
          << " M" << px(x + 7) << "," << px(y) << " L" << px(x + 15) << "," << px(y - 8)
          << "\" stroke=\"" << item.colour << "\" stroke-width=\"2\"/>";
        break;
      case LegendItem::Kind::box:
        o << "<rect x=\"" << px(x + 4) << "\" y=\"" << px(y - 10) << "\" width=\"14\" "
          << "height=\"12\" fill=\"" << item.colour << "\" fill-opacity=\"0.3\"/>";
        break;
    }
    o << "<text x=\"" << px(x + 27) << "\" y=\"" << px(y) << "\">" << escape(item.name)
      << "</text></g>\n";
  }
  o << "</g>\n";
  return o.str();
}

}  // namespace prefpush::report
