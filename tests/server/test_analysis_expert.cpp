// Issue 12, item 8: on a simulated expert whose preferences are not a linear cost (lexicographic:
// goal, then smoothness beyond a threshold, then time; 10 % of answers flipped), the learned
// cost predicts held-out votes better than the best non-negative linear cost of the terms, as the
// reference paper found with a human. Also the pure consistency counts against a brute-force
// recount, and the expert's rule itself. The figures are printed (lines starting "[item 8]").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/campaign_analysis.hpp"
#include "analysis/simulated_expert.hpp"
#include "backends/sim_backend_entry.hpp"
#include "pusher/params.hpp"
#include "pusher/simulate.hpp"
#include "rng.hpp"

using namespace prefpush;
using namespace prefpush::analysis;
using engine::Outcome;

namespace {

// `pushes` simulated pushes at uniform tau, `duels` random pairs voted by the expert.
std::shared_ptr<Dataset> expert_campaign(const LexicographicExpert& expert, int pushes, int duels,
                                         std::uint64_t seed) {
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

std::string pct(const std::optional<double>& s) {
  char b[16];
  std::snprintf(b, sizeof b, "%.3f", s.value_or(NAN));
  return b;
}

}  // namespace

TEST(SimulatedExpert, LexicographicRule) {
  LexicographicExpert e;
  e.flip = 0;
  const SeenPush reach{{19.0, 1.0, 50.0}, 0.1}, miss{{3.0, 30.0, 0.1}, 0.0};
  EXPECT_EQ(e.rule(reach, miss), Outcome::a_better);  // the goal first, whatever the rest
  EXPECT_EQ(e.rule(miss, reach), Outcome::b_better);
  const SeenPush askew{{3.0, 1.0, 0.1}, 0.5};  // at the goal, but turned: not reached
  EXPECT_EQ(e.rule(reach, askew), Outcome::a_better);
  EXPECT_EQ(e.rule(askew, miss), Outcome::a_better);  // misses by 1 + 2.25 cm against 5.5 cm
  const SeenPush smooth_slow{{12.0, 2.0, 10.0}, 0.0}, rough_fast{{6.0, 0.5, 30.0}, 0.0};
  EXPECT_EQ(e.rule(smooth_slow, rough_fast), Outcome::a_better);  // then smoothness
  const SeenPush rougher{{6.0, 0.5, 40.0}, 0.0};
  EXPECT_EQ(e.rule(rough_fast, rougher), Outcome::a_better);
  const SeenPush fast{{6.0, 2.0, 19.0}, 0.0}, slow{{8.0, 0.1, 0.5}, 0.0};
  EXPECT_EQ(e.rule(fast, slow), Outcome::a_better);  // then time, not J2 nor J3
  const SeenPush close{{6.1, 3.0, 1.9}, 0.2};
  EXPECT_EQ(e.rule(fast, close), Outcome::tie);
  // Flips: about the configured share of strict answers is reversed, ties never.
  e.flip = 0.25;
  Rng rng(3);
  int flipped = 0;
  for (int i = 0; i < 4000; ++i) flipped += e.prefer(fast, slow, rng) == Outcome::b_better;
  EXPECT_NEAR(flipped / 4000.0, 0.25, 0.03);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(e.prefer(fast, close, rng), Outcome::tie);
}

TEST(Consistency, CountsMatchABruteForceRecount) {
  LexicographicExpert e;
  auto d = expert_campaign(e, 30, 40, 11);
  d->pushes[3].terms.reset();  // a failed push: its duels are unscored
  const hw::CostWeights w{0.1, 1.0, 1.0};
  std::vector<const Vote*> votes;
  for (const auto& v : d->votes) votes.push_back(&v);
  const DesignedConsistency c = designed_consistency(*d, votes, w);
  int agree = 0, disagree = 0, even = 0, tie = 0, unscored = 0;
  for (const auto& v : d->votes) {
    if (v.outcome == Outcome::tie) {
      ++tie;
      continue;
    }
    const auto& ta = d->pushes[v.a].terms;
    const auto& tb = d->pushes[v.b].terms;
    if (!ta || !tb) {
      ++unscored;
      continue;
    }
    if (w.total(*ta) == w.total(*tb)) {
      ++even;
      continue;
    }
    const bool a_cheaper = w.total(*ta) < w.total(*tb);
    ((v.outcome == Outcome::a_better) == a_cheaper ? agree : disagree)++;
  }
  EXPECT_EQ(c.tally.agree, agree);
  EXPECT_EQ(c.tally.disagree, disagree);
  EXPECT_EQ(c.tally.even, even);
  EXPECT_EQ(c.tally.tie, tie);
  EXPECT_EQ(c.tally.unscored, unscored);
  EXPECT_EQ(c.by_terms.size(), 7u);
  EXPECT_EQ(c.by_terms[6].tally.agree, agree);
  int binned = 0;
  for (const auto& g : c.by_gap)
    binned += g.tally.agree + g.tally.disagree + g.tally.even + g.tally.tie;
  EXPECT_EQ(binned, static_cast<int>(d->votes.size()) - unscored);
  EXPECT_EQ(c.by_rank.back().tally.agree, agree);
  // A constant cost predicts nothing: every strict vote is even, the share that of a coin.
  const Tally flat = score(std::vector<double>(d->pushes.size(), 1.0), votes);
  EXPECT_EQ(flat.even, static_cast<int>(d->votes.size()) - tie);
  EXPECT_DOUBLE_EQ(*flat.share(), 0.5);
}

namespace {
struct Shares {
  double learned = 0, linear = 0;
};
Shares heldout(const LexicographicExpert& expert, const char* label) {
  Shares sum;
  const int campaigns = 3;
  for (int s = 0; s < campaigns; ++s) {
    auto d = expert_campaign(expert, 60, 90, 1000 + s);
    AnalysisRequest req;
    req.weights = hw::CostWeights{0.1, 1.0, 1.0};
    req.folds = 5;
    const CampaignAnalysis a = analyse(s + 1, d, req, std::nullopt);
    std::printf(
        "[item 8] %s, campaign %d: %d duels (%d ties), designed (0.1,1,1) %s, fitted linear "
        "(%.3g, %.3g, %.3g) in-sample %s held-out %s, learned in-sample %s held-out %s\n",
        label, s + 1, static_cast<int>(a.votes.size()), a.designed->tally.tie,
        pct(a.designed->tally.share()).c_str(), a.linear.weights.a1, a.linear.weights.a2,
        a.linear.weights.a3, pct(a.linear.in_sample.share()).c_str(),
        pct(a.linear.heldout.share()).c_str(), pct(a.learned.in_sample.share()).c_str(),
        pct(a.learned.heldout.share()).c_str());
    sum.learned += *a.learned.heldout.share() / campaigns;
    sum.linear += *a.linear.heldout.share() / campaigns;
  }
  std::printf(
      "[item 8] %s: mean held-out share over %d campaigns: learned %.3f, fitted linear %.3f\n",
      label, campaigns, sum.learned, sum.linear);
  return sum;
}
}  // namespace

TEST(SimulatedExpert, LearnedCostBeatsTheBestLinearCostOnHeldOutVotes) {
  const Shares s = heldout(LexicographicExpert{}, "goal reached square");  // flip 0.1
  EXPECT_GT(s.learned, s.linear);
}

TEST(SimulatedExpert, OnTheTermsAloneTheLinearCostIsHardToBeat) {
  // The same rule without the heading (it looks at J1, J2, J3 only): reported, not asserted
  // either way; the fitted linear cost sees the very terms the rule orders.
  LexicographicExpert terms_only;
  terms_only.heading_tol_rad = std::numeric_limits<double>::infinity();
  terms_only.half_side_cm = 0;
  const Shares s = heldout(terms_only, "terms only");
  EXPECT_GT(s.linear, 0.5);
  EXPECT_GT(s.learned, 0.5);
}
