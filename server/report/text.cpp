#include "report/text.hpp"

#include <cmath>
#include <cstdio>

namespace prefpush::report {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string px(double value) {
  char buf[32];
  // Avoid "-0.0", which parses fine but reads oddly.
  if (std::fabs(value) < 0.05) value = 0;
  std::snprintf(buf, sizeof buf, "%.1f", value);
  return buf;
}

std::string label(double value, int significant) {
  if (!std::isfinite(value)) return "-";
  if (value == 0) return "0";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, value);
  return buf;
}

std::string tick_label(double value, double step) {
  if (!std::isfinite(value)) return "-";
  if (std::fabs(value) >= 1e15 || !std::isfinite(step)) return label(value, 6);
  int decimals = 0;
  if (step > 0 && std::isfinite(step)) {
    decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    // 0.25 needs two decimals, 2.5 one: add one when the step is not a whole number of them.
    const double unit = std::pow(10.0, -std::max(decimals, 0));
    if (std::fabs(step / unit - std::round(step / unit)) > 1e-6) ++decimals;
  }
  if (decimals < 0) decimals = 0;
  if (decimals > 12) return label(value, 6);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s == "-0" || s.rfind("-0.", 0) == 0) {
    bool zero = true;
    for (char c : s) zero = zero && (c == '-' || c == '0' || c == '.');
    if (zero) s.erase(0, 1);
  }
  return s;
}

}  // namespace prefpush::report
