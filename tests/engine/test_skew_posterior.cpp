// Duel space and the Gaussian posterior of u given v, against direct dense Gaussian conditioning
// of the explicitly built joint of (u(X*), v) (pbo-methods.md §2).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <stdexcept>
#include <vector>

#include "kernel/kernel.hpp"
#include "model/duel_space.hpp"
#include "model/skew_posterior.hpp"
#include "test_skew_stats.hpp"

namespace prefpush::engine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A = [-I, I] over the flat points [first; second].
Eigen::MatrixXd difference_matrix(int t) {
  Eigen::MatrixXd A(t, 2 * t);
  A << -Eigen::MatrixXd::Identity(t, t), Eigen::MatrixXd::Identity(t, t);
  return A;
}

Eigen::MatrixXd test_points() {
  Eigen::MatrixXd X(4, 2);
  X << 0.1, 0.1, 0.5, 0.6, 0.47, 0.52, 0.9, 0.8;  // the second one is a training point
  return X;
}

TEST(DuelSpace, CovarianceIsDifferenceOfNoisyEvaluationsAndBoundsFollowOutcomes) {
  for (const DuelSpace& s : {skew_test::four_duels(), skew_test::contradictory_duels()}) {
    const int t = s.comparisons();
    const Eigen::MatrixXd A = difference_matrix(t);
    const Eigen::MatrixXd Kflat =
        s.kernel().gram(s.flat_points()) + Eigen::MatrixXd::Identity(2 * t, 2 * t);
    const Eigen::MatrixXd expected = A * Kflat * A.transpose();
    EXPECT_LT((s.covariance() - expected).cwiseAbs().maxCoeff(), 1e-12);
    // Positive definite although points repeat (noise is per evaluation): K_v >= 2 I.
    EXPECT_GT(
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.covariance()).eigenvalues().minCoeff(),
        2.0 - 1e-9);
    for (int i = 0; i < t; ++i) {
      const double d = s.indifference();
      switch (s.outcomes()[static_cast<std::size_t>(i)]) {
        case Outcome::a_better:
          EXPECT_EQ(s.lower()[i], -kInf);
          EXPECT_EQ(s.upper()[i], -d);
          break;
        case Outcome::b_better:
          EXPECT_EQ(s.lower()[i], d);
          EXPECT_EQ(s.upper()[i], kInf);
          break;
        case Outcome::tie:
          EXPECT_EQ(s.lower()[i], -d);
          EXPECT_EQ(s.upper()[i], d);
          break;
      }
    }
    const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(2 * t, -1.0, 2.0);
    EXPECT_LT((s.difference(f) - A * f).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(DuelSpace, RejectsInconsistentInput) {
  Kernel k{KernelType::se, Eigen::Vector2d(0.3, 0.3), 1.0};
  const Eigen::MatrixXd P = Eigen::MatrixXd::Constant(2, 2, 0.5);
  EXPECT_THROW(DuelSpace(k, P, P, {Outcome::tie}, 0.5), std::invalid_argument);
  EXPECT_THROW(DuelSpace(k, P, P, {Outcome::tie, Outcome::a_better}, 0.0), std::invalid_argument);
  EXPECT_THROW(DuelSpace(k, P, Eigen::MatrixXd::Constant(2, 3, 0.5),
                         {Outcome::a_better, Outcome::a_better}, 0.1),
               std::invalid_argument);
  EXPECT_THROW(DuelSpace(k, P, P, {Outcome::a_better, Outcome::a_better}, -1.0),
               std::invalid_argument);
  // No comparisons at all is valid (prior sample paths).
  const DuelSpace empty(k, Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 2), {}, 0.1);
  EXPECT_EQ(empty.comparisons(), 0);
  EXPECT_EQ(empty.cross_covariance(test_points()).cols(), 0);
}

TEST(DuelSpace, CrossCovarianceGradientMatchesFiniteDifferences) {
  for (const DuelSpace& s : {skew_test::four_duels(), skew_test::contradictory_duels()}) {
    const Eigen::Vector2d x(0.37, 0.61);
    const Eigen::MatrixXd G = s.cross_covariance_grad(x);
    const double h = 1e-6;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      const Eigen::RowVectorXd fd =
          (s.cross_covariance(xp.transpose()) - s.cross_covariance(xm.transpose())) / (2 * h);
      EXPECT_LT((G.row(j) - fd).cwiseAbs().maxCoeff(), 1e-7);
    }
  }
}

