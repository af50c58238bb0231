#include "report/xy_chart.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report/chart_frame.hpp"
#include "report/palette.hpp"
#include "report/text.hpp"

namespace prefpush::report {
namespace {

bool finite(double v) {
  return std::isfinite(v);
}

// Points "x,y x,y" of the finite pairs, split where a value is missing.
std::vector<std::string> segments(const std::vector<double>& x, const std::vector<double>& y,
                                  const LinearScale& sx, const LinearScale& sy) {
  std::vector<std::string> out;
  std::string cur;
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(x[i]) || !finite(y[i])) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
      continue;
    }
    if (!cur.empty()) cur += ' ';
    cur += px(sx(x[i])) + "," + px(sy(y[i]));
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::string band_path(const LineSeries& s, const LinearScale& sx, const LinearScale& sy) {
  const std::size_t n = std::min({s.x.size(), s.lo.size(), s.hi.size()});
  std::string d;
  std::vector<std::size_t> ok;
  for (std::size_t i = 0; i < n; ++i)
    if (finite(s.x[i]) && finite(s.lo[i]) && finite(s.hi[i])) ok.push_back(i);
  if (ok.empty()) return d;
  for (std::size_t k = 0; k < ok.size(); ++k)
    d += (k ? " L" : "M") + px(sx(s.x[ok[k]])) + "," + px(sy(s.hi[ok[k]]));
  for (std::size_t k = ok.size(); k-- > 0;)
    d += " L" + px(sx(s.x[ok[k]])) + "," + px(sy(s.lo[ok[k]]));
  return d + " Z";
}

std::string shape(const PointSet& p, double cx, double cy) {
  const std::string x = px(cx), y = px(cy), r = px(p.radius);
  switch (p.shape) {
    case PointSet::Shape::ring:
      return "<circle cx=\"" + x + "\" cy=\"" + y + "\" r=\"" + px(p.radius + 1.5) +
             "\" fill=\"none\" stroke=\"" + p.colour + "\" stroke-width=\"2\"";
    case PointSet::Shape::cross: {
      const double h = p.radius;
      return "<path d=\"M" + px(cx - h) + "," + px(cy - h) + " L" + px(cx + h) + "," + px(cy + h) +
             " M" + px(cx - h) + "," + px(cy + h) + " L" + px(cx + h) + "," + px(cy - h) +
             "\" stroke=\"" + p.colour + "\" stroke-width=\"2\" data-x=\"" + x + "\" data-y=\"" +
             y + "\"";
    }
    default:
      return "<circle cx=\"" + x + "\" cy=\"" + y + "\" r=\"" + r + "\" fill=\"" + p.colour +
             "\" fill-opacity=\"0.8\"";
  }
}

}  // namespace

