#include "http/analysis_view.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "serialise/optimizer_json.hpp"

namespace prefpush::http {
namespace {
using nlohmann::json;

json num(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}
json num(const std::optional<double>& x) {
  return x ? num(*x) : json(nullptr);
}

json point(const Eigen::VectorXd& x) {
  json a = json::array();
  for (Eigen::Index i = 0; i < x.size(); ++i) a.push_back(x[i]);
  return a;
}

json weights_json(const hw::CostWeights& w) {
  return {{"a1", w.a1}, {"a2", w.a2}, {"a3", w.a3}};
}

json terms_json(const std::optional<hw::CostTerms>& t) {
  if (!t) return nullptr;
  return {{"j1", num(t->j1)}, {"j2", num(t->j2)}, {"j3", num(t->j3)}};
}

json tally_json(const analysis::Tally& t) {
  return {{"agree", t.agree}, {"disagree", t.disagree}, {"even", t.even},
          {"tie", t.tie},     {"unscored", t.unscored}, {"share", num(t.share())}};
}

const char* choice(engine::Outcome o) {
  return o == engine::Outcome::a_better ? "a" : o == engine::Outcome::b_better ? "b" : "tie";
}

json push_json(const analysis::Push& p, double cost) {
  return {{"experiment_id", p.experiment_id},
          {"params", point(p.x)},
          {"status", p.status},
          {"terms", terms_json(p.terms)},
          {"cost", num(cost)}};
}

json designed_json(const analysis::Dataset& d, const analysis::DesignedConsistency& c) {
  json o = tally_json(c.tally);
  json it = json::array(), dis = json::array(), gap = json::array(), rank = json::array(),
       terms = json::array();
  for (const auto& s : c.duels) {
    it.push_back(
        {{"iteration", s.iteration},
         {"duel_id", s.vote->duel_id},
         {"duel_seq", s.vote->duel_seq},
         {"expert_id", s.vote->expert_id},
         {"outcome", analysis::to_string(s.verdict)},
         {"cost_a", num(s.cost_a)},
         {"cost_b", num(s.cost_b)},
         {"choice", choice(s.vote->outcome)},
         {"a", {{"experiment_id", d.pushes[static_cast<std::size_t>(s.vote->a)].experiment_id}}},
         {"b", {{"experiment_id", d.pushes[static_cast<std::size_t>(s.vote->b)].experiment_id}}}});
    if (s.verdict == analysis::Verdict::disagree)
      dis.push_back({{"duel_id", s.vote->duel_id},
                     {"duel_seq", s.vote->duel_seq},
                     {"iteration", s.iteration},
                     {"choice", choice(s.vote->outcome)},
                     {"a", push_json(d.pushes[static_cast<std::size_t>(s.vote->a)], s.cost_a)},
                     {"b", push_json(d.pushes[static_cast<std::size_t>(s.vote->b)], s.cost_b)}});
  }
  for (const auto& g : c.by_gap) {
    json b = tally_json(g.tally);
    b["gap_lo"] = g.lo;
    b["gap_hi"] = g.hi;
    gap.push_back(b);
  }
  for (const auto& r : c.by_rank) {
    json b = tally_json(r.tally);
    b["top_fraction"] = r.top_fraction;
    rank.push_back(b);
  }
  for (const auto& t : c.by_terms) {
    json b = tally_json(t.tally);
    b["terms"] = t.terms;
    terms.push_back(b);
  }
  o["by_iteration"] = it;
  o["by_gap"] = gap;
  o["by_rank"] = rank;
  o["by_terms"] = terms;
  o["disagreements"] = dis;
  return o;
}

json experiments_json(const analysis::CampaignAnalysis& a) {
  const analysis::Dataset& d = *a.data;
  const std::vector<double> designed = a.weights ? analysis::designed_costs(d, *a.weights)
                                                 : std::vector<double>(d.pushes.size(), NAN);
  std::vector<std::size_t> order(d.pushes.size());
  std::iota(order.begin(), order.end(), 0);
  const auto& lc = a.learned.push_cost;
  if (!lc.empty())
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t i, std::size_t j) { return lc[i] < lc[j]; });
  json out = json::array();
  for (std::size_t i : order) {
    const auto& p = d.pushes[i];
    json shares = nullptr;
    if (a.weights && p.terms && std::isfinite(designed[i]) && designed[i] > 0) {
      const auto& w = *a.weights;
      shares = {{"j1", w.a1 * p.terms->j1 / designed[i]},
                {"j2", w.a2 * p.terms->j2 / designed[i]},
                {"j3", w.a3 * p.terms->j3 / designed[i]}};
    }
    out.push_back({{"experiment_id", p.experiment_id},
                   {"params", point(p.x)},
                   {"status", p.status},
                   {"terms", terms_json(p.terms)},
                   {"designed_cost", num(designed[i])},
                   {"learned_cost", lc.empty() ? json(nullptr) : num(lc[i])},
                   {"learned_std", lc.empty() ? json(nullptr) : num(a.learned.push_std[i])},
                   {"term_shares", shares}});
  }
  return out;
}

