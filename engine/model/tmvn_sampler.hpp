#pragma once
// MCMC for the zero-mean multivariate normal N(0, Sigma) truncated to a box lower < v < upper
// (the posterior of the duel-space latents, duel_space.hpp). Two kernels:
//  * Gibbs (pbo-methods.md §4, as in the HB reference): coordinate j is drawn from its
//    conditional N(v_j - (Q v)_j / Q_jj, 1 / Q_jj) truncated to its bounds, Q = Sigma^{-1};
//    Q v is maintained incrementally, so one sweep is O(t^2). The one-dimensional draws are exact
//    (truncated_normal.hpp: exponential proposal with RATE alpha, not the reference's scale).
//  * LinESS (Gessner, Kanjilal & Hennig 2020, "Integrals over Gaussians under linear domain
//    constraints"): elliptical slice sampling with the slice given by the constraints: draw
//    nu ~ N(0, Sigma), compute analytically the set of angles theta where v cos(theta) +
//    nu sin(theta) lies in the box (a union of arcs), draw theta uniformly on it. Rejection-free;
//    O(t^2) per step (for nu = L z).
// One "sweep" = one Gibbs pass over all coordinates, or one LinESS step.
#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <string>

#include "rng.hpp"

namespace prefpush::engine {

// The target: N(0, Sigma) restricted to lower < v < upper. Factorisations are computed once here.
class TruncatedMvn {
 public:
  // Throws std::invalid_argument on size mismatch, lower >= upper somewhere, NaN bounds, or a
  // covariance that is not positive definite.
  TruncatedMvn(const Eigen::MatrixXd& covariance, Eigen::VectorXd lower, Eigen::VectorXd upper);
  // Reuses an existing Cholesky factorisation of Sigma (e.g. DuelSpace::covariance_llt()).
  TruncatedMvn(const Eigen::LLT<Eigen::MatrixXd>& covariance_llt, Eigen::VectorXd lower,
               Eigen::VectorXd upper);

  int dim() const { return static_cast<int>(lower_.size()); }
  const Eigen::MatrixXd& cholesky_factor() const { return L_; }  // Sigma = L L^T, L lower
  const Eigen::MatrixXd& precision() const { return Q_; }        // Sigma^{-1}
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  // Strictly inside the box (and finite, right size).
  bool contains(const Eigen::VectorXd& v) const;

  // A feasible chain state from a warm start: `start` itself when contains(start). Otherwise a
  // start shorter than dim() (the previous iteration had fewer comparisons) is padded with zeros,
  // non-finite entries are set to 0 and entries are clamped into the box, and one Gibbs sweep is
  // run from there: every coordinate is then a draw from its truncated conditional, hence inside
  // its bounds. An empty start means "from v = 0". Throws if start is longer than dim().
  Eigen::VectorXd repair(const Eigen::VectorXd& start, Rng& rng) const;

  // One Gibbs sweep / one LinESS step in place; v must satisfy contains(v) for LinESS (for Gibbs
  // any finite v).
  void gibbs_sweep(Eigen::VectorXd& v, Rng& rng) const;
  void liness_step(Eigen::VectorXd& v, Rng& rng) const;

 private:
  void init(const Eigen::LLT<Eigen::MatrixXd>& llt);
  Eigen::MatrixXd L_;
  Eigen::MatrixXd Q_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

struct TmvnSamplerOptions {
  enum class Kind { gibbs, liness };
  Kind kind = Kind::gibbs;
  int burnin = 200;    // sweeps discarded after the (repaired) start, >= 0
  int samples = 1000;  // draws returned, >= 0
  int thin = 1;        // sweeps per returned draw, >= 1
  // Throws std::invalid_argument naming the offending field and value.
  void check() const;
};

struct TmvnDraws {
  Eigen::MatrixXd samples;      // samples x t, one draw per row
  Eigen::VectorXd final_state;  // chain state after the last sweep: pass it as the next start
};

// "gibbs" | "liness" (MethodOptions::sampler); throws std::invalid_argument otherwise.
TmvnSamplerOptions::Kind tmvn_kind_from_string(const std::string& s);

// Runs the chain from repair(start): burnin sweeps, then samples * thin sweeps keeping every
// thin-th state. Cost O((burnin + samples * thin) t^2).
TmvnDraws sample_tmvn(const TruncatedMvn& target, const Eigen::VectorXd& start,
                      const TmvnSamplerOptions& options, Rng& rng);

}  // namespace prefpush::engine
