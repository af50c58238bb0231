// `prefpush bench --report FILE.html` run as a process: the page is self-contained, and its
// charts read back (axes calibrated from their tick labels) give the bench JSON's numbers;
// output paths that cannot be written are refused before the run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_process.hpp"
#include "svg_reader.hpp"

namespace prefpush {
namespace {

using cli_test::Result;

std::string temp_path(const std::string& name) {
  return "/tmp/prefpush_report_" + std::to_string(getpid()) + "_" + name;
}

// Pixel rounding (0.05 px) on both ends of the calibration and on the point: well under 0.3 px.
void expect_near_px(double got, double want, double slope, const std::string& what) {
  EXPECT_NEAR(got, want, 0.3 * std::fabs(slope)) << what;
}

TEST(BenchReport, ChartsReadBackToTheJsonAndThePageIsSelfContained) {
  const std::string json_file = temp_path("bench.json"), html_file = temp_path("bench.html");
  const Result r = cli_test::run_prefpush(
      "bench", {"--problem", "forrester", "--methods", "random,hb-ei", "--seeds", "3", "--init",
                "2", "--iters", "4", "--json", json_file, "--report", html_file});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(cli_test::slurp(json_file));
  const std::string html = cli_test::slurp(html_file);
  unlink(json_file.c_str());
  unlink(html_file.c_str());
  ASSERT_FALSE(html.empty());

  // Nothing to fetch, nothing to run: the only URL is the SVG namespace.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("href="), std::string::npos);
  std::string stripped = html;
  for (std::size_t at; (at = stripped.find("http://www.w3.org/2000/svg")) != std::string::npos;)
    stripped.erase(at, 26);
  EXPECT_EQ(stripped.find("http"), std::string::npos);
  EXPECT_NE(html.find("@media print"), std::string::npos);

  const auto by_duel = svg_test::chart(html, "by-duel");
  const auto by_push = svg_test::chart(html, "by-push");
  const auto dx = svg_test::axis(by_duel, true), dy = svg_test::axis(by_duel, false);
  const auto px = svg_test::axis(by_push, true), py = svg_test::axis(by_push, false);
  ASSERT_EQ(j["methods"].size(), 2u);
  // The by-push chart starts at the last initial push, the same for every run.
  const std::size_t first_push = j["methods"][0]["runs"][0]["experiments"][0].get<std::size_t>();
  ASSERT_EQ(first_push, 4u);  // 2 initial duels of 2 new points
  for (const auto& m : j["methods"]) {
    const std::string name = m["name"];
    const auto mean = m["mean_best_cost"].get<std::vector<double>>();
    const auto se = m["stderr_best_cost"].get<std::vector<double>>();
    const auto line = svg_test::series_points(by_duel, "polyline", name);
    ASSERT_EQ(line.size(), mean.size()) << name;  // iterations 0..T
    for (std::size_t k = 0; k < mean.size(); ++k) {
      expect_near_px(dx.value(line[k].first), static_cast<double>(k), dx.slope, name + " x");
      expect_near_px(dy.value(line[k].second), mean[k], dy.slope, name + " mean");
    }
    // The band: mean + se along the top, back along mean - se.
    const auto band = svg_test::series_points(by_duel, "path", name);
    ASSERT_EQ(band.size(), 2 * mean.size()) << name;
    for (std::size_t k = 0; k < mean.size(); ++k) {
      expect_near_px(dy.value(band[k].second), mean[k] + se[k], dy.slope, name + " upper");
      expect_near_px(dy.value(band[2 * mean.size() - 1 - k].second), mean[k] - se[k], dy.slope,
                     name + " lower");
    }
    const auto mean_push = m["mean_best_cost_by_experiment"].get<std::vector<double>>();
    const auto push_line = svg_test::series_points(by_push, "polyline", name);
    ASSERT_EQ(push_line.size(), mean_push.size() - (first_push - 1)) << name;
    for (std::size_t k = 0; k < push_line.size(); ++k) {
      const std::size_t n = first_push + k;  // pushes run
      expect_near_px(px.value(push_line[k].first), static_cast<double>(n), px.slope,
                     name + " push");
      expect_near_px(py.value(push_line[k].second), mean_push[n - 1], py.slope, name + " by push");
    }
  }
  // The known minimum as a reference line at its value.
  const auto ref = by_duel.select_node("//line[@class='ref']").node();
  ASSERT_TRUE(ref);
  expect_near_px(dy.value(ref.attribute("y1").as_double()), j["minimum"].get<double>(), dy.slope,
                 "minimum");
  // One bar per method, its length the mean recommended cost (from 0).
  const auto rec = svg_test::chart(html, "recommended");
  const auto rx = svg_test::axis(rec, true);
  for (const auto& m : j["methods"]) {
    const auto bar =
        rec.select_node(("//rect[@data-label='" + m["name"].get<std::string>() + "']").c_str())
            .node();
    ASSERT_TRUE(bar) << m["name"];
    const double x = bar.attribute("x").as_double(), w = bar.attribute("width").as_double();
    const double value = m["mean_recommended_cost"].get<double>();
    expect_near_px(rx.value(value < 0 ? x : x + w), value, rx.slope, "recommended");
    expect_near_px(rx.value(value < 0 ? x + w : x), 0.0, rx.slope, "bar origin");
  }
}

TEST(BenchReport, UnwritablePathsAreRefusedBeforeTheRun) {
  const std::vector<std::string> run = {"--problem", "forrester", "--methods", "random",  "--seeds",
                                        "1",         "--init",    "2",         "--iters", "1"};
  const std::string same = temp_path("same.out");
  const std::vector<std::vector<std::string>> bad = {
      {"--report", "/nonexistent-dir/x.html"},
      {"--report", "/tmp"},  // a directory
      {"--report", ""},
      {"--json", same, "--report", same},
      {"--json", same, "--report", "/tmp/./" + same.substr(5)},  // the same file spelt otherwise
      {"--json", "/nonexistent-dir/x.json", "--report", temp_path("unused.html")},
  };
  for (const auto& extra : bad) {
    std::vector<std::string> args = run;
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = cli_test::run_prefpush("bench", args);
    EXPECT_EQ(r.code, 2) << extra[1];
    EXPECT_EQ(cli_test::lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("prefpush bench:"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("iteration"), std::string::npos) << "ran before refusing: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  unlink(same.c_str());
  unlink(temp_path("unused.html").c_str());
}

}  // namespace
}  // namespace prefpush
