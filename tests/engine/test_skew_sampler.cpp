// Truncated-MVN samplers of the duel-space latents (fast variants; the 10^6-draw versions are in
// test_skew_sampler_slow.cpp): moments against rejection sampling, Gibbs against LinESS, warm
// starts.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/duel_space.hpp"
#include "model/tmvn_sampler.hpp"
#include "rng.hpp"
#include "test_skew_sampler_common.hpp"
#include "test_skew_stats.hpp"

namespace prefpush::engine {
namespace {

using Kind = TmvnSamplerOptions::Kind;

TEST(TmvnSampler, FourDuelsMomentsMatchRejectionSampling) {
  skew_test::compare_with_rejection(skew_test::four_duels(), 200000, 50000, 11);
}

TEST(TmvnSampler, ContradictoryDuelsMomentsMatchRejectionSampling) {
  skew_test::compare_with_rejection(skew_test::contradictory_duels(), 200000, 50000, 12);
}

TmvnSamplerOptions options(Kind kind, int burnin, int samples, int thin = 1) {
  TmvnSamplerOptions o;
  o.kind = kind;
  o.burnin = burnin;
  o.samples = samples;
  o.thin = thin;
  return o;
}

TEST(TmvnSampler, FeasibleStartIsKeptAndTheChainStaysFeasible) {
  const DuelSpace s = skew_test::four_duels();
  const TruncatedMvn target(s.covariance_llt(), s.lower(), s.upper());
  const Eigen::Vector4d start(1.0, -1.0, 0.1, -2.0);
  ASSERT_TRUE(target.contains(start));
  for (Kind kind : {Kind::gibbs, Kind::liness}) {
    Rng rng(3);
    EXPECT_EQ(target.repair(start, rng), start);
    const TmvnDraws d = sample_tmvn(target, start, options(kind, 0, 500), rng);
    ASSERT_EQ(d.samples.rows(), 500);
    ASSERT_EQ(d.samples.cols(), 4);
    for (Eigen::Index r = 0; r < d.samples.rows(); ++r)
      ASSERT_TRUE(target.contains(d.samples.row(r).transpose())) << "row " << r;
    EXPECT_TRUE(target.contains(d.final_state));
    EXPECT_EQ(d.final_state, d.samples.row(499).transpose());
    EXPECT_NE(d.samples.row(0).transpose(), start);  // the chain moves
    // Warm start from the final state continues the chain.
    const TmvnDraws e = sample_tmvn(target, d.final_state, options(kind, 0, 10), rng);
    EXPECT_TRUE(target.contains(e.final_state));
  }
}

TEST(TmvnSampler, InfeasibleStartsAreRepaired) {
  const DuelSpace s = skew_test::four_duels();
  const TruncatedMvn target(s.covariance_llt(), s.lower(), s.upper());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd bad[] = {
      Eigen::Vector4d(-10.0, 10.0, 3.0, 50.0),  // every coordinate on the wrong side
      Eigen::Vector4d(1.0, nan, 0.0, -1.0),     // not finite
      Eigen::Vector4d(1.0, -1.0, 0.5, -2.0),    // exactly on a bound (bounds are open)
      Eigen::Vector2d(1.0, -1.0),               // previous iteration: fewer comparisons
      Eigen::VectorXd(),                        // cold start (v = 0)
  };
  for (Kind kind : {Kind::gibbs, Kind::liness}) {
    Rng rng(5);
    for (const Eigen::VectorXd& start : bad) {
      ASSERT_FALSE(target.contains(start));
      EXPECT_TRUE(target.contains(target.repair(start, rng)));
      const TmvnDraws d = sample_tmvn(target, start, options(kind, 0, 50), rng);
      for (Eigen::Index r = 0; r < d.samples.rows(); ++r)
        ASSERT_TRUE(target.contains(d.samples.row(r).transpose()));
    }
  }
  Rng rng(1);
  EXPECT_THROW(target.repair(Eigen::VectorXd::Zero(5), rng), std::invalid_argument);
}

TEST(TmvnSampler, RepairHandlesStartsFarInTheWrongTail) {
  // Conditional means 1e3 standard deviations beyond the bound: the truncated draws must still
  // land inside (Robert's exponential proposal, not rejection from the untruncated normal).
  const DuelSpace s = skew_test::contradictory_duels();
  const TruncatedMvn target(s.covariance_llt(), s.lower(), s.upper());
  Rng rng(9);
  const Eigen::Vector3d start(1e4, -1e4, -1e4);
  EXPECT_TRUE(target.contains(target.repair(start, rng)));
}

TEST(TmvnSampler, ThinningKeepsEveryThinthSweepAndStreamsAreReproducible) {
  const DuelSpace s = skew_test::four_duels();
  const TruncatedMvn target(s.covariance_llt(), s.lower(), s.upper());
  for (Kind kind : {Kind::gibbs, Kind::liness}) {
    Rng a(42), b(42);
    const TmvnDraws thin = sample_tmvn(target, Eigen::VectorXd(), options(kind, 7, 20, 3), a);
    const TmvnDraws full = sample_tmvn(target, Eigen::VectorXd(), options(kind, 7, 60, 1), b);
    for (int k = 0; k < 20; ++k)
      EXPECT_LT((thin.samples.row(k) - full.samples.row(3 * k + 2)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(TmvnSampler, OptionsAreChecked) {
  EXPECT_THROW(options(Kind::gibbs, -1, 10).check(), std::invalid_argument);
  EXPECT_THROW(options(Kind::gibbs, 0, -1).check(), std::invalid_argument);
  EXPECT_THROW(options(Kind::liness, 0, 10, 0).check(), std::invalid_argument);
  EXPECT_NO_THROW(options(Kind::liness, 0, 0, 1).check());
  EXPECT_EQ(tmvn_kind_from_string("gibbs"), Kind::gibbs);
  EXPECT_EQ(tmvn_kind_from_string("liness"), Kind::liness);
  EXPECT_THROW(tmvn_kind_from_string("hmc"), std::invalid_argument);
}

TEST(TruncatedMvn, RejectsInvalidTargets) {
  const Eigen::Matrix2d K = Eigen::Matrix2d::Identity();
  EXPECT_THROW(TruncatedMvn(K, Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1)),
               std::invalid_argument);
  EXPECT_THROW(TruncatedMvn(K, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)),
               std::invalid_argument);
  Eigen::Matrix2d bad;
  bad << 1, 2, 2, 1;
  EXPECT_THROW(TruncatedMvn(bad, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace prefpush::engine
