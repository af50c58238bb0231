#include "report/analysis_charts.hpp"

#include <cmath>
#include <map>
#include <set>

#include "report/palette.hpp"
#include "report/text.hpp"

namespace prefpush::report::analysis {
namespace {

std::string at(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string share_note(const Fields& f, const nlohmann::json& row, const std::string& where) {
  const double share = f.number(row, "share", where);
  const double even = f.number_or(row, "even", 0);
  return label(share, 3) + " (" + label(f.number(row, "agree", where)) + " of " +
         label(f.number(row, "agree", where) + f.number(row, "disagree", where) + even) +
         (even > 0 ? ", " + label(even) + " even" : std::string()) + ", " +
         label(f.number(row, "tie", where)) + " ties)";
}

Bar share_bar(const Fields& f, const nlohmann::json& row, const std::string& where,
              std::string name) {
  Bar b;
  b.label = std::move(name);
  b.value = f.number(row, "share", where);
  b.note = share_note(f, row, where);
  b.colour = "#0072B2";
  return b;
}

}  // namespace

std::string term_set(const nlohmann::json& terms) {
  std::string s;
  if (!terms.is_array()) return "?";
  for (const auto& t : terms) {
    if (!s.empty()) s += "+";
    s += t.is_string() ? t.get<std::string>() : "?";
  }
  return s;
}

XYChart agreement_by_iteration(const Fields& f, const nlohmann::json& designed) {
  const auto& rows = f.array(designed, "by_iteration", "designed");
  XYChart c;
  c.id = "agreement";
  c.title = "Votes against the designed cost, per iteration";
  c.x_label = "iteration";
  c.y_label = "share agreeing so far";
  c.integer_x = true;
  c.y_lo = -0.08, c.y_hi = 1.08;  // room for the marks at 0 and 1
  PointSet agree{"agree", {}, {}, {}, kAgree, PointSet::Shape::dot, 4.5};
  PointSet disagree{"disagree", {}, {}, {}, kDisagree, PointSet::Shape::cross, 4.5};
  PointSet tie{"tie", {}, {}, {}, kTie, PointSet::Shape::ring, 3.5};
  // Equal designed costs under a strict vote: the cost predicts nothing, half in the share.
  PointSet even{"equal costs", {}, {}, {}, "#555555", PointSet::Shape::cross, 3};
  LineSeries running;
  running.name = "running share";
  running.colour = 0;
  int n_agree = 0, n_disagree = 0, n_even = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = at("designed.by_iteration", i);
    const double it = f.number(rows[i], "iteration", where);
    const std::string outcome = f.string(rows[i], "outcome", where);
    const std::string note = "iteration " + label(it) + ", duel " +
                             label(f.number_or(rows[i], "duel_seq", NAN)) + ": " + outcome;
    if (outcome == "agree") {
      ++n_agree;
      agree.x.push_back(it), agree.y.push_back(1), agree.notes.push_back(note);
    } else if (outcome == "disagree") {
      ++n_disagree;
      disagree.x.push_back(it), disagree.y.push_back(0), disagree.notes.push_back(note);
      c.x_marks.push_back(it);
    } else if (outcome == "tie") {
      tie.x.push_back(it), tie.y.push_back(0.5), tie.notes.push_back(note);
    } else if (outcome == "even") {
      ++n_even;
      even.x.push_back(it), even.y.push_back(0.5), even.notes.push_back(note);
    } else if (outcome != "unscored") {  // unscored: a cost is missing, nothing to draw
      f.fail(where + ".outcome", "is not agree, disagree, even, tie or unscored");
    }
    // The server's share: (agree + even / 2) / (agree + disagree + even).
    const int scored = n_agree + n_disagree + n_even;
    running.x.push_back(it);
    running.y.push_back(scored ? (n_agree + 0.5 * n_even) / scored : NAN);
  }
  c.x_marks_name = "disagreement";
  c.lines.push_back(running);
  c.points = {agree, disagree, tie};
  if (!even.x.empty()) c.points.push_back(even);
  return c;
}

XYChart designed_cost_by_iteration(const Fields& f, const nlohmann::json& designed) {
  const auto& rows = f.array(designed, "by_iteration", "designed");
  XYChart c;
  c.id = "designed-cost";
  c.title = "Designed cost of both pushes per duel";
  c.x_label = "iteration";
  c.y_label = "designed cost (lower is better)";
  c.integer_x = true;
  PointSet chosen{"chosen push", {}, {}, {}, "#0072B2", PointSet::Shape::dot, 4};
  PointSet other{"other push", {}, {}, {}, "#0072B2", PointSet::Shape::ring, 3};
  PointSet tied{"tie (both)", {}, {}, {}, kTie, PointSet::Shape::ring, 3};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = at("designed.by_iteration", i);
    const double it = f.number(rows[i], "iteration", where);
    const double ca = f.number(rows[i], "cost_a", where), cb = f.number(rows[i], "cost_b", where);
    const std::string choice = f.string(rows[i], "choice", where);
    if (f.string(rows[i], "outcome", where) == "disagree") c.x_marks.push_back(it);
    if (choice == "tie") {
      tied.x.insert(tied.x.end(), {it, it}), tied.y.insert(tied.y.end(), {ca, cb});
      continue;
    }
    const bool a = choice == "a";
    chosen.x.push_back(it), chosen.y.push_back(a ? ca : cb);
    other.x.push_back(it), other.y.push_back(a ? cb : ca);
    chosen.notes.push_back("iteration " + label(it) + ": chosen " + label(a ? ca : cb));
    other.notes.push_back("iteration " + label(it) + ": other " + label(a ? cb : ca));
  }
  c.x_marks_name = "disagreement";
  c.points = {other, chosen, tied};
  return c;
}

