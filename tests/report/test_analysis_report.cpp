// The analysis report drawn from a fixture that follows notes/analysis-contract.md: every chart
// reads back to the JSON (axes calibrated from their tick labels), the disagreements are marked
// where they happened, the tables hold the contract's numbers, and a malformed document is
// refused with the field named.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "report/analysis_report.hpp"
#include "svg_reader.hpp"

namespace prefpush::report {
namespace {

nlohmann::json fixture() {
  std::ifstream in(std::string(PREFPUSH_REPORT_FIXTURES) + "/analysis.json");
  return nlohmann::json::parse(in);
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

// Centres of the marks (circles, crosses) of a point set.
std::vector<std::pair<double, double>> marks(const pugi::xml_node& svg, const std::string& series) {
  std::vector<std::pair<double, double>> out;
  const auto g = svg.select_node(("//g[@class='points'][@data-series=\"" + series + "\"]").c_str());
  if (!g) return out;
  for (const auto& n : g.node().children()) {
    if (std::string(n.name()) == "circle")
      out.emplace_back(n.attribute("cx").as_double(), n.attribute("cy").as_double());
    else if (std::string(n.name()) == "path")
      out.emplace_back(n.attribute("data-x").as_double(), n.attribute("data-y").as_double());
  }
  return out;
}

constexpr double kPx = 0.3;  // pixel rounding on the point and on both calibration ticks

TEST(AnalysisReport, AgreementPerIterationReadsBackAndMarksTheDisagreements) {
  const auto j = fixture();
  const std::string html = analysis_report_html(j);
  const auto svg = svg_test::chart(html, "agreement");
  const auto ax = svg_test::axis(svg, true), ay = svg_test::axis(svg, false);
  const auto& rows = j["designed"]["by_iteration"];
  std::set<double> disagree_it;
  int agree = 0, disagree = 0, tie = 0, even = 0;
  std::vector<double> running;
  for (const auto& r : rows) {
    const std::string o = r["outcome"];
    agree += o == "agree", disagree += o == "disagree", tie += o == "tie", even += o == "even";
    if (o == "disagree") disagree_it.insert(r["iteration"].get<double>());
    // The server's share: equal costs count half.
    const int scored = agree + disagree + even;
    running.push_back(scored ? (agree + 0.5 * even) / scored : NAN);
  }
  ASSERT_EQ(even, 1);  // the fixture has one duel between equal costs and one unscored
  EXPECT_NEAR(running.back(), j["designed"]["share"].get<double>(), 1e-4);
  EXPECT_EQ(marks(svg, "equal costs").size(), 1u);
  ASSERT_GT(disagree, 0);
  EXPECT_EQ(marks(svg, "agree").size(), static_cast<std::size_t>(agree));
  EXPECT_EQ(marks(svg, "tie").size(), static_cast<std::size_t>(tie));
  const auto crosses = marks(svg, "disagree");
  ASSERT_EQ(crosses.size(), static_cast<std::size_t>(disagree));
  for (const auto& [x, y] : crosses) {
    EXPECT_TRUE(disagree_it.count(std::round(ax.value(x)))) << ax.value(x);
    EXPECT_NEAR(ay.value(y), 0, kPx * std::fabs(ay.slope));
  }
  // One shaded band per disagreement, centred on its iteration.
  std::set<double> shaded;
  for (const auto& r : svg.select_nodes("//rect[@class='mark']")) {
    const double x = r.node().attribute("x").as_double(),
                 w = r.node().attribute("width").as_double();
    shaded.insert(std::round(ax.value(x + w / 2)));
  }
  EXPECT_EQ(shaded, disagree_it);
  // The running share: one point per iteration once the first non-tie vote is in.
  const auto line = svg_test::series_points(svg, "polyline", "running share");
  std::vector<double> want;
  for (double v : running)
    if (std::isfinite(v)) want.push_back(v);
  ASSERT_EQ(line.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(ay.value(line[i].second), want[i], kPx * std::fabs(ay.slope)) << i;
}

TEST(AnalysisReport, CostTermsOfBothPushesPerDuelWithDisagreementsMarked) {
  const auto j = fixture();
  const std::string html = analysis_report_html(j);
  for (const std::string t : {"j1", "j2", "j3"}) {
    const auto svg = svg_test::chart(html, "term-" + t);
    const auto ax = svg_test::axis(svg, true), ay = svg_test::axis(svg, false);
    const auto chosen = marks(svg, "chosen push");
    std::vector<std::pair<double, double>> want;  // (iteration, chosen push's term)
    for (const auto& r : j["designed"]["by_iteration"])
      if (r["choice"] != "tie" && r["a"].contains("terms") && r["b"].contains("terms"))
        want.emplace_back(r["iteration"].get<double>(),
                          r[r["choice"].get<std::string>()]["terms"][t].get<double>());
    ASSERT_EQ(chosen.size(), want.size()) << t;
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_NEAR(ax.value(chosen[i].first), want[i].first, kPx * std::fabs(ax.slope));
      EXPECT_NEAR(ay.value(chosen[i].second), want[i].second, kPx * std::fabs(ay.slope)) << t;
    }
    EXPECT_EQ(svg.select_nodes("//rect[@class='mark']").size(),
              j["designed"]["disagreements"].size());
  }
}

TEST(AnalysisReport, TermsComeFromTheExperimentsWhenDuelsOnlyNameThem) {
  auto j = fixture();
  for (auto& r : j["designed"]["by_iteration"])
    for (const char* s : {"a", "b"}) r[s].erase("terms");
  const std::string html = analysis_report_html(j);
  const auto svg = svg_test::chart(html, "term-j2");
  std::size_t voted = 0;  // both pushes known among the experiments, not a tie
  for (const auto& r : j["designed"]["by_iteration"])
    voted += r["choice"] != "tie" && r["outcome"] != "unscored";
  EXPECT_EQ(marks(svg, "chosen push").size(), voted);
  // Neither: only the disagreements carry terms, and the title says so.
  for (auto& r : j["designed"]["by_iteration"]) r.erase("a"), r.erase("b");
  const std::string only = analysis_report_html(j);
  EXPECT_EQ(marks(svg_test::chart(only, "term-j2"), "chosen push").size(),
            j["designed"]["disagreements"].size());
  EXPECT_NE(only.find("disagreements only"), std::string::npos);
}

TEST(AnalysisReport, LearnedAgainstDesignedScatterRingsThePushesOfDisagreements) {
  const auto j = fixture();
  const auto svg = svg_test::chart(analysis_report_html(j), "learned-designed");
  const auto ax = svg_test::axis(svg, true), ay = svg_test::axis(svg, false);
  const auto pts = marks(svg, "push");
  ASSERT_EQ(pts.size(), j["experiments"].size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(ax.value(pts[i].first), j["experiments"][i]["designed_cost"].get<double>(),
                kPx * std::fabs(ax.slope));
    EXPECT_NEAR(ay.value(pts[i].second), j["experiments"][i]["learned_cost"].get<double>(),
                kPx * std::fabs(ay.slope));
  }
  std::set<int> ids;
  for (const auto& d : j["designed"]["disagreements"])
    ids.insert(d["a"]["experiment_id"].get<int>()), ids.insert(d["b"]["experiment_id"].get<int>());
  EXPECT_EQ(marks(svg, "in a disagreement").size(), ids.size());
}

TEST(AnalysisReport, SharesByTermSubsetAreBarLengths) {
  const auto j = fixture();
  const auto svg = svg_test::chart(analysis_report_html(j), "by-terms");
  const auto ax = svg_test::axis(svg, true);
  const auto& rows = j["designed"]["by_terms"];
  ASSERT_EQ(svg.select_nodes("//rect[@class='bar']").size(), rows.size());
  for (const auto& r : rows) {
    std::string name;
    for (const auto& t : r["terms"]) name += (name.empty() ? "" : "+") + t.get<std::string>();
    const auto bar = svg.select_node(("//rect[@data-label='" + name + "']").c_str()).node();
    ASSERT_TRUE(bar) << name;
    const double end = bar.attribute("x").as_double() + bar.attribute("width").as_double();
    EXPECT_NEAR(ax.value(end), r["share"].get<double>(), kPx * std::fabs(ax.slope)) << name;
  }
}

TEST(AnalysisReport, BoCurveAndTheCampaignsPushesReadBack) {
  const auto j = fixture();
  const auto svg = svg_test::chart(analysis_report_html(j), "bo");
  const auto ax = svg_test::axis(svg, true), ay = svg_test::axis(svg, false);
  const auto& curve = j["bo"]["curve"];
  const std::string name = "bo-ei on the learned cost (mean ± s.e.)";
  const auto line = svg_test::series_points(svg, "polyline", name);
  ASSERT_EQ(line.size(), curve.size());
  for (std::size_t i = 0; i < curve.size(); ++i) {
    EXPECT_NEAR(ax.value(line[i].first), curve[i]["evaluation"].get<double>(),
                kPx * std::fabs(ax.slope));
    EXPECT_NEAR(ay.value(line[i].second), curve[i]["mean"].get<double>(),
                kPx * std::fabs(ay.slope));
  }
  const auto band = svg_test::series_points(svg, "path", name);
  ASSERT_EQ(band.size(), 2 * curve.size());
  EXPECT_NEAR(ay.value(band[0].second),
              curve[0]["mean"].get<double>() + curve[0]["se"].get<double>(),
              kPx * std::fabs(ay.slope));
  EXPECT_EQ(svg_test::series_points(svg, "polyline", "the campaign's own pushes").size(),
            j["bo"]["campaign"].size());
}

TEST(AnalysisReport, TablesHoldTheContractsNumbers) {
  const auto j = fixture();
  const std::string html = analysis_report_html(j);
  // Side by side: designed, fitted linear and learned shares.
  EXPECT_NE(html.find("<td class=\"num\">0.8</td><td class=\"num\">0.7</td>"), std::string::npos);
  EXPECT_NE(html.find("0.02, 1.6, 0.4"), std::string::npos);  // fitted weights
  // The subsets of terms as a table too: j2+j3 agreed 7 times, disagreed 3.
  EXPECT_NE(html.find("<td>j2+j3</td><td class=\"num\">7</td><td class=\"num\">3</td>"),
            std::string::npos);
  // One row per disagreement and per push, pushes in the JSON's (learned cost) order.
  const std::size_t d = j["designed"]["disagreements"].size();
  EXPECT_NE(html.find(std::to_string(d) + " duels in which the vote went"), std::string::npos);
  // Each names its iteration and the duel's number in the campaign (not its database id).
  for (const auto& r : j["designed"]["disagreements"]) {
    ASSERT_NE(r["duel_seq"], r["duel_id"]);
    EXPECT_NE(html.find("<tr><td class=\"num\">" + r["iteration"].dump() +
                        "</td><td class=\"num\">" + r["duel_seq"].dump() + "</td>"),
              std::string::npos)
        << r["duel_seq"];
  }
  std::size_t at = html.find("Pushes sorted by learned cost");
  ASSERT_NE(at, std::string::npos);
  for (const auto& e : j["experiments"]) {
    const std::string cell =
        "<td class=\"num\">" + std::to_string(e["experiment_id"].get<int>()) + "</td>";
    const std::size_t next = html.find(cell, at);
    ASSERT_NE(next, std::string::npos) << cell;
    at = next;
  }
  EXPECT_EQ(count(html, "<script"), 0u);
  EXPECT_NE(html.find("Agreement between experts"), std::string::npos);
}

TEST(AnalysisReport, OptionalPartsMayBeAbsentAndEmptyCampaignsDraw) {
  auto j = fixture();
  j.erase("bo"), j.erase("experts");
  j["designed"].erase("by_gap"), j["designed"].erase("by_rank");
  std::string html;
  ASSERT_NO_THROW(html = analysis_report_html(j));
  EXPECT_EQ(html.find("id=\"bo\""), std::string::npos);
  // No votes at all: zero counts, null shares, empty lists.
  j["duels"] = 0;
  j["designed"] = {{"agree", 0},
                   {"disagree", 0},
                   {"tie", 0},
                   {"share", nullptr},
                   {"by_iteration", nlohmann::json::array()},
                   {"by_terms", nlohmann::json::array()},
                   {"disagreements", nlohmann::json::array()}};
  j["experiments"] = nlohmann::json::array();
  j["fitted_linear"]["share"] = nullptr;
  // No learned cost: the server names no model (null). The report read it with a default that
  // only a missing key gets, and threw on the null.
  j["learned"]["model"] = nullptr;
  ASSERT_NO_THROW(html = analysis_report_html(j));
  EXPECT_NE(html.find("id=\"agreement\""), std::string::npos);
  EXPECT_NE(html.find("learned (GP)"), std::string::npos);
}

TEST(AnalysisReport, ACampaignWithoutCostWeightsDrawsTheLearnedCostOnly) {
  // What the server answers for a campaign without cost weights (backend none): no designed
  // cost, no fitted weights, no designed costs or shares on the pushes.
  auto j = fixture();
  j["weights"] = nullptr;
  j["designed"] = nullptr;
  j["fitted_linear"]["weights"] = nullptr;
  j["fitted_linear"]["share"] = nullptr;
  for (auto& e : j["experiments"]) e["designed_cost"] = nullptr, e["term_shares"] = nullptr;
  j["bo"]["optimum"]["push"] = {
      {"status", "success"}, {"cost_terms", {{"j1", 7}, {"j2", 0.5}, {"j3", 0.25}}}, {"cost", 1.5}};
  std::string html;
  ASSERT_NO_THROW(html = analysis_report_html(j));
  EXPECT_NE(html.find("No designed cost"), std::string::npos);
  EXPECT_EQ(html.find("id=\"agreement\""), std::string::npos);
  EXPECT_NE(html.find("id=\"bo\""), std::string::npos);
  EXPECT_NE(html.find("j1 7, j2 0.5, j3 0.25"), std::string::npos);  // cost_terms of the push
}

TEST(AnalysisReport, MalformedDocumentsNameTheField) {
  auto expect_refused = [](const nlohmann::json& j, const std::string& field) {
    try {
      analysis_report_html(j);
      ADD_FAILURE() << "accepted without " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_refused(nlohmann::json::array(), "document");
  auto j = fixture();
  j.erase("designed");
  expect_refused(j, "designed");
  j = fixture();
  j["designed"]["by_iteration"][2]["outcome"] = "maybe";
  expect_refused(j, "designed.by_iteration[2].outcome");
  j = fixture();
  j["experiments"][0]["learned_cost"] = "low";
  expect_refused(j, "experiments[0].learned_cost");
  j = fixture();
  j["bo"]["curve"] = 3;
  expect_refused(j, "bo.curve");
}

TEST(AnalysisReport, TextFromTheDocumentIsEscaped) {
  auto j = fixture();
  j["experts"]["against_others"][0]["name"] = "<img src=x onerror=alert(1)>";
  j["learned"]["model"] = "</td><script>";
  const std::string html = analysis_report_html(j);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("&lt;img src=x"), std::string::npos);
}

}  // namespace
}  // namespace prefpush::report
