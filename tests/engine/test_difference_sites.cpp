// Votes on the same pair of points share one coordinate of the comparison space
// (model/delta_space.hpp). Each fit on the pairs is checked against the same fit with one
// coordinate per vote, the rows of M repeated, which is the model written out vote by vote.
#include <gtest/gtest.h>

#include <cmath>

#include "model/delta_space.hpp"
#include "model/ep.hpp"
#include "model/laplace.hpp"
#include "model/learned_cost.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

// Many experts on few duels: m votes on `pairs` random pairs of n points, each vote in either
// order, outcomes from a hidden utility with noise (so a pair gets both outcomes) and ties.
PreferenceData repeated_votes(int n, int pairs, int m, std::uint64_t seed) {
  Rng rng(seed);
  PreferenceData data;
  data.X.resize(n, 2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2; ++j) data.X(i, j) = rng.uniform();
  auto u = [&](int i) { return 2 * std::sin(3 * data.X(i, 0)) + data.X(i, 1); };
  std::vector<std::pair<int, int>> duels;
  for (int j = 0; j < pairs; ++j) {
    const int a = static_cast<int>(rng.below(n));
    int b = static_cast<int>(rng.below(n - 1));
    if (b >= a) ++b;
    duels.emplace_back(a, b);
  }
  for (int k = 0; k < m; ++k) {
    auto [a, b] = duels[k < pairs ? k : rng.below(pairs)];
    if (rng.uniform() < 0.5) std::swap(a, b);
    const double diff = u(a) - u(b) + 0.5 * rng.normal();
    data.first.push_back(a);
    data.second.push_back(b);
    data.outcome.push_back(std::abs(diff) < 0.1 ? Outcome::tie
                           : diff > 0           ? Outcome::a_better
                                                : Outcome::b_better);
  }
  return data;
}

Eigen::MatrixXd test_points(int count) {
  Rng rng(99);
  Eigen::MatrixXd U(count, 2);
  for (int i = 0; i < count; ++i) U.row(i) << rng.uniform(), rng.uniform();
  return U;
}

void expect_same_posterior(const LatentPosterior& a, const LatentPosterior& b, double tol) {
  const Eigen::MatrixXd U = test_points(12);
  Eigen::VectorXd ma, sa, mb, sb;
  a.predict(U, ma, sa);
  b.predict(U, mb, sb);
  for (Eigen::Index i = 0; i < U.rows(); ++i) {
    EXPECT_NEAR(ma[i], mb[i], tol * (1 + std::abs(mb[i]))) << i;
    EXPECT_NEAR(sa[i], sb[i], tol * (1 + sb[i])) << i;
  }
}

const Kernel kKernel{KernelType::se, Eigen::Vector2d(0.3, 0.45), 6.0};

TEST(DifferenceSites, RepeatedPairsShareACoordinateSeenFromTheirFirstVote) {
  PreferenceData data;
  data.X = Eigen::MatrixXd::Zero(4, 1);
  data.first = {0, 2, 1, 1, 0};
  data.second = {1, 3, 0, 0, 1};
  data.outcome = {Outcome::a_better, Outcome::b_better, Outcome::b_better, Outcome::tie,
                  Outcome::a_better};
  const DifferenceSites s = difference_sites(data);
  ASSERT_EQ(s.pairs(), 2);
  EXPECT_EQ(s.first, (std::vector<int>{0, 2}));
  EXPECT_EQ(s.second, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.pair, (std::vector<int>{0, 1, 0, 0, 0}));
  // The third vote, 1 against 0 won by 0, is a vote for the pair's first point.
  EXPECT_EQ(s.outcome, (std::vector<Outcome>{Outcome::a_better, Outcome::b_better,
                                             Outcome::a_better, Outcome::tie, Outcome::a_better}));

  data.first.resize(2);
  data.second.resize(2);
  data.outcome.resize(2);
  const DifferenceSites distinct = difference_sites(data);
  EXPECT_EQ(distinct.pairs(), 2);
  EXPECT_TRUE(distinct.pair.empty());  // each vote its own coordinate, as before pairs
  EXPECT_EQ(distinct.outcome, data.outcome);
}

