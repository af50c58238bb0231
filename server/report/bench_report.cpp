#include "report/bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "report/bar_chart.hpp"
#include "report/html_page.hpp"
#include "report/json_fields.hpp"
#include "report/palette.hpp"
#include "report/text.hpp"
#include "report/xy_chart.hpp"

namespace prefpush::report {
namespace {

struct Curve {
  std::string name;
  std::vector<double> mean, se;
};

LineSeries series(const Curve& c, int colour, double x0) {
  LineSeries s;
  s.name = c.name;
  s.colour = colour;
  for (std::size_t i = 0; i < c.mean.size(); ++i) {
    const double se = i < c.se.size() && std::isfinite(c.se[i]) ? c.se[i] : 0.0;
    s.x.push_back(x0 + static_cast<double>(i));
    s.y.push_back(c.mean[i]);
    s.lo.push_back(c.mean[i] - se);
    s.hi.push_back(c.mean[i] + se);
  }
  return s;
}

std::string pm(double mean, double se) {
  return label(mean) + " ± " + (std::isfinite(se) ? label(se, 3) : std::string("-"));
}

// A share in [0, 1] as a whole percentage; "-" where the JSON has none (results written before
// the bench counted the pushes on a face).
std::string percent(double v) {
  if (!std::isfinite(v)) return "-";
  return std::to_string(static_cast<int>(std::lround(100 * std::clamp(v, 0.0, 1.0)))) + " %";
}

}  // namespace

std::string bench_report_html(const nlohmann::json& j) {
  const Fields f("bench");
  const std::string problem = f.string(j, "problem", "");
  const auto& methods = f.array(j, "methods", "");
  if (methods.empty()) f.fail("methods", "is empty");
  const double minimum = f.number_or(j, "minimum", NAN);
  const int iters = static_cast<int>(f.number(j, "iters", ""));
  const int init = static_cast<int>(f.number(j, "init", ""));
  const std::size_t seeds = f.array(j, "seeds", "").size();

  std::vector<Curve> by_duel, by_push;
  std::vector<Bar> recommended;
  std::vector<std::vector<std::string>> rows;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const std::string where = "methods[" + std::to_string(m) + "]";
    const auto& mj = methods[m];
    const std::string name = f.string(mj, "name", where);
    by_duel.push_back(
        {name, f.numbers(mj, "mean_best_cost", where), f.numbers(mj, "stderr_best_cost", where)});
    by_push.push_back({name, f.numbers(mj, "mean_best_cost_by_experiment", where),
                       f.numbers(mj, "stderr_best_cost_by_experiment", where)});
    if (by_duel.back().mean.empty()) f.fail(where + ".mean_best_cost", "is empty");
    const double rec = f.number_or(mj, "mean_recommended_cost", NAN);
    const double rec_se = f.number_or(mj, "stderr_recommended_cost", NAN);
    recommended.push_back({name, rec, rec_se, colour(static_cast<int>(m)), pm(rec, rec_se)});
    const auto& d = by_duel.back();
    const auto& p = by_push.back();
    rows.push_back({name, std::to_string(f.array(mj, "runs", where).size()),
                    label(f.number_or(mj, "mean_experiments", NAN)),
                    pm(d.mean.back(), d.se.empty() ? NAN : d.se.back()),
                    p.mean.empty() ? "-" : std::to_string(p.mean.size()),
                    p.mean.empty() ? "-" : pm(p.mean.back(), p.se.empty() ? NAN : p.se.back()),
                    pm(rec, rec_se), percent(f.number_or(mj, "share_on_a_face", NAN))});
  }

