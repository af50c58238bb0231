#include "analysis/cost_models.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/probit_regression.hpp"

namespace prefpush::analysis {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool has_terms(const Push& p) {
  return p.terms && std::isfinite(p.terms->j1) && std::isfinite(p.terms->j2) &&
         std::isfinite(p.terms->j3);
}

Eigen::Vector3d terms_of(const Push& p) {
  return {p.terms->j1, p.terms->j2, p.terms->j3};
}

std::vector<double> linear_costs(const Dataset& d, const Eigen::Vector3d& w) {
  std::vector<double> c;
  for (const auto& p : d.pushes) c.push_back(has_terms(p) ? w.dot(terms_of(p)) : kNaN);
  return c;
}

// The probit fit on the votes whose pushes both have terms; nullopt when there are none.
std::optional<engine::ProbitFit> probit_on(const Dataset& d,
                                           const std::vector<const Vote*>& votes) {
  std::vector<Eigen::Vector3d> rows;
  std::vector<engine::Outcome> outcomes;
  for (const Vote* v : votes) {
    const Push& a = d.pushes[static_cast<std::size_t>(v->a)];
    const Push& b = d.pushes[static_cast<std::size_t>(v->b)];
    if (!has_terms(a) || !has_terms(b)) continue;
    rows.push_back(terms_of(a) - terms_of(b));
    outcomes.push_back(v->outcome);
  }
  if (rows.empty()) return std::nullopt;
  Eigen::MatrixXd D(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k) D.row(static_cast<Eigen::Index>(k)) = rows[k];
  return engine::fit_nonnegative_probit(D, outcomes);
}

}  // namespace

FoldPlan plan_folds(std::size_t votes, int requested) {
  FoldPlan p;
  if (votes < 2) return p;
  p.folds = static_cast<int>(std::min<std::size_t>(votes, static_cast<std::size_t>(requested)));
  return p;
}

std::vector<engine::Comparison> comparisons_of(const Dataset& d,
                                               const std::vector<const Vote*>& votes) {
  std::vector<engine::Comparison> out;
  for (const Vote* v : votes) out.push_back(comparison(d, *v));
  return out;
}

LinearFit fit_linear_cost(const Dataset& d, const std::vector<const Vote*>& votes,
                          const FoldPlan& plan) {
  LinearFit out;
  for (const Vote* v : votes)
    if (has_terms(d.pushes[static_cast<std::size_t>(v->a)]) &&
        has_terms(d.pushes[static_cast<std::size_t>(v->b)]))
      ++out.duels_used;
  const auto fit = probit_on(d, votes);
  if (!fit) {
    out.unavailable =
        votes.empty() ? "no votes" : "no voted duel has the cost terms of both pushes";
    return out;
  }
  out.weights = hw::CostWeights{fit->weights[0], fit->weights[1], fit->weights[2]};
  out.tie_threshold = fit->delta;
  out.in_sample = score(linear_costs(d, fit->weights), votes);
  for (int f = 0; f < plan.folds; ++f) {
    std::vector<const Vote*> train, test;
    for (std::size_t i = 0; i < votes.size(); ++i)
      (plan.fold_of(i) == f ? test : train).push_back(votes[i]);
    const auto ff = probit_on(d, train);
    if (!ff) {
      for (const Vote* v : test)
        out.heldout.add(v->outcome == engine::Outcome::tie ? Verdict::tie : Verdict::unscored);
      continue;
    }
    out.heldout.add(score(linear_costs(d, ff->weights), test));
  }
  return out;
}

LearnedFit fit_learned(const Dataset& d, const std::vector<const Vote*>& votes,
                       const FoldPlan& plan, const engine::LearnedCostOptions& options,
                       const Watch& watch) {
  LearnedFit out;
  if (votes.empty()) {
    out.unavailable = "no votes";
    return out;
  }
  const int fits = 1 + plan.folds;
  watch.begin({"learned cost", 1, fits}, "the analysis");
  out.model = engine::fit_learned_cost(d.space, comparisons_of(d, votes), options);
  Eigen::MatrixXd X(static_cast<Eigen::Index>(d.pushes.size()), d.space.dim());
  for (std::size_t i = 0; i < d.pushes.size(); ++i)
    X.row(static_cast<Eigen::Index>(i)) = d.pushes[i].x.transpose();
  const engine::Prediction p = out.model->predict(X);
  out.push_cost.assign(p.mean.data(), p.mean.data() + p.mean.size());
  out.push_std.assign(p.std.data(), p.std.data() + p.std.size());
  out.in_sample = score(out.push_cost, votes);
  for (int f = 0; f < plan.folds; ++f) {
    std::vector<const Vote*> train, test;
    for (std::size_t i = 0; i < votes.size(); ++i)
      (plan.fold_of(i) == f ? test : train).push_back(votes[i]);
    watch.begin({"learned cost", 2 + f, fits}, "the analysis");
    const engine::LearnedCost m =
        engine::fit_learned_cost(d.space, comparisons_of(d, train), options);
    std::vector<double> c(d.pushes.size(), kNaN);
    for (const Vote* v : test)
      for (int k : {v->a, v->b})
        c[static_cast<std::size_t>(k)] = m.cost(d.pushes[static_cast<std::size_t>(k)].x);
    out.heldout.add(score(c, test));
  }
  return out;
}

}  // namespace prefpush::analysis
