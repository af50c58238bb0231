#include "report/analysis_report.hpp"

#include <cmath>

#include "report/analysis_charts.hpp"
#include "report/html_page.hpp"
#include "report/text.hpp"

namespace prefpush::report {
namespace {

using analysis::term_names;

std::string share(double v) {
  return std::isfinite(v) ? label(v, 3) : "-";
}

// "0.1, 1, 1"; "-" when there are none (a campaign without cost weights, a fit that failed).
std::string weights_text(const Fields& f, const nlohmann::json& w, const std::string& where) {
  if (w.is_null()) return "-";
  return label(f.number(w, "a1", where)) + ", " + label(f.number(w, "a2", where)) + ", " +
         label(f.number(w, "a3", where));
}

// The terms of a push ("terms", or "cost_terms" as a backend's push result names them).
std::string terms_text(const nlohmann::json& side) {
  std::string s;
  if (!side.is_object()) return "-";
  const char* key = side.contains("terms") ? "terms" : "cost_terms";
  if (!side.contains(key) || !side[key].is_object()) return "-";
  for (const std::string& t : term_names()) {
    if (!s.empty()) s += ", ";
    const auto& v = side[key].value(t, nlohmann::json());
    s += t + " " + (v.is_number() ? label(v.get<double>()) : "-");
  }
  return s;
}

std::string number_text(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? label(j[key].get<double>()) : "-";
}

void consistency_table(HtmlPage& page, const Fields& f, const nlohmann::json& j) {
  const auto& designed = f.get(j, "designed", "");
  const auto& fitted = f.get(j, "fitted_linear", "");
  const auto& learned = f.get(j, "learned", "");
  std::vector<std::vector<std::string>> rows = {
      {"designed J = a·(J1, J2, J3)", weights_text(f, f.get(j, "weights", ""), "weights"),
       designed.is_null() ? "-" : share(f.number(designed, "share", "designed")),
       "- (nothing fitted)"},
      {"fitted linear (" + f.string_or(fitted, "link", "?") + ")",
       weights_text(f, f.get(fitted, "weights", "fitted_linear"), "fitted_linear.weights"),
       share(f.number(fitted, "share", "fitted_linear")),
       share(f.number(fitted, "heldout_share", "fitted_linear"))},
      // "model" is null where no cost could be learned (no votes).
      {"learned (" + f.string_or(learned, "model", "GP") + ")", "-",
       share(f.number_or(learned, "in_sample_share", NAN)),
       share(f.number(learned, "heldout_share", "learned"))}};
  const std::string folds =
      learned.contains("folds") ? label(f.number(learned, "folds", "learned")) + "-fold" : "k-fold";
  page.table({"cost", "weights a1, a2, a3", "share agreeing (in sample)",
              "share agreeing (held out, " + folds + ")"},
             rows,
             "Consistency of the votes with each cost: the share of duels (ties apart) in which "
             "the expert chose the push that cost says is better.",
             {false, false, true, true});
}

void disagreement_table(HtmlPage& page, const Fields& f, const nlohmann::json& designed) {
  const auto& rows = f.array(designed, "disagreements", "designed");
  std::vector<std::vector<std::string>> out;
  const std::size_t shown = std::min<std::size_t>(rows.size(), 60);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& d = rows[i];
    const auto side = [&](const char* s) {
      return d.contains(s) ? d[s] : nlohmann::json::object();
    };
    out.push_back({number_text(d, "iteration"), number_text(d, "duel_seq"), d.value("choice", "?"),
                   number_text(side("a"), "experiment_id"), number_text(side("a"), "cost"),
                   terms_text(side("a")), number_text(side("b"), "experiment_id"),
                   number_text(side("b"), "cost"), terms_text(side("b"))});
  }
  page.table(
      {"iteration", "duel", "vote", "push A", "cost A", "terms A", "push B", "cost B", "terms B"},
      out,
      std::to_string(rows.size()) +
          " duels in which the vote went to the push of higher "
          "designed cost" +
          (shown < rows.size() ? " (first " + std::to_string(shown) + " shown)" : ""),
      {true, true, false, true, true, false, true, true, false});
}

// Shares by subset of terms, as numbers (the bar chart shows them as lengths).
void terms_table(HtmlPage& page, const Fields& f, const nlohmann::json& designed) {
  std::vector<std::vector<std::string>> out;
  const auto& rows = f.array(designed, "by_terms", "designed");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    out.push_back({analysis::term_set(r.value("terms", nlohmann::json())), number_text(r, "agree"),
                   number_text(r, "disagree"), number_text(r, "even"), number_text(r, "tie"),
                   share(f.number(r, "share", "designed.by_terms[" + std::to_string(i) + "]"))});
  }
  page.table({"terms", "agree", "disagree", "equal costs", "ties", "share agreeing"}, out,
             "Votes against the designed cost restricted to each subset of terms",
             {false, true, true, true, true, true});
}

