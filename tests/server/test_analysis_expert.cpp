// Issue 12, item 8 (unit part): the lexicographic simulated expert's rule and flips, and the
// consistency counts against a brute-force recount (ties, even and unscored duels apart), and
// the steps a long analysis tells as it goes.
#include "analysis_expert_support.hpp"

using namespace prefpush;
using namespace prefpush::analysis;
using namespace prefpush::analysis::test;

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

// Each step of a long analysis is told as it begins, in order and with its stage's count, and a
// stop asked for ends the run before the next step: the CLI and the page show these steps.
TEST(AnalysisSteps, EachFitAndSeedIsToldBeforeItRunsAndAStopEndsTheRun) {
  auto d = expert_campaign(LexicographicExpert{}, 12, 20, 3);
  for (std::size_t i = 0; i < d->votes.size(); ++i) {  // two experts, every vote the model's
    d->votes[i].expert_id = 1 + static_cast<std::int64_t>(i % 2);
    d->votes[i].expert_name = i % 2 ? "bea" : "al";
  }
  AnalysisRequest req;
  req.folds = 3;
  std::vector<std::string> told;
  Watch watch{
      {}, [&](const Step& s) {
        told.push_back(s.stage + " " + std::to_string(s.index) + "/" + std::to_string(s.count));
      }};
  const CampaignAnalysis a = analyse(1, d, req, std::nullopt, watch);
  EXPECT_EQ(told,
            (std::vector<std::string>{"learned cost 1/4", "learned cost 2/4", "learned cost 3/4",
                                      "learned cost 4/4", "experts 1/2", "experts 2/2"}));
  ASSERT_TRUE(a.learned.model);

  told.clear();
  BoSettings bo;
  bo.method = "random";
  bo.budget = 4;
  bo.seeds = 3;
  bo_on_learned(*a.learned.model, *d, bo, watch);
  EXPECT_EQ(told, (std::vector<std::string>{"bo 1/3", "bo 2/3", "bo 3/3"}));

  // Asked to stop once two steps were told: the third is neither told nor run.
  told.clear();
  watch.stop = [&] { return told.size() == 2; };
  EXPECT_THROW(analyse(1, d, req, std::nullopt, watch), Stopped);
  EXPECT_EQ(told, (std::vector<std::string>{"learned cost 1/4", "learned cost 2/4"}));
}
