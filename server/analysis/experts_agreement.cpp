#include "analysis/experts_agreement.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "analysis/cost_models.hpp"

namespace prefpush::analysis {

ExpertsAgreement experts_agreement(const Dataset& d, const engine::LearnedCostOptions& options,
                                   const Watch& watch) {
  ExpertsAgreement out;
  std::map<std::int64_t, std::map<std::int64_t, engine::Outcome>> by_duel;  // duel -> expert
  std::map<std::int64_t, std::vector<const Vote*>> by_expert;
  std::map<std::int64_t, std::string> names;
  for (const auto& v : d.votes) {
    by_duel[v.duel_id][v.expert_id] = v.outcome;
    by_expert[v.expert_id].push_back(&v);
    names[v.expert_id] = v.expert_name;
  }
  std::map<std::pair<std::int64_t, std::int64_t>, ExpertPair> pairs;
  for (const auto& [duel, votes] : by_duel)
    for (auto i = votes.begin(); i != votes.end(); ++i)
      for (auto j = std::next(i); j != votes.end(); ++j) {
        auto& p = pairs[{i->first, j->first}];
        p.expert_a = i->first;
        p.expert_b = j->first;
        ++p.common_duels;
        p.agree += i->second == j->second ? 1 : 0;
      }
  for (const auto& [k, p] : pairs) out.pairs.push_back(p);
  if (by_expert.size() < 2) {
    for (const auto& [id, votes] : by_expert) {
      ExpertAgainstOthers e{id, names[id], static_cast<int>(votes.size()),
                            0,  {},        "no other expert voted"};
      out.against_others.push_back(e);
    }
    return out;
  }
  int step = 0;
  for (const auto& [id, votes] : by_expert) {
    ExpertAgainstOthers e;
    e.expert_id = id;
    e.name = names[id];
    e.duels = static_cast<int>(votes.size());
    std::vector<const Vote*> others;
    for (const auto& v : d.votes)
      if (v.expert_id != id) others.push_back(&v);
    e.others_votes = static_cast<int>(others.size());
    watch.begin({"experts", ++step, static_cast<int>(by_expert.size())}, "the analysis");
    const engine::LearnedCost m =
        engine::fit_learned_cost(d.space, comparisons_of(d, others), options);
    std::vector<double> c(d.pushes.size(), std::numeric_limits<double>::quiet_NaN());
    for (const Vote* v : votes)
      for (int k : {v->a, v->b})
        c[static_cast<std::size_t>(k)] = m.cost(d.pushes[static_cast<std::size_t>(k)].x);
    e.tally = score(c, votes);
    out.against_others.push_back(e);
  }
  return out;
}

}  // namespace prefpush::analysis