  HtmlPage page("prefpush bench: " + problem);
  std::string meta = "dimension " + label(f.number_or(j, "dim", NAN)) + ", " +
                     std::to_string(init) + " initial duels, " + std::to_string(iters) +
                     " duels chosen by each method, " + std::to_string(seeds) +
                     " seeds (the same for every method), oracle noise " +
                     label(f.number_or(j, "oracle_noise", 0)) + ".";
  if (j.value("interrupted", false)) {  // Ctrl-C: the seeds every method finished, maybe with gaps
    std::string kept;
    for (const auto& s : j["seeds"]) kept += (kept.empty() ? "" : ", ") + s.dump();
    meta += " Interrupted: seeds " + kept + " kept of the " +
            label(f.number_or(j, "seeds_requested", NAN)) + " asked for.";
  }
  if (j.contains("oracle") && j["oracle"].is_string() && j["oracle"] != "cost") {
    meta += " Oracle: " + j["oracle"].get<std::string>();
    if (j.contains("oracle_flip") && j["oracle_flip"].is_number())
      meta += " (answers flipped with probability " + label(j["oracle_flip"].get<double>()) + ")";
    meta += ".";
  }
  if (std::isfinite(minimum)) meta += " Known minimum " + label(minimum, 6) + " (dashed line).";
  page.raw("<p class=\"meta\">" + escape(meta) +
           " Lines: mean over seeds of the best cost so far; bands: ± one standard error of "
           "the mean.</p>\n");

  const std::string cost =
      problem.rfind("pusher", 0) == 0 ? "best cost so far" : "best value so far";
  XYChart duel;
  duel.id = "by-duel";
  duel.title = "Best so far by duel";
  duel.x_label = "duel (0 = after the initial duels)";
  duel.y_label = cost;
  duel.integer_x = true;
  for (std::size_t m = 0; m < by_duel.size(); ++m)
    duel.lines.push_back(series(by_duel[m], static_cast<int>(m), 0));
  if (std::isfinite(minimum)) duel.y_refs.push_back({"minimum", minimum});
  page.figure(render_svg(duel),
              "Best cost over all pushes so far against the number of duels chosen by the method.");

  // By push from the end of the initial duels (the same pushes for every method): before it
  // the curves coincide and the first random pushes would squash the scale.
  std::size_t first_push = std::numeric_limits<std::size_t>::max();
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const auto& runs = methods[m]["runs"];
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (runs[r].is_object() && runs[r].contains("experiments") &&
          runs[r]["experiments"].is_array() && !runs[r]["experiments"].empty() &&
          runs[r]["experiments"][0].is_number_integer() &&
          runs[r]["experiments"][0].get<long>() > 0)
        first_push = std::min(first_push, runs[r]["experiments"][0].get<std::size_t>());
  }
  if (first_push == std::numeric_limits<std::size_t>::max() || first_push == 0) first_push = 1;
  XYChart push = duel;
  push.id = "by-push";
  push.title = "Best so far by push";
  push.x_label = "push (experiments run, initial ones included)";
  push.lines.clear();
  for (std::size_t m = 0; m < by_push.size(); ++m) {
    Curve c = by_push[m];
    const std::size_t skip = std::min(c.mean.size(), first_push - 1);
    c.mean.erase(c.mean.begin(), c.mean.begin() + static_cast<std::ptrdiff_t>(skip));
    c.se.erase(c.se.begin(),
               c.se.begin() + static_cast<std::ptrdiff_t>(std::min(c.se.size(), skip)));
    if (!c.mean.empty())
      push.lines.push_back(series(c, static_cast<int>(m), static_cast<double>(first_push)));
  }
  page.figure(render_svg(push),
              "The same against pushes run, from the last initial push (" +
                  std::to_string(first_push) +
                  ") up to the number every run of the method reached; a method spending two "
                  "pushes a duel is compared at equal cost.");

  BarChart rec;
  rec.id = "recommended";
  rec.title = "Noise-free cost of the final recommendation";
  rec.x_label = "mean ± s.e. over seeds";
  rec.bars = recommended;
  page.figure(render_svg(rec), "");

  page.heading("Summary");
  page.table(
      {"method", "runs", "pushes (mean)", "best after " + std::to_string(iters) + " duels",
       "pushes reached by all runs", "best after them", "recommended cost", "new pushes on a face"},
      rows,
      "mean ± standard error over seeds; on a face: a parameter at its bound (README, "
      "\"Regret against the reference implementations\")",
      {false, true, true, true, true, true, true, true});
  return page.str();
}

}  // namespace prefpush::report