TEST(LaplaceOnPairs, MatchesOneCoordinatePerVote) {
  const PreferenceData data = repeated_votes(10, 7, 45, 3);
  const DifferenceSites sites = difference_sites(data);
  ASSERT_EQ(sites.pairs(), 7);
  const LaplaceFit pairs = fit_laplace(data, kKernel, 0.5, {}, true);
  ASSERT_TRUE(pairs.result.converged);
  EXPECT_EQ(pairs.result.beta.size(), 7);

  const Eigen::MatrixXd K = kKernel.gram(data.X);
  const Eigen::MatrixXd M = gather_difference(K, data.first, data.second);
  std::vector<Eigen::MatrixXd> dM;
  for (int j = 0; j < 2; ++j)
    dM.push_back(
        gather_difference(kKernel.gram_dlog_lengthscale(data.X, j), data.first, data.second));
  dM.push_back(M);
  const LaplaceResult votes = laplace_delta(M, data.outcome, 0.5, {}, &dM);
  ASSERT_TRUE(votes.converged);
  EXPECT_NEAR(pairs.result.log_evidence, votes.log_evidence, 1e-7);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(pairs.result.gradient[j], votes.gradient[j], 1e-6) << j;
  expect_same_posterior(
      pairs.posterior,
      LatentPosterior(kKernel, data.X, data.first, data.second, votes.beta, votes.S), 1e-7);
}

TEST(EpOnPairs, MatchesOneCoordinatePerVote) {
  const PreferenceData data = repeated_votes(10, 7, 45, 4);
  const EpFit pairs = fit_ep(data, kKernel, 0.5);
  ASSERT_TRUE(pairs.result.converged);
  EXPECT_EQ(pairs.result.site_tau.size(), 45);  // a site per vote
  EXPECT_EQ(pairs.result.S.rows(), 7);

  const Eigen::MatrixXd M = gather_difference(kKernel.gram(data.X), data.first, data.second);
  const EpResult votes = ep_delta(M, data.outcome, 0.5);
  ASSERT_TRUE(votes.converged);
  EXPECT_NEAR(pairs.result.log_evidence, votes.log_evidence, 1e-6);
  expect_same_posterior(
      pairs.posterior,
      LatentPosterior(kKernel, data.X, data.first, data.second, votes.beta, votes.S), 1e-6);
}

// EP's evidence with two votes on one pair, against the integral it approximates: with prior
// variance v of the difference, log of the integral of N(z; 0, v) Phi(z / sqrt 2)^2 (two votes
// for a; no threshold without ties), by the trapezoidal rule. EP is not exact with two sites on
// one variable, and less so where the prior is wide (0.055 at v = 50, the same with the pair
// written as two coordinates, since the two forms are one model).
TEST(EpOnPairs, TwoVotesOnOnePairAreCloseToTheExactEvidence) {
  for (const auto& [v, tolerance] : {std::pair{0.5, 0.005}, {4.0, 0.02}, {50.0, 0.07}}) {
    Eigen::MatrixXd M(1, 1);
    M << v;
    const EpResult r = ep_delta(M, {Outcome::a_better, Outcome::a_better}, 0.0, {}, {0, 0});
    ASSERT_TRUE(r.converged);
    const double sd = std::sqrt(v);
    const int steps = 200000;
    const double lo = -12 * sd, h = 24 * sd / steps;
    double sum = 0;
    for (int i = 0; i <= steps; ++i) {
      const double z = lo + i * h;
      const double phi = 0.5 * std::erfc(-z / 2.0);  // Phi(z / sqrt 2)
      const double w = (i == 0 || i == steps) ? 0.5 : 1.0;
      sum += w * std::exp(-0.5 * z * z / v) / std::sqrt(2 * M_PI * v) * phi * phi;
    }
    EXPECT_NEAR(r.log_evidence, std::log(sum * h), tolerance) << v;
  }
}

// The learned cost of issue 12 from many experts' votes on a campaign's duels is the same model
// as before pairs: its frozen posterior (for a given kernel; the hyperparameter fit reads the
// Laplace evidence, checked above) gives the costs of the vote-by-vote fit.
TEST(LearnedCostOnPairs, CostsEqualTheVoteByVoteModel) {
  const PreferenceData data = repeated_votes(12, 9, 80, 5);
  Space space;
  space.params = {{"a", 0.0, 1.0, ""}, {"b", 0.0, 1.0, ""}};
  std::vector<Comparison> comps;
  for (int k = 0; k < data.comparisons(); ++k)
    comps.push_back({data.X.row(data.first[k]).transpose(), data.X.row(data.second[k]).transpose(),
                     data.outcome[k]});
  const LearnedCost cost(space, comps, kKernel, 0.5);
  ASSERT_TRUE(cost.converged());
  const Eigen::MatrixXd M = gather_difference(kKernel.gram(data.X), data.first, data.second);
  const EpResult votes = ep_delta(M, data.outcome, 0.5);
  ASSERT_TRUE(votes.converged);
  const LatentPosterior reference(kKernel, data.X, data.first, data.second, votes.beta, votes.S);
  const Eigen::MatrixXd U = test_points(8);
  for (Eigen::Index i = 0; i < U.rows(); ++i)
    EXPECT_NEAR(cost.cost(U.row(i).transpose()), -reference.mean(U.row(i).transpose()), 1e-6);
}

}  // namespace
}  // namespace prefpush::engine