json experts_json(const analysis::ExpertsAgreement& e) {
  json pairs = json::array(), others = json::array();
  for (const auto& p : e.pairs)
    pairs.push_back({{"expert_a", p.expert_a},
                     {"expert_b", p.expert_b},
                     {"common_duels", p.common_duels},
                     {"agree", p.agree},
                     {"share", num(p.share())}});
  for (const auto& x : e.against_others) {
    json o = tally_json(x.tally);
    o["expert_id"] = x.expert_id;
    o["name"] = x.name;
    o["duels"] = x.duels;
    o["others_votes"] = x.others_votes;
    o["unavailable"] = x.unavailable ? json(*x.unavailable) : json(nullptr);
    others.push_back(o);
  }
  return {{"pairs", pairs}, {"against_others", others}};
}

json bo_json(const analysis::BoOnLearned& b, const std::optional<backends::PushResult>& push) {
  json curve = json::array(), camp = json::array();
  for (const auto& c : b.curve)
    curve.push_back({{"evaluation", c.evaluation}, {"mean", num(c.mean)}, {"se", num(c.se)}});
  for (std::size_t n = 0; n < b.campaign_best.size(); ++n)
    camp.push_back({{"push", n + 1}, {"best", num(b.campaign_best[n])}});
  json p = nullptr;
  if (push) {
    json terms = nullptr;
    if (push->terms)
      terms = {{"j1", push->terms->j1}, {"j2", push->terms->j2}, {"j3", push->terms->j3}};
    p = {{"status", push->status},
         {"steps", push->steps ? json(*push->steps) : json(nullptr)},
         {"cost_terms", terms},
         {"cost", num(push->cost)},
         {"error", push->error ? json(*push->error) : json(nullptr)},
         {"trajectory",
          push->trajectory_json ? json::parse(*push->trajectory_json) : json(nullptr)}};
  }
  return {{"method", b.settings.method},
          {"budget", b.settings.budget},
          {"seeds", b.settings.seeds},
          {"initial_duels", b.initial_duels},
          {"curve", curve},
          {"campaign", camp},
          {"seed_best",
           [&] {
             json a = json::array();
             for (double x : b.seed_best) a.push_back(num(x));
             return a;
           }()},
          {"optimum",
           {{"params", point(b.optimum)}, {"learned_cost", num(b.optimum_cost)}, {"push", p}}}};
}

}  // namespace

json analysis_view(const analysis::CampaignAnalysis& a,
                   const std::optional<backends::PushResult>& bo_push) {
  const analysis::Dataset& d = *a.data;
  json names = json::array();
  for (const auto& p : d.space.params) names.push_back(p.name);
  json o;
  o["campaign_id"] = a.campaign_id;
  o["parameters"] = names;
  o["weights"] = a.weights ? weights_json(*a.weights) : json(nullptr);
  o["duels"] = a.votes.size();
  o["designed"] = a.designed ? designed_json(d, *a.designed) : json(nullptr);
  {
    const auto& l = a.linear;
    json f = {
        {"link", "probit"},
        {"weights", l.unavailable ? json(nullptr) : weights_json(l.weights)},
        {"tie_threshold", l.unavailable ? json(nullptr) : json(l.tie_threshold)},
        {"duels_used", l.duels_used},
        {"share", l.unavailable ? json(nullptr) : num(l.in_sample.share())},
        {"heldout_share", a.plan.folds && !l.unavailable ? num(l.heldout.share()) : json(nullptr)},
        {"in_sample", tally_json(l.in_sample)},
        {"heldout", tally_json(l.heldout)},
        {"unavailable", l.unavailable ? json(*l.unavailable) : json(nullptr)}};
    o["fitted_linear"] = f;
  }
  {
    const auto& l = a.learned;
    json kernel = nullptr;
    if (l.model)
      kernel = {{"type", l.model->kernel().type == engine::KernelType::se ? "se" : "matern52"},
                {"lengthscales", point(l.model->kernel().lengthscales)},
                {"outputscale", l.model->kernel().outputscale},
                {"tie_threshold", l.model->threshold()}};
    o["learned"] = {
        {"model", l.model ? json(l.model->posterior()) : json(nullptr)},
        {"scale", "latent"},
        {"folds", a.plan.folds},
        {"kernel", kernel},
        {"in_sample_share", l.model ? num(l.in_sample.share()) : json(nullptr)},
        {"heldout_share", a.plan.folds && l.model ? num(l.heldout.share()) : json(nullptr)},
        {"in_sample", tally_json(l.in_sample)},
        {"heldout", tally_json(l.heldout)},
        {"unavailable", l.unavailable ? json(*l.unavailable) : json(nullptr)}};
  }
  o["experiments"] = experiments_json(a);
  o["experts"] = experts_json(a.experts);
  if (a.bo) o["bo"] = bo_json(*a.bo, bo_push);
  return o;
}

}  // namespace prefpush::http
