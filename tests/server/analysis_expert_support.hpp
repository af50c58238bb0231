#pragma once
// Simulated campaigns of the lexicographic expert for the analysis tests (issue 12, item 8).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "analysis/campaign_analysis.hpp"
#include "analysis/simulated_expert.hpp"
#include "backends/sim_backend_entry.hpp"
#include "pusher/params.hpp"
#include "pusher/simulate.hpp"
#include "rng.hpp"

namespace prefpush::analysis::test {

using engine::Outcome;

// `pushes` simulated pushes at uniform tau, `duels` random pairs voted by the expert.
inline std::shared_ptr<Dataset> expert_campaign(const LexicographicExpert& expert, int pushes,
                                                int duels, std::uint64_t seed) {
  auto d = std::make_shared<Dataset>();
  const hw::PusherParams params;
  d->space = backends::tau_space(params);
  Rng rng(seed);
  std::vector<SeenPush> what;
  for (int i = 0; i < pushes; ++i) {
    Eigen::VectorXd x(4);
    for (int j = 0; j < 4; ++j) x[j] = rng.uniform(d->space.params[j].low, d->space.params[j].high);
    const hw::Episode e =
        hw::simulate_episode({x[0], x[1], x[2], x[3]}, params, derive_seed(seed, 100 + i));
    d->pushes.push_back(
        Push{i + 1, x, e.cost, hw::CostWeights{}.total(e.cost), hw::to_string(e.status)});
    what.push_back(seen(e));
  }
  Rng votes(derive_seed(seed, 7));
  for (int k = 0; k < duels; ++k) {
    Vote v;
    v.duel_id = k + 1;
    v.expert_id = 1;
    v.a = static_cast<int>(votes.uniform() * pushes);
    do v.b = static_cast<int>(votes.uniform() * pushes);
    while (v.b == v.a);
    v.outcome = expert.prefer(what[v.a], what[v.b], votes);
    v.primary = true;
    d->votes.push_back(v);
  }
  return d;
}

inline std::string pct(const std::optional<double>& s) {
  char b[16];
  std::snprintf(b, sizeof b, "%.3f", s.value_or(NAN));
  return b;
}

}  // namespace prefpush::analysis::test