TEST(ConditionalPosterior, MatchesDenseConditioningOfTheJointGaussian) {
  for (const DuelSpace& s : {skew_test::four_duels(), skew_test::contradictory_duels()}) {
    const int t = s.comparisons();
    const Eigen::MatrixXd Xs = test_points();
    const Eigen::Index n = Xs.rows();
    // Joint of (u(X*), u(X_flat) + eps), then of (u(X*), v) through B = diag(I, A).
    Eigen::MatrixXd Z(n + 2 * t, 2);
    Z << Xs, s.flat_points();
    Eigen::MatrixXd S = s.kernel().gram(Z);
    S.bottomRightCorner(2 * t, 2 * t) += Eigen::MatrixXd::Identity(2 * t, 2 * t);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n + t, n + 2 * t);
    B.topLeftCorner(n, n).setIdentity();
    B.bottomRightCorner(t, 2 * t) = difference_matrix(t);
    const Eigen::MatrixXd J = B * S * B.transpose();
    const Eigen::MatrixXd Suv = J.topRightCorner(n, t);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(J.bottomRightCorner(t, t));
    const Eigen::MatrixXd cov_ref = J.topLeftCorner(n, n) - Suv * lu.solve(Suv.transpose());

    // Several values of v (feasibility is irrelevant for the conditional Gaussian).
    Eigen::MatrixXd V(3, t);
    V.setZero();
    for (int i = 0; i < t; ++i) {
      V(0, i) = 0.7 * (i + 1);
      V(1, i) = -1.3 + 0.4 * i;
      V(2, i) = (i % 2 ? 2.0 : -0.5);
    }
    const ConditionalPosterior post(s, V);
    EXPECT_EQ(post.samples(), 3);
    const Eigen::MatrixXd mean_ref = Suv * lu.solve(V.transpose());
    EXPECT_LT((post.mean(Xs) - mean_ref).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((post.covariance(Xs) - cov_ref).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((post.variance(Xs) - cov_ref.diagonal()).cwiseAbs().maxCoeff(), 1e-10);
    for (Eigen::Index j = 0; j < n; ++j) {
      const ConditionalPosterior::PointMoments m = post.at(Xs.row(j).transpose());
      EXPECT_LT((m.mean - mean_ref.row(j).transpose()).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_NEAR(m.variance, cov_ref(j, j), 1e-10);
    }
  }
}

TEST(ConditionalPosterior, PointGradientsMatchFiniteDifferences) {
  for (const DuelSpace& s : {skew_test::four_duels(), skew_test::contradictory_duels()}) {
    Eigen::MatrixXd V = Eigen::MatrixXd::Ones(2, s.comparisons());
    V.row(1) *= -2.0;
    const ConditionalPosterior post(s, V);
    for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.37, 0.61), Eigen::Vector2d(0.9, 0.05)}) {
      const ConditionalPosterior::PointMoments m = post.at(x);
      const double h = 1e-6;
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        const ConditionalPosterior::PointMoments mp = post.at(xp), mm = post.at(xm);
        EXPECT_LT(
            (m.mean_grad.row(j).transpose() - (mp.mean - mm.mean) / (2 * h)).cwiseAbs().maxCoeff(),
            1e-6);
        EXPECT_NEAR(m.variance_grad[j], (mp.variance - mm.variance) / (2 * h), 1e-6);
      }
    }
  }
}

TEST(ConditionalPosterior, RejectsSamplesOfTheWrongLength) {
  EXPECT_THROW(ConditionalPosterior(skew_test::four_duels(), Eigen::MatrixXd::Zero(2, 3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace prefpush::engine