void experiments_table(HtmlPage& page, const Fields& f, const nlohmann::json& exps) {
  std::vector<std::vector<std::string>> out;
  const std::size_t shown = std::min<std::size_t>(exps.size(), 25);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& e = exps[i];
    const std::string where = "experiments[" + std::to_string(i) + "]";
    std::vector<std::string> row = {std::to_string(i + 1), number_text(e, "experiment_id"),
                                    label(f.number(e, "learned_cost", where)),
                                    number_text(e, "learned_std"),
                                    label(f.number(e, "designed_cost", where))};
    for (const std::string& t : term_names()) {
      const auto& shares = e.value("term_shares", nlohmann::json::object());
      row.push_back(shares.contains(t) && shares[t].is_number()
                        ? label(100 * shares[t].get<double>(), 3) + " %"
                        : "-");
    }
    out.push_back(row);
  }
  page.table(
      {"rank", "push", "learned cost", "sd", "designed cost", "share j1", "share j2", "share j3"},
      out,
      "Pushes sorted by learned cost, best first" +
          (shown < exps.size()
               ? " (first " + std::to_string(shown) + " of " + std::to_string(exps.size()) + ")"
               : std::string()) +
          "; share: each term's part of the designed cost a·J.",
      {true, true, true, true, true, true, true, true});
}

void experts_tables(HtmlPage& page, const nlohmann::json& experts) {
  if (!experts.is_object()) return;
  if (experts.contains("pairs") && experts["pairs"].is_array() && !experts["pairs"].empty()) {
    std::vector<std::vector<std::string>> out;
    for (const auto& p : experts["pairs"])
      out.push_back({number_text(p, "expert_a"), number_text(p, "expert_b"),
                     number_text(p, "common_duels"), number_text(p, "agree"),
                     number_text(p, "share")});
    page.table({"expert", "expert", "duels both voted", "same vote", "share"}, out,
               "Agreement between experts", {true, true, true, true, true});
  }
  if (experts.contains("against_others") && experts["against_others"].is_array() &&
      !experts["against_others"].empty()) {
    std::vector<std::vector<std::string>> out;
    for (const auto& p : experts["against_others"])
      out.push_back({number_text(p, "expert_id"), p.value("name", std::string("-")),
                     number_text(p, "duels"), number_text(p, "share")});
    page.table({"expert", "name", "duels", "share agreeing"}, out,
               "Each expert against the cost learned from the others' votes",
               {true, false, true, true});
  }
}

}  // namespace

