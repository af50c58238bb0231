#pragma once
// Text for the HTML/SVG reports: escaping and the two number formats (pixel coordinates,
// human labels). Numbers never depend on the locale.
#include <string>
#include <string_view>

namespace prefpush::report {

// Escapes & < > " ' for element text and attribute values alike.
std::string escape(std::string_view text);

// A pixel coordinate with one decimal ("12.3"); the reports' charts are read back at this
// precision by the tests.
std::string px(double value);

// A label: up to `significant` significant digits, no trailing zeros, "-" for NaN/inf.
std::string label(double value, int significant = 4);

// A tick label of an axis whose ticks are `step` apart: just the decimals the step needs, so
// round ticks print exactly ("0.25", "1200").
std::string tick_label(double value, double step);

}  // namespace prefpush::report
