// Axes of the report charts: nice ticks cover the data with round steps, tick labels print the
// exact tick values, and pixels map back to data.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "report/scale.hpp"
#include "report/text.hpp"

namespace prefpush::report {
namespace {

TEST(ReportAxes, NiceTicksCoverTheRangeWithOneTwoOrFiveSteps) {
  const double cases[][2] = {{0, 1},       {0.013, 0.0171}, {-6.02, 3.9},
                             {1000, 1010}, {5, 7023},       {-1e-3, 1e-3},
                             {3, 3},       {0, 0},          {1e300, 1.0000001e300}};
  for (const auto& c : cases) {
    const auto t = nice_ticks(c[0], c[1], 5);
    ASSERT_GE(t.size(), 2u) << c[0];
    const double step = t[1] - t[0];
    EXPECT_LE(t.front(), c[0] + 1e-9 * step) << c[0];  // (0.013 / 0.001) * 0.001 > 0.013
    EXPECT_GE(t.back(), c[1] - 1e-9 * step) << c[1];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-6 || std::fabs(mantissa - 2) < 1e-6 ||
                std::fabs(mantissa - 5) < 1e-6)
        << step;
    for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], step, 1e-9 * step);
    EXPECT_LE(t.size(), 12u);
  }
}

TEST(ReportAxes, NonFiniteInputGivesAUsableAxis) {
  const auto t = nice_ticks(std::numeric_limits<double>::quiet_NaN(), 1);
  ASSERT_GE(t.size(), 2u);
  EXPECT_TRUE(std::isfinite(t.front()) && std::isfinite(t.back()));
  Extent e;
  e.include(std::numeric_limits<double>::infinity());
  e.include(std::nan(""));
  EXPECT_TRUE(e.empty);
  e.include(2), e.include(-1);
  EXPECT_EQ(e.lo, -1);
  EXPECT_EQ(e.hi, 2);
}

TEST(ReportAxes, HugeRangesStayFinite) {
  const auto t = nice_ticks(-1e308, 1e308);
  ASSERT_GE(t.size(), 2u);
  for (double v : t) EXPECT_TRUE(std::isfinite(v));
  const LinearScale s{t.front(), t.back(), 0, 600};
  EXPECT_DOUBLE_EQ(s(0), 300);
  EXPECT_DOUBLE_EQ(s(1e308), 600);
  EXPECT_EQ(tick_label(1e308, 1e307), "1e+308");
  EXPECT_EQ(tick_label(std::nan(""), 1), "-");
}

TEST(ReportAxes, TickLabelsPrintTheTickExactly) {
  EXPECT_EQ(tick_label(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(tick_label(0.25, 0.25), "0.25");
  EXPECT_EQ(tick_label(2.5, 2.5), "2.5");
  EXPECT_EQ(tick_label(10000, 2), "10000");
  EXPECT_EQ(tick_label(1200, 200), "1200");
  EXPECT_EQ(tick_label(-1e-17, 0.5), "0.0");
  EXPECT_EQ(tick_label(0.0015, 0.0005), "0.0015");
  // Every tick of an axis reads back as its value.
  for (double lo : {-6.02, 0.013, 5.0, 1000.0})
    for (const double t : nice_ticks(lo, lo * 1.7 + 3, 6)) {
      const auto ticks = nice_ticks(lo, lo * 1.7 + 3, 6);
      const double step = ticks[1] - ticks[0];
      EXPECT_NEAR(std::stod(tick_label(t, step)), t, 1e-9 * step) << t;
    }
}

TEST(ReportAxes, ScaleMapsTheDomainOntoTheRange) {
  const LinearScale y{0, 10, 300, 20};  // y axes point down
  EXPECT_DOUBLE_EQ(y(0), 300);
  EXPECT_DOUBLE_EQ(y(10), 20);
  EXPECT_DOUBLE_EQ(y(2.5), 230);
  const LinearScale flat{3, 3, 0, 100};
  EXPECT_DOUBLE_EQ(flat(3), 50);
  EXPECT_EQ(px(-0.04), "0.0");
  EXPECT_EQ(px(12.345), "12.3");
  EXPECT_EQ(escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(label(std::nan("")), "-");
}

}  // namespace
}  // namespace prefpush::report