std::string analysis_report_html(const nlohmann::json& j) {
  const Fields f("analysis");
  if (!j.is_object()) f.fail("(document)", "is not an object");
  const auto& designed = f.get(j, "designed", "");
  const double campaign = f.number(j, "campaign_id", "");
  HtmlPage page("prefpush analysis: campaign " + label(campaign, 12));
  if (designed.is_null()) {  // no cost weights: only the learned cost and BO
    page.raw("<p class=\"meta\">" +
             escape(label(f.number(j, "duels", "")) +
                    " voted duels. No designed cost: the campaign has no cost weights (give "
                    "them with --weights). Lower cost is better throughout.") +
             "</p>\n");
    page.heading("Consistency");
    consistency_table(page, f, j);
  } else {
    page.raw(
        "<p class=\"meta\">" +
        escape(
            label(f.number(j, "duels", "")) +
            " voted duels: " + label(f.number(designed, "agree", "designed")) +
            " agree with the designed cost, " + label(f.number(designed, "disagree", "designed")) +
            " disagree, " + label(f.number(designed, "tie", "designed")) +
            (f.number(designed, "tie", "designed") == 1 ? " tie" : " ties") +
            (f.number_or(designed, "even", 0) > 0 ? ", " + label(f.number_or(designed, "even", 0)) +
                                                        " between equal costs (half in the share)"
                                                  : std::string()) +
            (f.number_or(designed, "unscored", 0) > 0
                 ? ", " + label(f.number_or(designed, "unscored", 0)) +
                       " unscored (a cost is missing)"
                 : std::string()) +
            ". Designed weights a = (" + weights_text(f, f.get(j, "weights", ""), "weights") +
            "). Lower cost is better throughout.") +
        "</p>\n");

    page.heading("Consistency");
    consistency_table(page, f, j);
    page.figure(
        render_svg(analysis::agreement_by_iteration(f, designed)),
        "Each vote against the designed cost (agree at 1, disagree at 0, tie at 0.5) and the "
        "running share of agreement; shaded: the disagreements.");
    page.figure(render_svg(analysis::designed_cost_by_iteration(f, designed)),
                "Designed cost of the chosen push (filled) and of the other (ring) per duel.");

    page.heading("Cost terms");
    for (const XYChart& c : analysis::terms_by_iteration(f, j)) page.figure(render_svg(c), "");
    page.figure(render_svg(analysis::shares_by_terms(f, designed)),
                "Agreement when only some terms count (the designed weights restricted to them).");
    terms_table(page, f, designed);
    if (auto c = analysis::shares_by_gap(f, designed)) page.figure(render_svg(*c), "");
    if (auto c = analysis::shares_by_rank(f, designed)) page.figure(render_svg(*c), "");
    disagreement_table(page, f, designed);
  }

  page.heading("Learned cost");
  page.figure(render_svg(analysis::learned_against_designed(f, j)),
              "Each push's learned cost (the preference GP fitted on all votes) against its "
              "designed cost; ringed: pushes in a disagreement.");
  experiments_table(page, f, f.array(j, "experiments", ""));

  if (j.contains("bo") && !j["bo"].is_null()) {
    const auto& bo = j["bo"];
    page.heading("BO on the learned cost");
    XYChart c = analysis::bo_curves(f, bo);
    if (bo.contains("optimum") && bo["optimum"].is_object() &&
        bo["optimum"].contains("learned_cost") && bo["optimum"]["learned_cost"].is_number())
      c.y_refs.push_back({"BO optimum", bo["optimum"]["learned_cost"].get<double>()});
    page.figure(render_svg(c),
                label(f.number(bo, "seeds", "bo")) + " seeds, budget " +
                    label(f.number(bo, "budget", "bo")) +
                    " evaluations of the frozen learned cost; the campaign's pushes remapped to "
                    "the learned cost in their order.");
    if (bo.contains("optimum") && bo["optimum"].is_object()) {
      const auto& o = bo["optimum"];
      std::string params;
      if (o.contains("params") && o["params"].is_array())
        for (const auto& p : o["params"])
          params += (params.empty() ? "" : ", ") + (p.is_number() ? label(p.get<double>()) : "?");
      std::vector<std::vector<std::string>> rows = {
          {"parameters", params}, {"learned cost", number_text(o, "learned_cost")}};
      if (o.contains("push") && o["push"].is_object()) {
        const auto& p = o["push"];
        rows.push_back({"push status", p.value("status", std::string("-"))});
        rows.push_back({"push terms", terms_text(p)});
        rows.push_back({"push designed cost", number_text(p, "cost")});
      }
      page.table({"BO optimum", ""}, rows);
    }
  }
  if (j.contains("experts")) {
    page.heading("Experts");
    experts_tables(page, j["experts"]);
  }
  return page.str();
}

}  // namespace prefpush::report