std::vector<XYChart> terms_by_iteration(const Fields& f, const nlohmann::json& j) {
  const auto& designed = f.get(j, "designed", "");
  const auto& rows = f.array(designed, "by_iteration", "designed");
  std::map<double, nlohmann::json> terms_of;  // experiment id -> terms
  if (j.contains("experiments") && j["experiments"].is_array())
    for (const auto& e : j["experiments"])
      if (e.is_object() && e.contains("experiment_id") && e.contains("terms"))
        terms_of[e["experiment_id"].get<double>()] = e["terms"];
  auto side_terms = [&](const nlohmann::json& row, const char* side) -> const nlohmann::json* {
    if (!row.contains(side) || !row[side].is_object()) return nullptr;
    const auto& s = row[side];
    if (s.contains("terms") && s["terms"].is_object()) return &s["terms"];
    if (s.contains("experiment_id") && s["experiment_id"].is_number()) {
      const auto it = terms_of.find(s["experiment_id"].get<double>());
      if (it != terms_of.end()) return &it->second;
    }
    return nullptr;
  };
  // Rows with both pushes' terms: by_iteration if it carries them, else the disagreements.
  std::vector<const nlohmann::json*> with_terms;
  for (const auto& r : rows)
    if (side_terms(r, "a") && side_terms(r, "b")) with_terms.push_back(&r);
  const bool all = !with_terms.empty();
  if (!all)
    for (const auto& r : f.array(designed, "disagreements", "designed"))
      if (side_terms(r, "a") && side_terms(r, "b")) with_terms.push_back(&r);

  std::vector<double> marks;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].value("outcome", "") == "disagree")
      marks.push_back(f.number(rows[i], "iteration", at("designed.by_iteration", i)));

  std::vector<XYChart> charts;
  for (const std::string& t : term_names()) {
    XYChart c;
    c.id = "term-" + t;
    c.title = "Cost term " + t + " of both pushes per duel" +
              (all ? "" : " (disagreements only: the JSON has no terms for the other duels)");
    c.x_label = "iteration";
    c.y_label = t;
    c.integer_x = true;
    c.x_marks = marks;
    c.x_marks_name = "disagreement";
    c.height = 240;
    PointSet chosen{"chosen push", {}, {}, {}, colour(2), PointSet::Shape::dot, 4};
    PointSet other{"other push", {}, {}, {}, colour(2), PointSet::Shape::ring, 3};
    PointSet tied{"tie (both)", {}, {}, {}, kTie, PointSet::Shape::ring, 3};
    for (const nlohmann::json* r : with_terms) {
      const double it = f.number_or(*r, "iteration", NAN);
      const std::string choice = r->value("choice", "");
      const double va = f.number_or(*side_terms(*r, "a"), t, NAN);
      const double vb = f.number_or(*side_terms(*r, "b"), t, NAN);
      if (choice == "tie") {
        tied.x.insert(tied.x.end(), {it, it}), tied.y.insert(tied.y.end(), {va, vb});
        continue;
      }
      const bool a = choice == "a";
      chosen.x.push_back(it), chosen.y.push_back(a ? va : vb);
      other.x.push_back(it), other.y.push_back(a ? vb : va);
    }
    c.points = {other, chosen, tied};
    charts.push_back(c);
  }
  return charts;
}

