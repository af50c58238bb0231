// 10^6-draw versions of the sampler checks (LABEL slow), and Gibbs against LinESS at t = 30
// where rejection sampling is hopeless.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "model/duel_space.hpp"
#include "model/tmvn_sampler.hpp"
#include "rng.hpp"
#include "test_skew_sampler_common.hpp"
#include "test_skew_stats.hpp"

namespace prefpush::engine {
namespace {

TEST(TmvnSamplerSlow, FourDuelsMomentsMatchMillionRejectionDraws) {
  skew_test::compare_with_rejection(skew_test::four_duels(), 1000000, 400000, 21);
}

TEST(TmvnSamplerSlow, ContradictoryDuelsMomentsMatchMillionRejectionDraws) {
  skew_test::compare_with_rejection(skew_test::contradictory_duels(), 1000000, 400000, 22);
}

// 30 comparisons in 4-D: winner-stays sequence (the incumbent is the first point of every duel
// and is replaced when it loses), outcomes from a noisy utility, a few ties.
DuelSpace thirty_duels() {
  Kernel k{KernelType::matern52, Eigen::Vector4d(0.3, 0.4, 0.5, 0.6), 2.0};
  Rng rng(77);
  const int t = 30;
  Eigen::MatrixXd first(t, 4), second(t, 4);
  std::vector<Outcome> outcomes;
  auto utility = [](const Eigen::VectorXd& x) { return -3.0 * (x.array() - 0.4).square().sum(); };
  Eigen::VectorXd incumbent = Eigen::VectorXd::Constant(4, 0.5);
  for (int i = 0; i < t; ++i) {
    Eigen::VectorXd x(4);
    for (int j = 0; j < 4; ++j) x[j] = rng.uniform();
    first.row(i) = incumbent.transpose();
    second.row(i) = x.transpose();
    const double v = utility(x) - utility(incumbent) + rng.normal() * 0.5;
    if (v < -0.1) {
      outcomes.push_back(Outcome::a_better);
    } else if (v > 0.1) {
      outcomes.push_back(Outcome::b_better);
      incumbent = x;
    } else {
      outcomes.push_back(Outcome::tie);
    }
  }
  return DuelSpace(k, first, second, outcomes, 0.1);
}

TEST(TmvnSamplerSlow, GibbsAgreesWithLinessAtThirtyComparisons) {
  const DuelSpace s = thirty_duels();
  const TruncatedMvn target(s.covariance_llt(), s.lower(), s.upper());
  Rng rng(31);
  const Eigen::MatrixXd g = skew_test::chain(target, TmvnSamplerOptions::Kind::gibbs, 200000, rng);
  const Eigen::MatrixXd l = skew_test::chain(target, TmvnSamplerOptions::Kind::liness, 200000, rng);
  for (Eigen::Index r = 0; r < g.rows(); r += 997) {
    ASSERT_TRUE(target.contains(g.row(r).transpose()));
    ASSERT_TRUE(target.contains(l.row(r).transpose()));
  }
  skew_test::expect_agree(skew_test::batch_moments(g, 100), skew_test::batch_moments(l, 100),
                          "gibbs vs liness, t = 30");
}

}  // namespace
}  // namespace prefpush::engine