std::string render_svg(const XYChart& c) {
  Extent ex, ey;
  for (const auto& s : c.lines) {
    for (double v : s.x) ex.include(v);
    for (double v : s.y) ey.include(v);
    for (double v : s.lo) ey.include(v);
    for (double v : s.hi) ey.include(v);
  }
  for (const auto& p : c.points) {
    for (double v : p.x) ex.include(v);
    for (double v : p.y) ey.include(v);
  }
  for (double v : c.x_marks) ex.include(v);
  // Whole-number x with marks or points: half a unit of room, so the first and last are whole.
  if (c.integer_x && !ex.empty && (!c.x_marks.empty() || !c.points.empty()))
    ex.include(ex.lo - 0.5), ex.include(ex.hi + 0.5);
  for (const auto& r : c.y_refs) ey.include(r.y);
  if (c.diagonal && !ex.empty && !ey.empty) {
    ex.include(ey.lo), ex.include(ey.hi);
    ey.include(ex.lo), ey.include(ex.hi);
  }
  if (c.y_lo) ey.include(*c.y_lo);
  if (c.y_hi) ey.include(*c.y_hi);

  std::vector<LegendItem> legend;
  for (std::size_t i = 0; i < c.lines.size(); ++i)
    legend.push_back({c.lines[i].name, colour(c.lines[i].colour), LegendItem::Kind::line,
                      dash(c.lines[i].colour)});
  for (const auto& p : c.points)
    if (!p.name.empty())
      legend.push_back({p.name, p.colour,
                        p.shape == PointSet::Shape::dot    ? LegendItem::Kind::dot
                        : p.shape == PointSet::Shape::ring ? LegendItem::Kind::ring
                                                           : LegendItem::Kind::cross,
                        ""});
  if (!c.x_marks.empty() && !c.x_marks_name.empty())
    legend.push_back({c.x_marks_name, c.x_marks_colour, LegendItem::Kind::box, ""});
  for (const auto& r : c.y_refs)
    legend.push_back({r.name, "#555555", LegendItem::Kind::line, "4 3"});

  Frame f = make_frame(c.width, c.height, c.title, c.x_label, c.y_label, legend);
  Axis ax = make_axis(ex, c.integer_x, f.left, f.right);
  Axis ay = make_axis(ey, false, f.bottom, f.top, c.y_lo, c.y_hi);
  if (c.diagonal) {  // the same ticks on both axes, so y = x is the diagonal it looks like
    const double lo = std::min(ax.ticks.front(), ay.ticks.front());
    const double hi = std::max(ax.ticks.back(), ay.ticks.back());
    Extent e;
    e.include(lo), e.include(hi);
    ax = make_axis(e, false, f.left, f.right);
    ay = make_axis(e, false, f.bottom, f.top);
  }
  const LinearScale& sx = ax.scale;
  const LinearScale& sy = ay.scale;

  std::ostringstream o;
  o << open_svg(f, c.id, c.title);
  o << draw_axes(f, ax, ay);
  o << "<g clip-path=\"url(#" << escape(c.id) << "-plot)\">\n";
  // Highlights first, under everything.
  const double unit = c.integer_x ? 1.0 : (ax.ticks.back() - ax.ticks.front()) / 100.0;
  for (double v : c.x_marks) {
    if (!finite(v)) continue;
    const double x0 = sx(v - unit / 2), x1 = sx(v + unit / 2);
    o << "<rect class=\"mark\" data-x=\"" << label(v, 10) << "\" x=\"" << px(x0) << "\" y=\""
      << px(f.top) << "\" width=\"" << px(std::max(1.0, x1 - x0)) << "\" height=\""
      << px(f.bottom - f.top) << "\" fill=\"" << c.x_marks_colour << "\" fill-opacity=\"0.18\"/>\n";
  }
  if (c.diagonal)
    o << "<line class=\"diagonal\" x1=\"" << px(sx(ax.ticks.front())) << "\" y1=\""
      << px(sy(ax.ticks.front())) << "\" x2=\"" << px(sx(ax.ticks.back())) << "\" y2=\""
      << px(sy(ax.ticks.back())) << "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n";
  for (const auto& r : c.y_refs)
    o << "<line class=\"ref\" data-name=\"" << escape(r.name) << "\" x1=\"" << px(f.left)
      << "\" x2=\"" << px(f.right) << "\" y1=\"" << px(sy(r.y)) << "\" y2=\"" << px(sy(r.y))
      << "\" stroke=\"#555\" stroke-dasharray=\"4 3\"/>\n";
  for (const auto& s : c.lines) {
    if (s.lo.empty()) continue;
    const std::string d = band_path(s, sx, sy);
    if (!d.empty())
      o << "<path class=\"band\" data-series=\"" << escape(s.name) << "\" d=\"" << d << "\" fill=\""
        << colour(s.colour) << "\" fill-opacity=\"0.18\" stroke=\"none\"/>\n";
  }
  for (const auto& s : c.lines) {
    for (const std::string& pts : segments(s.x, s.y, sx, sy)) {
      o << "<polyline class=\"line\" data-series=\"" << escape(s.name) << "\" points=\"" << pts
        << "\" fill=\"none\" stroke=\"" << colour(s.colour) << "\" stroke-width=\"2\"";
      if (!dash(s.colour).empty()) o << " stroke-dasharray=\"" << dash(s.colour) << "\"";
      o << "/>\n";
    }
    if (s.markers)
      for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
        if (finite(s.x[i]) && finite(s.y[i]))
          o << "<circle cx=\"" << px(sx(s.x[i])) << "\" cy=\"" << px(sy(s.y[i]))
            << "\" r=\"2.5\" fill=\"" << colour(s.colour) << "\"/>\n";
  }
  o << "</g>\n";  // points are not clipped: a mark on the frame shows whole
  for (const auto& p : c.points) {
    o << "<g class=\"points\" data-series=\"" << escape(p.name) << "\">\n";
    for (std::size_t i = 0; i < std::min(p.x.size(), p.y.size()); ++i) {
      if (!finite(p.x[i]) || !finite(p.y[i])) continue;
      o << shape(p, sx(p.x[i]), sy(p.y[i]));
      if (i < p.notes.size() && !p.notes[i].empty())
        o << "><title>" << escape(p.notes[i]) << "</title>"
          << (p.shape == PointSet::Shape::cross ? "</path>" : "</circle>") << "\n";
      else
        o << "/>\n";
    }
    o << "</g>\n";
  }
  o << draw_legend(f);
  o << "</svg>\n";
  return o.str();
}

}  // namespace prefpush::report
