#include "analysis/consistency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace prefpush::analysis {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::agree:
      return "agree";
    case Verdict::disagree:
      return "disagree";
    case Verdict::even:
      return "even";
    case Verdict::tie:
      return "tie";
    case Verdict::unscored:
      return "unscored";
  }
  return "unscored";
}

void Tally::add(Verdict v) {
  switch (v) {
    case Verdict::agree:
      ++agree;
      break;
    case Verdict::disagree:
      ++disagree;
      break;
    case Verdict::even:
      ++even;
      break;
    case Verdict::tie:
      ++tie;
      break;
    case Verdict::unscored:
      ++unscored;
      break;
  }
}

void Tally::add(const Tally& t) {
  agree += t.agree, disagree += t.disagree, even += t.even, tie += t.tie, unscored += t.unscored;
}

std::optional<double> Tally::share() const {
  const int strict = agree + disagree + even;
  if (strict == 0) return std::nullopt;
  return (agree + 0.5 * even) / strict;
}

Verdict verdict(engine::Outcome outcome, double cost_a, double cost_b) {
  if (outcome == engine::Outcome::tie) return Verdict::tie;
  if (!std::isfinite(cost_a) || !std::isfinite(cost_b)) return Verdict::unscored;
  const bool a_cheaper = cost_a < cost_b, b_cheaper = cost_b < cost_a;
  if (!a_cheaper && !b_cheaper) return Verdict::even;
  if (outcome == engine::Outcome::a_better) return a_cheaper ? Verdict::agree : Verdict::disagree;
  return b_cheaper ? Verdict::agree : Verdict::disagree;
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double restricted(const hw::CostTerms& t, const hw::CostWeights& w, unsigned mask) {
  return ((mask & 1) ? w.a1 * t.j1 : 0.0) + ((mask & 2) ? w.a2 * t.j2 : 0.0) +
         ((mask & 4) ? w.a3 * t.j3 : 0.0);
}

std::vector<double> costs_of(const Dataset& d, const hw::CostWeights& w, unsigned mask) {
  std::vector<double> c;
  c.reserve(d.pushes.size());
  for (const auto& p : d.pushes) {
    const bool ok = p.terms && std::isfinite(p.terms->j1) && std::isfinite(p.terms->j2) &&
                    std::isfinite(p.terms->j3);
    c.push_back(ok ? restricted(*p.terms, w, mask) : kNaN);
  }
  return c;
}
}  // namespace

std::vector<double> designed_costs(const Dataset& d, const hw::CostWeights& w) {
  return costs_of(d, w, 7);
}

Tally score(const std::vector<double>& c, const std::vector<const Vote*>& votes) {
  Tally t;
  for (const Vote* v : votes)
    t.add(
        verdict(v->outcome, c[static_cast<std::size_t>(v->a)], c[static_cast<std::size_t>(v->b)]));
  return t;
}

DesignedConsistency designed_consistency(const Dataset& d, const std::vector<const Vote*>& votes,
                                         const hw::CostWeights& w) {
  DesignedConsistency out;
  out.weights = w;
  const std::vector<double> c = designed_costs(d, w);
  int it = 0;
  for (const Vote* v : votes) {
    DuelScore s;
    s.iteration = ++it;
    s.vote = v;
    s.cost_a = c[static_cast<std::size_t>(v->a)];
    s.cost_b = c[static_cast<std::size_t>(v->b)];
    s.verdict = verdict(v->outcome, s.cost_a, s.cost_b);
    out.tally.add(s.verdict);
    out.duels.push_back(s);
  }
  // By gap: up to five bins at the quantiles of the gaps of the duels with both costs.
  std::vector<double> gaps;
  for (const auto& s : out.duels)
    if (std::isfinite(s.cost_a) && std::isfinite(s.cost_b))
      gaps.push_back(std::abs(s.cost_a - s.cost_b));
  std::sort(gaps.begin(), gaps.end());
  if (!gaps.empty()) {
    const int bins = std::min<int>(5, static_cast<int>(gaps.size()));
    std::vector<double> edges;
    for (int k = 0; k <= bins; ++k)
      edges.push_back(gaps[std::min(gaps.size() - 1, k * gaps.size() / bins)]);
    edges.back() = gaps.back();
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    if (edges.size() == 1) edges.push_back(edges[0]);
    for (std::size_t k = 0; k + 1 < edges.size(); ++k)
      out.by_gap.push_back({edges[k], edges[k + 1], {}});
    for (const auto& s : out.duels) {
      if (!std::isfinite(s.cost_a) || !std::isfinite(s.cost_b)) continue;
      const double g = std::abs(s.cost_a - s.cost_b);
      std::size_t k = 0;
      while (k + 1 < out.by_gap.size() && g >= out.by_gap[k].hi) ++k;
      out.by_gap[k].tally.add(s.verdict);
    }
  }
  // By rank: the rank of the duel's better push (lower designed cost) among all scored pushes.
  std::vector<double> sorted;
  for (double x : c)
    if (std::isfinite(x)) sorted.push_back(x);
  std::sort(sorted.begin(), sorted.end());
  for (double q : {0.05, 0.1, 0.25, 0.5, 1.0}) {
    RankBin bin{q, {}};
    for (const auto& s : out.duels) {
      if (!std::isfinite(s.cost_a) || !std::isfinite(s.cost_b)) continue;
      const double better = std::min(s.cost_a, s.cost_b);
      const auto rank = std::lower_bound(sorted.begin(), sorted.end(), better) - sorted.begin();
      if (static_cast<double>(rank) < q * static_cast<double>(sorted.size()))
        bin.tally.add(s.verdict);
    }
    out.by_rank.push_back(bin);
  }
  // By terms: each non-empty subset, in the order j1, j2, j3, j1+j2, j1+j3, j2+j3, all.
  for (unsigned mask : {1u, 2u, 4u, 3u, 5u, 6u, 7u}) {
    TermsBin bin;
    if (mask & 1) bin.terms.push_back("j1");
    if (mask & 2) bin.terms.push_back("j2");
    if (mask & 4) bin.terms.push_back("j3");
    bin.tally = score(costs_of(d, w, mask), votes);
    out.by_terms.push_back(bin);
  }
  return out;
}

}  // namespace prefpush::analysis
