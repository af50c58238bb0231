#pragma once
// Monte-Carlo helpers of the skew-GP tests: moments with standard errors from batch means, and
// the duel data sets the sampler tests share.
//
// Tolerances: an estimate from a chain or from rejection sampling is compared with another one
// (or with a closed form) by |a - b| <= z sqrt(se_a^2 + se_b^2) with z = 4.5. Standard errors come
// from batch means (batch length >> autocorrelation time, so they account for the chain's
// effective sample size; iid samples are the case batch = 1 draw). For one comparison a true
// difference of 0 then fails with probability 7e-6; the tests make < 100 such comparisons per
// program (and their seeds are fixed, so a pass is reproducible).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "kernel/kernel.hpp"
#include "model/duel_space.hpp"

namespace prefpush::engine::skew_test {

inline constexpr double kZ = 4.5;

struct Moments {
  Eigen::VectorXd mean, mean_se;
  Eigen::MatrixXd cov, cov_se;
};

// Rows of X are draws; consecutive draws are grouped into `batches` batches (iid: batches = rows).
inline Moments batch_moments(const Eigen::MatrixXd& X, Eigen::Index batches) {
  const Eigen::Index n = X.rows(), t = X.cols();
  const Eigen::Index len = n / batches;
  const Eigen::Index used = len * batches;
  const Eigen::MatrixXd Y = X.topRows(used);
  Moments m;
  m.mean = Y.colwise().mean().transpose();
  const Eigen::MatrixXd C = Y.rowwise() - m.mean.transpose();
  m.cov = C.transpose() * C / static_cast<double>(used);
  auto batch_se = [&](const Eigen::VectorXd& series) {
    Eigen::VectorXd bm(batches);
    for (Eigen::Index b = 0; b < batches; ++b) bm[b] = series.segment(b * len, len).mean();
    const double mu = bm.mean();
    const double var = (bm.array() - mu).square().sum() / static_cast<double>(batches - 1);
    return std::sqrt(var / static_cast<double>(batches));
  };
  m.mean_se.resize(t);
  m.cov_se.resize(t, t);
  for (Eigen::Index i = 0; i < t; ++i) {
    m.mean_se[i] = batch_se(C.col(i));
    for (Eigen::Index j = 0; j <= i; ++j) {
      m.cov_se(i, j) = batch_se(C.col(i).cwiseProduct(C.col(j)));
      m.cov_se(j, i) = m.cov_se(i, j);
    }
  }
  return m;
}

inline void expect_agree(const Moments& a, const Moments& b, const std::string& what) {
  for (Eigen::Index i = 0; i < a.mean.size(); ++i) {
    const double tol = kZ * std::hypot(a.mean_se[i], b.mean_se[i]);
    EXPECT_NEAR(a.mean[i], b.mean[i], tol) << what << ": mean of v_" << i;
    for (Eigen::Index j = 0; j <= i; ++j) {
      const double tc = kZ * std::hypot(a.cov_se(i, j), b.cov_se(i, j));
      EXPECT_NEAR(a.cov(i, j), b.cov(i, j), tc) << what << ": cov(v_" << i << ", v_" << j << ")";
    }
  }
}

// Four comparisons in 2-D (SE kernel): an incumbent x2 repeated in three of them, one tie.
inline DuelSpace four_duels() {
  Kernel k{KernelType::se, Eigen::Vector2d(0.3, 0.5), 1.0};
  Eigen::MatrixXd first(4, 2), second(4, 2);
  first << 0.2, 0.3, 0.5, 0.6, 0.5, 0.6, 0.45, 0.55;
  second << 0.5, 0.6, 0.8, 0.1, 0.45, 0.55, 0.2, 0.3;
  return DuelSpace(k, first, second,
                   {Outcome::b_better, Outcome::a_better, Outcome::tie, Outcome::a_better}, 0.5);
}

// Three comparisons (Matérn 5/2, larger outputscale) where the same pair is judged both ways:
// conditional means then sit on the wrong side of the bounds, the regime where a wrong
// exponential proposal (scale instead of rate) biases the draws.
inline DuelSpace contradictory_duels() {
  Kernel k{KernelType::matern52, Eigen::Vector2d(0.4, 0.4), 3.0};
  Eigen::MatrixXd first(3, 2), second(3, 2);
  first << 0.1, 0.9, 0.1, 0.9, 0.7, 0.2;
  second << 0.3, 0.7, 0.3, 0.7, 0.3, 0.7;
  return DuelSpace(k, first, second, {Outcome::a_better, Outcome::b_better, Outcome::b_better},
                   0.2);
}

}  // namespace prefpush::engine::skew_test
