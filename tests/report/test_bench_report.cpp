// The bench report from a hand-made bench JSON: a missing value (null, as NaN is written)
// breaks the line instead of drawing a wrong point, and a malformed document names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "report/bench_report.hpp"
#include "svg_reader.hpp"

namespace prefpush::report {
namespace {

nlohmann::json bench_json() {
  return {{"problem", "branin"},
          {"dim", 2},
          {"minimum", 0.397887},
          {"init", 2},
          {"iters", 3},
          {"seeds", {0, 1}},
          {"oracle_noise", 0},
          {"methods",
           {{{"name", "eubo"},
             {"runs", nlohmann::json::array({{}, {}})},
             {"mean_best_cost", {5.0, 3.0, nullptr, 1.0}},
             {"stderr_best_cost", {1, 1, 1, 0.5}},
             {"mean_best_cost_by_experiment", {9, 7, 5, 5, 3}},
             {"stderr_best_cost_by_experiment", {0, 0, 1, 1, 1}},
             {"mean_recommended_cost", 1.5},
             {"stderr_recommended_cost", 0.2},
             {"mean_experiments", 10}}}}};
}

TEST(BenchReportJson, ANullValueBreaksTheLine) {
  const std::string html = bench_report_html(bench_json());
  const auto svg = svg_test::chart(html, "by-duel");
  EXPECT_EQ(svg.select_nodes("//polyline[@data-series='eubo']").size(), 2u);
  const auto dy = svg_test::axis(svg, false);
  const auto pts = svg_test::series_points(svg, "polyline", "eubo");
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_NEAR(dy.value(pts[2].second), 1.0, 0.3 * std::fabs(dy.slope));
}

TEST(BenchReportJson, HugeCostsDrawFinitePixels) {
  auto j = bench_json();
  j["methods"][0]["mean_best_cost"] = {1e308, -1e308, 0, 1};
  j["methods"][0]["stderr_best_cost"] = {1e308, 0, 0, 0};
  const std::string html = bench_report_html(j);
  const auto svg = svg_test::chart(html, "by-duel");
  const auto pts = svg_test::series_points(svg, "polyline", "eubo");
  ASSERT_EQ(pts.size(), 4u);
  for (const auto& [x, y] : pts) EXPECT_TRUE(std::isfinite(x) && std::isfinite(y));
  EXPECT_EQ(html.find("nan"), std::string::npos);
  EXPECT_EQ(html.find("inf"), std::string::npos);
}

TEST(BenchReportJson, TheSummaryGivesTheShareOfPushesOnAFace) {
  nlohmann::json j = bench_json();
  EXPECT_NE(bench_report_html(j).find("<td class=\"num\">-</td></tr>"),
            std::string::npos);  // no field: "-"
  j["methods"][0]["share_on_a_face"] = 0.254;
  const std::string html = bench_report_html(j);
  EXPECT_NE(html.find("new pushes on a face"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">25 %</td></tr>"), std::string::npos);
}

TEST(BenchReportJson, MalformedDocumentsNameTheField) {
  auto j = bench_json();
  j["methods"][0].erase("mean_best_cost");
  EXPECT_THROW(bench_report_html(j), std::invalid_argument);
  j = bench_json();
  j["methods"] = nlohmann::json::array();
  try {
    bench_report_html(j);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("methods"), std::string::npos);
  }
  j = bench_json();
  j["methods"][0]["name"] = "<b>x</b>";
  EXPECT_EQ(bench_report_html(j).find("<b>"), std::string::npos);
}

}  // namespace
}  // namespace prefpush::report
