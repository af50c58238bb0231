// `prefpush analyse --report FILE.html` on a database written by an in-process server: the page
// is self-contained and its charts read back (axes calibrated from their tick labels) to the
// analysis JSON written by the same run; unwritable paths are refused before the analysis.
#include <cmath>
#include <set>

#include "../report/svg_reader.hpp"
#include "../server/test_support.hpp"
#include "cli_process.hpp"

using namespace prefpush;
using cli_test::run_prefpush;
using test::json;

namespace {

class AnalyseReportCli : public test::ApiFixture {
 protected:
  std::int64_t id = 0;
  void SetUp() override {
    id = make_campaign({{"name", "sim"}, {"budget", 8}, {"init_duels", 2}, {"seed", 4}});
    for (int i = 0; i < 8; ++i) {
      const json d = next(id, srv.admin)["duel"];
      const std::string better = d["a"]["cost"] < d["b"]["cost"] ? "a" : "b";
      // Two votes against the designed cost, one tie.
      const std::string o = i == 3               ? "tie"
                            : (i == 2 || i == 6) ? (better == "a" ? "b" : "a")
                                                 : better;
      ASSERT_EQ(vote(d["id"], srv.admin, o, "r" + std::to_string(i)).status, 201);
    }
    srv.idle();
    srv.server.reset();  // the CLI reads the file alone
  }
};

constexpr double kPx = 0.3;

TEST_F(AnalyseReportCli, ReportChartsReadBackToTheAnalysisJson) {
  const std::string out = srv.dir + "/a.json", html_file = srv.dir + "/a.html";
  const auto r =
      run_prefpush("analyse", {"--db", srv.db, "--campaign", std::to_string(id), "--weights",
                               "0.1,1,1", "--json", out, "--report", html_file});
  ASSERT_EQ(r.code, 0) << r.err;
  const json a = json::parse(cli_test::slurp(out));
  const std::string html = cli_test::slurp(html_file);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  ASSERT_EQ(a["designed"]["disagree"], 2);
  ASSERT_EQ(a["designed"]["tie"], 1);

  const auto agree = svg_test::chart(html, "agreement");
  const auto ax = svg_test::axis(agree, true);
  std::set<double> want, shaded;
  for (const auto& row : a["designed"]["by_iteration"])
    if (row["outcome"] == "disagree") want.insert(row["iteration"].get<double>());
  for (const auto& m : agree.select_nodes("//rect[@class='mark']")) {
    const double x = m.node().attribute("x").as_double(),
                 w = m.node().attribute("width").as_double();
    shaded.insert(std::round(ax.value(x + w / 2)));
  }
  EXPECT_EQ(shaded, want);

  // Learned against designed: every push with both costs, at its costs.
  const auto sc = svg_test::chart(html, "learned-designed");
  const auto sx = svg_test::axis(sc, true), sy = svg_test::axis(sc, false);
  std::vector<std::pair<double, double>> dots;
  for (const auto& c : sc.select_nodes("//g[@data-series='push']/circle"))
    dots.emplace_back(c.node().attribute("cx").as_double(), c.node().attribute("cy").as_double());
  std::size_t k = 0;
  for (const auto& e : a["experiments"]) {
    if (!e["designed_cost"].is_number() || !e["learned_cost"].is_number()) continue;
    ASSERT_LT(k, dots.size());
    EXPECT_NEAR(sx.value(dots[k].first), e["designed_cost"].get<double>(),
                kPx * std::fabs(sx.slope));
    EXPECT_NEAR(sy.value(dots[k].second), e["learned_cost"].get<double>(),
                kPx * std::fabs(sy.slope));
    ++k;
  }
  EXPECT_EQ(k, dots.size());
  EXPECT_GT(k, 0u);
}

TEST_F(AnalyseReportCli, UnwritableReportPathsAreRefusedBeforeTheAnalysis) {
  const std::string cid = std::to_string(id);
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"--report", "/nonexistent-dir/a.html"},
           {"--report", srv.dir},
           {"--report", ""},
           {"--json", srv.dir + "/same", "--report", srv.dir + "/same"}}) {
    std::vector<std::string> args = {"--db", srv.db, "--campaign", cid};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_prefpush("analyse", args);
    EXPECT_EQ(r.code, 2) << extra[1] << ": " << r.err;
    EXPECT_EQ(cli_test::lines(r.err), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_FALSE(std::filesystem::exists(srv.dir + "/same"));
}

}  // namespace
