#include "report/bar_chart.hpp"

#include <algorithm>
#include <sstream>

#include "report/chart_frame.hpp"
#include "report/text.hpp"

namespace prefpush::report {

std::string render_svg(const BarChart& c) {
  const double row = 24;
  std::size_t longest = 4, longest_note = 4;
  for (const auto& b : c.bars) {
    longest = std::max(longest, b.label.size());
    longest_note = std::max(longest_note, b.note.size());
  }
  const double left = std::min(260.0, 16 + 6.8 * static_cast<double>(longest));
  std::vector<LegendItem> legend;
  if (c.x_ref) legend.push_back({c.x_ref_name, "#555555", LegendItem::Kind::line, "4 3"});
  const int height =
      static_cast<int>(row * static_cast<double>(std::max<std::size_t>(1, c.bars.size())) +
                       (legend.empty() ? 30 : 52) + (c.x_label.empty() ? 30 : 46));
  Frame f = make_frame(c.width, height, c.title, c.x_label, "", legend, left);
  // Room for the value after the longest bar.
  f.right -= std::min(240.0, 12 + 6.6 * static_cast<double>(longest_note));

  Extent ex;
  ex.include(0);
  for (const auto& b : c.bars) {
    ex.include(b.value);
    if (std::isfinite(b.error)) ex.include(b.value + b.error), ex.include(b.value - b.error);
  }
  if (c.x_ref) ex.include(*c.x_ref);
  const Axis ax = make_axis(ex, false, f.left, f.right, c.x_lo, c.x_hi);
  const auto& sx = ax.scale;

  std::ostringstream o;
  o << open_svg(f, c.id, c.title) << draw_value_axis_x(f, ax);
  for (std::size_t i = 0; i < c.bars.size(); ++i) {
    const Bar& b = c.bars[i];
    const double y = f.top + row * static_cast<double>(i);
    const double x0 = sx(std::min(0.0, b.value)), x1 = sx(std::max(0.0, b.value));
    o << "<text class=\"category\" x=\"" << px(f.left - 8) << "\" y=\"" << px(y + row / 2 + 4)
      << "\" text-anchor=\"end\">" << escape(b.label) << "</text>\n";
    if (!std::isfinite(b.value)) continue;
    o << "<rect class=\"bar\" data-label=\"" << escape(b.label) << "\" x=\"" << px(x0) << "\" y=\""
      << px(y + 4) << "\" width=\"" << px(std::max(0.0, x1 - x0)) << "\" height=\"" << px(row - 8)
      << "\" fill=\"" << b.colour << "\">";
    if (!b.note.empty()) o << "<title>" << escape(b.note) << "</title>";
    o << "</rect>\n";
    double end = x1;
    if (std::isfinite(b.error)) {
      const double e0 = sx(b.value - b.error), e1 = sx(b.value + b.error), cy = y + row / 2;
      o << "<path class=\"whisker\" d=\"M" << px(e0) << "," << px(cy) << " L" << px(e1) << ","
        << px(cy) << " M" << px(e0) << "," << px(cy - 4) << " L" << px(e0) << "," << px(cy + 4)
        << " M" << px(e1) << "," << px(cy - 4) << " L" << px(e1) << "," << px(cy + 4)
        << "\" stroke=\"#222\" stroke-width=\"1.2\" fill=\"none\"/>\n";
      end = std::max(end, e1);
    }
    o << "<text class=\"value\" x=\"" << px(end + 5) << "\" y=\"" << px(y + row / 2 + 4) << "\">"
      << escape(b.note.empty() ? label(b.value) : b.note) << "</text>\n";
  }
  if (c.x_ref) {
    const std::string p = px(sx(*c.x_ref));
    o << "<line class=\"ref\" x1=\"" << p << "\" x2=\"" << p << "\" y1=\"" << px(f.top)
      << "\" y2=\"" << px(f.bottom) << "\" stroke=\"#555\" stroke-dasharray=\"4 3\"/>\n";
  }
  o << "<line x1=\"" << px(f.left) << "\" x2=\"" << px(f.left) << "\" y1=\"" << px(f.top)
    << "\" y2=\"" << px(f.bottom) << "\" stroke=\"#333\"/>\n";
  o << draw_legend(f) << "</svg>\n";
  return o.str();
}

}  // namespace prefpush::report
