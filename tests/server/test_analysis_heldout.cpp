// Issue 12, item 8: on a simulated expert whose preferences are not a linear cost (lexicographic:
// the goal reached square, then smoothness beyond a threshold, then time; 10 % of answers
// flipped), the learned cost predicts held-out votes better than the best non-negative linear
// cost of the terms, as the reference paper found with a human. The figures are printed (lines
// starting "[item 8]"); README, "Analysis", quotes them.
#include "analysis_expert_support.hpp"

using namespace prefpush;
using namespace prefpush::analysis;
using namespace prefpush::analysis::test;

namespace {
struct Shares {
  double learned = 0, linear = 0, best_linear_in_sample = 0;
};

// Brute force: the highest in-sample share of any linear cost w . (J1, J2, J3), w >= 0, over a
// grid of directions on the simplex of RMS-scaled terms (the scale of w does not change the
// order). An optimistic bound for any linear cost: it is fitted to the very votes it is scored on.
double best_linear_share(const Dataset& d, const std::vector<const Vote*>& votes) {
  Eigen::Vector3d rms = Eigen::Vector3d::Zero();
  for (const Vote* v : votes)
    for (int k : {v->a, v->b}) {
      const auto& t = *d.pushes[k].terms;
      rms += Eigen::Vector3d(t.j1 * t.j1, t.j2 * t.j2, t.j3 * t.j3);
    }
  rms = (rms / (2.0 * votes.size())).cwiseSqrt();
  double best = 0;
  const int n = 50;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const Eigen::Vector3d w(i / double(n) / rms[0], j / double(n) / rms[1],
                              (n - i - j) / double(n) / rms[2]);
      std::vector<double> c;
      for (const auto& p : d.pushes)
        c.push_back(w.dot(Eigen::Vector3d(p.terms->j1, p.terms->j2, p.terms->j3)));
      best = std::max(best, score(c, votes).share().value_or(0));
    }
  return best;
}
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
    const double grid = best_linear_share(*d, a.votes);
    std::printf("[item 8] %s, campaign %d: best linear cost on a grid of w >= 0, in sample %.3f\n",
                label, s + 1, grid);
    sum.best_linear_in_sample += grid / campaigns;
    sum.learned += *a.learned.heldout.share() / campaigns;
    sum.linear += *a.linear.heldout.share() / campaigns;
  }
  std::printf(
      "[item 8] %s: mean over %d campaigns: held-out learned %.3f, held-out fitted linear %.3f; "
      "best linear on the grid, in sample, %.3f\n",
      label, campaigns, sum.learned, sum.linear, sum.best_linear_in_sample);
  return sum;
}
}  // namespace

TEST(SimulatedExpert, LearnedCostBeatsTheBestLinearCostOnHeldOutVotes) {
  const Shares s = heldout(LexicographicExpert{}, "goal reached square");  // flip 0.1
  EXPECT_GT(s.learned, s.linear);
  // Even the best linear cost scored on the votes it was chosen on stays below the learned
  // cost's held-out share.
  EXPECT_GT(s.learned, s.best_linear_in_sample);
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