XYChart learned_against_designed(const Fields& f, const nlohmann::json& j) {
  const auto& exps = f.array(j, "experiments", "");
  std::set<double> in_disagreement;
  if (j.contains("designed") && j["designed"].contains("disagreements"))
    for (const auto& d : j["designed"]["disagreements"])
      for (const char* side : {"a", "b"})
        if (d.contains(side) && d[side].contains("experiment_id") &&
            d[side]["experiment_id"].is_number())
          in_disagreement.insert(d[side]["experiment_id"].get<double>());
  XYChart c;
  c.id = "learned-designed";
  c.title = "Learned against designed cost, one point per push";
  c.x_label = "designed cost";
  std::string scale;
  if (j.contains("learned") && j["learned"].is_object() && j["learned"].contains("scale") &&
      j["learned"]["scale"].is_string())
    scale = " (" + j["learned"]["scale"].get<std::string>() + ")";
  c.y_label = "learned cost" + scale;
  PointSet all{"push", {}, {}, {}, "#0072B2", PointSet::Shape::dot, 3.5};
  PointSet ringed{"in a disagreement", {}, {}, {}, kDisagree, PointSet::Shape::ring, 3.5};
  for (std::size_t i = 0; i < exps.size(); ++i) {
    const std::string where = at("experiments", i);
    const double x = f.number(exps[i], "designed_cost", where);
    const double y = f.number(exps[i], "learned_cost", where);
    const double id = f.number(exps[i], "experiment_id", where);
    all.x.push_back(x), all.y.push_back(y);
    all.notes.push_back("push " + label(id) + ": designed " + label(x) + ", learned " + label(y));
    if (in_disagreement.count(id)) ringed.x.push_back(x), ringed.y.push_back(y);
  }
  c.points = {all, ringed};
  return c;
}

BarChart shares_by_terms(const Fields& f, const nlohmann::json& designed) {
  BarChart c;
  c.id = "by-terms";
  c.title = "Share of votes for the lower cost, per subset of terms";
  c.x_label = "share agreeing (ties apart)";
  c.x_lo = 0, c.x_hi = 1;
  c.x_ref = 0.5, c.x_ref_name = "a coin";
  const auto& rows = f.array(designed, "by_terms", "designed");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = at("designed.by_terms", i);
    c.bars.push_back(share_bar(f, rows[i], where, term_set(f.get(rows[i], "terms", where))));
  }
  return c;
}

std::optional<BarChart> shares_by_gap(const Fields& f, const nlohmann::json& designed) {
  if (!designed.contains("by_gap")) return std::nullopt;
  BarChart c;
  c.id = "by-gap";
  c.title = "Share agreeing, by the gap between the two designed costs";
  c.x_label = "share agreeing";
  c.x_lo = 0, c.x_hi = 1;
  c.x_ref = 0.5, c.x_ref_name = "a coin";
  const auto& rows = f.array(designed, "by_gap", "designed");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = at("designed.by_gap", i);
    const double lo = f.number(rows[i], "gap_lo", where), hi = f.number(rows[i], "gap_hi", where);
    c.bars.push_back(share_bar(f, rows[i], where,
                               "gap " + label(lo) + (std::isfinite(hi) ? "–" + label(hi) : "+")));
  }
  return c;
}

std::optional<BarChart> shares_by_rank(const Fields& f, const nlohmann::json& designed) {
  if (!designed.contains("by_rank")) return std::nullopt;
  BarChart c;
  c.id = "by-rank";
  c.title = "Share agreeing, duels whose better push is among the best pushes";
  c.x_label = "share agreeing";
  c.x_lo = 0, c.x_hi = 1;
  c.x_ref = 0.5, c.x_ref_name = "a coin";
  const auto& rows = f.array(designed, "by_rank", "designed");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = at("designed.by_rank", i);
    const double q = f.number(rows[i], "top_fraction", where);
    c.bars.push_back(share_bar(f, rows[i], where, "best " + label(100 * q, 3) + " %"));
  }
  return c;
}

XYChart bo_curves(const Fields& f, const nlohmann::json& bo) {
  XYChart c;
  c.id = "bo";
  c.title = "BO on the learned cost: best learned cost so far";
  c.x_label = "evaluation (BO) or push (campaign)";
  c.y_label = "best learned cost so far";
  c.integer_x = true;
  LineSeries curve;
  curve.name = f.string(bo, "method", "bo") + " on the learned cost (mean ± s.e.)";
  curve.colour = 0;
  const auto& rows = f.array(bo, "curve", "bo");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = at("bo.curve", i);
    const double m = f.number(rows[i], "mean", where);
    const double se = f.number_or(rows[i], "se", 0);
    curve.x.push_back(f.number(rows[i], "evaluation", where));
    curve.y.push_back(m);
    curve.lo.push_back(m - (std::isfinite(se) ? se : 0));
    curve.hi.push_back(m + (std::isfinite(se) ? se : 0));
  }
  c.lines.push_back(curve);
  if (bo.contains("campaign")) {
    LineSeries camp;
    camp.name = "the campaign's own pushes";
    camp.colour = 1;
    const auto& cr = f.array(bo, "campaign", "bo");
    for (std::size_t i = 0; i < cr.size(); ++i) {
      const std::string where = at("bo.campaign", i);
      camp.x.push_back(f.number(cr[i], "push", where));
      camp.y.push_back(f.number(cr[i], "best", where));
    }
    c.lines.push_back(camp);
  }
  return c;
}

}  // namespace prefpush::report::analysis
