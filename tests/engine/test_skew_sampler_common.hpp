#pragma once
// The sampler-vs-rejection comparison shared by the fast (unit) and the 10^6-draw (slow) tests.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <string>

#include "model/duel_space.hpp"
#include "model/tmvn_sampler.hpp"
#include "rng.hpp"
#include "test_skew_stats.hpp"

namespace prefpush::engine::skew_test {

// Exact draws of v | box: draws of N(0, K_v) kept when inside the box. Returns the accepted rows.
inline Eigen::MatrixXd rejection_draws(const TruncatedMvn& target, long proposals, Rng& rng) {
  const Eigen::Index t = target.dim();
  Eigen::MatrixXd out(proposals / 4 + 16, t);
  Eigen::Index kept = 0;
  Eigen::VectorXd z(t);
  for (long k = 0; k < proposals; ++k) {
    for (Eigen::Index i = 0; i < t; ++i) z[i] = rng.normal();
    const Eigen::VectorXd v = target.cholesky_factor() * z;
    if (!target.contains(v)) continue;
    if (kept == out.rows()) out.conservativeResize(2 * out.rows(), Eigen::NoChange);
    out.row(kept++) = v.transpose();
  }
  return out.topRows(kept);
}

inline Eigen::MatrixXd chain(const TruncatedMvn& target, TmvnSamplerOptions::Kind kind, int samples,
                             Rng& rng) {
  TmvnSamplerOptions o;
  o.kind = kind;
  o.burnin = 1000;
  o.samples = samples;
  o.thin = 1;
  return sample_tmvn(target, Eigen::VectorXd(), o, rng).samples;
}

// Mean and covariance of v from Gibbs and from LinESS against rejection sampling (and Gibbs
// against LinESS). Chains use 100 batches for their standard errors.
inline void compare_with_rejection(const DuelSpace& space, long proposals, int chain_samples,
                                   std::uint64_t seed) {
  const TruncatedMvn target(space.covariance_llt(), space.lower(), space.upper());
  Rng rng(seed);
  const Eigen::MatrixXd exact = rejection_draws(target, proposals, rng);
  // The acceptance rate sets the precision of the reference; it must leave >= 2000 draws.
  ASSERT_GT(exact.rows(), 2000) << "acceptance " << double(exact.rows()) / proposals;
  const Moments ref = batch_moments(exact, exact.rows());
  const Moments gibbs =
      batch_moments(chain(target, TmvnSamplerOptions::Kind::gibbs, chain_samples, rng), 100);
  const Moments liness =
      batch_moments(chain(target, TmvnSamplerOptions::Kind::liness, chain_samples, rng), 100);
  expect_agree(gibbs, ref, "gibbs vs rejection");
  expect_agree(liness, ref, "liness vs rejection");
  expect_agree(gibbs, liness, "gibbs vs liness");
  // The tolerances are meaningful: the standard errors are small against the spread of v.
  for (Eigen::Index i = 0; i < ref.mean.size(); ++i) {
    EXPECT_LT(gibbs.mean_se[i], 0.05 * std::sqrt(ref.cov(i, i)));
    EXPECT_LT(ref.mean_se[i], 0.05 * std::sqrt(ref.cov(i, i)));
  }
}

}  // namespace prefpush::engine::skew_test
