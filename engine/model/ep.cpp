#include "model/ep.hpp"

#include <cmath>

#include "model/delta_space.hpp"
#include "model/likelihood.hpp"

namespace prefpush::engine {
namespace {

// Posterior covariance of Delta from the sites: M - M T^1/2 B^-1 T^1/2 M, B = I + T^1/2 M T^1/2;
// also log|B| / 2, a term of the evidence.
bool posterior_from_sites(const Eigen::MatrixXd& M, const Eigen::VectorXd& tau,
                          Eigen::MatrixXd& Sigma, Eigen::MatrixXd& S, double& half_logdet_B) {
  const Eigen::VectorXd sw = tau.cwiseMax(0.0).cwiseSqrt();
  Eigen::MatrixXd B = sw.asDiagonal() * M * sw.asDiagonal();
  B.diagonal().array() += 1.0;
  Eigen::LLT<Eigen::MatrixXd> llt;
  if (!robust_cholesky(B, llt)) return false;
  half_logdet_B = llt.matrixLLT().diagonal().array().log().sum();
  S = sw.asDiagonal() * llt.solve(Eigen::MatrixXd(sw.asDiagonal()));
  S = 0.5 * (S + S.transpose());
  Sigma = M - M * S * M;
  Sigma = 0.5 * (Sigma + Sigma.transpose());
  return true;
}

// The sites' precisions (or precision-times-means) summed per coordinate.
Eigen::VectorXd per_coordinate(const Eigen::VectorXd& site, const std::vector<int>& pair,
                               Eigen::Index p) {
  if (pair.empty()) return site;
  Eigen::VectorXd out = Eigen::VectorXd::Zero(p);
  for (std::size_t k = 0; k < pair.size(); ++k) out[pair[k]] += site[static_cast<Eigen::Index>(k)];
  return out;
}

}  // namespace

EpResult ep_delta(const Eigen::MatrixXd& M, const std::vector<Outcome>& outcomes, double threshold,
                  const EpOptions& options, const std::vector<int>& pair) {
  const Eigen::Index p = M.rows();
  const Eigen::Index m = static_cast<Eigen::Index>(outcomes.size());  // votes (sites)
  auto coordinate = [&](Eigen::Index k) -> Eigen::Index { return pair.empty() ? k : pair[k]; };
  EpResult r;
  r.site_tau = Eigen::VectorXd::Zero(m);
  r.site_nu = Eigen::VectorXd::Zero(m);
  Eigen::MatrixXd Sigma = M;
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(p);
  double previous_change = std::numeric_limits<double>::infinity();
  // S and Sigma of the current sites, refreshed after every sweep; the last refresh is the result.
  Eigen::MatrixXd S;
  bool refreshed = false, factored = false;
  double half_logdet_B = 0;
  for (int sweep = 0; sweep < options.max_sweeps && m > 0; ++sweep) {
    r.sweeps = sweep + 1;
    double change = 0;
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index j = coordinate(k);
      const double tau_c = 1.0 / Sigma(j, j) - r.site_tau[k];
      const double nu_c = mu[j] / Sigma(j, j) - r.site_nu[k];
      if (!(tau_c > 0)) continue;  // improper cavity: leave this site for the next sweep
      const double v_c = 1.0 / tau_c, m_c = nu_c / tau_c;
      const LogLikDerivs z = comparison_log_lik(outcomes[k], m_c, threshold, std::sqrt(2.0 + v_c));
      const double mean_hat = m_c + v_c * z.d1;
      const double var_hat = v_c + v_c * v_c * z.d2;
      if (!(var_hat > 0)) continue;
      // Log-concave sites give tau >= 0; clamp rounding below zero.
      const double tau_new = std::max(1.0 / var_hat - tau_c, 0.0);
      const double nu_new = mean_hat / var_hat - nu_c;
      const double tau_k = r.damping * tau_new + (1 - r.damping) * r.site_tau[k];
      const double nu_k = r.damping * nu_new + (1 - r.damping) * r.site_nu[k];
      const double dtau = tau_k - r.site_tau[k];
      change = std::max({change, std::abs(dtau) / (1 + std::abs(tau_k)),
                         std::abs(nu_k - r.site_nu[k]) / (1 + std::abs(nu_k))});
      // Rank-one update of Sigma; mu = Sigma nu follows in O(p): with s the old column j,
      // s' nu = mu[j], so mu' = mu - c s mu[j] + dnu Sigma'.col(j).
      const Eigen::VectorXd s = Sigma.col(j);
      const double c = dtau / (1.0 + dtau * s[j]);
      Sigma.noalias() -= c * s * s.transpose();
      mu -= (c * mu[j]) * s;
      mu += (nu_k - r.site_nu[k]) * Sigma.col(j);
      r.site_tau[k] = tau_k;
      r.site_nu[k] = nu_k;
    }
    refreshed = true;
    factored =
        posterior_from_sites(M, per_coordinate(r.site_tau, pair, p), Sigma, S, half_logdet_B);
    if (!factored) break;
    mu = Sigma * per_coordinate(r.site_nu, pair, p);
    if (change < options.tolerance) {
      r.converged = true;
      break;
    }
    // Oscillation guard: damp when a sweep fails to shrink the largest change.
    if (change > 0.9 * previous_change) r.damping = std::max(0.25, 0.7 * r.damping);
    previous_change = change;
  }
  if (m == 0) r.converged = true;
  const Eigen::VectorXd nu_sum = per_coordinate(r.site_nu, pair, p);
  if (!refreshed)
    factored =
        posterior_from_sites(M, per_coordinate(r.site_tau, pair, p), Sigma, S, half_logdet_B);
  if (!factored) {
    r.converged = false;
    S = Eigen::MatrixXd::Zero(p, p);
  }
  r.S = S;
  if (factored && m > 0) {
    mu = Sigma * nu_sum;
    // GPML (3.65) in the stable form of its infEP: cavities from the final posterior. It holds
    // site by site with several sites on a coordinate too: each site's normaliser, then the
    // integral of the prior against the product of all sites (the log|B| and nu' Sigma nu terms).
    const Eigen::VectorXd& tt = r.site_tau;
    const Eigen::VectorXd& tn = r.site_nu;
    Eigen::VectorXd tau_n(m), nu_n(m);
    double lz = 0;
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index j = coordinate(k);
      tau_n[k] = 1.0 / Sigma(j, j) - tt[k];
      nu_n[k] = mu[j] / Sigma(j, j) - tn[k];
      lz += comparison_log_lik(outcomes[k], nu_n[k] / tau_n[k], threshold,
                               std::sqrt(2.0 + 1.0 / tau_n[k]))
                .log_p;
    }
    const Eigen::VectorXd tsum = tt + tau_n;
    double e = lz - half_logdet_B;
    e += 0.5 * nu_sum.dot(Sigma * nu_sum);
    e +=
        0.5 * nu_n.dot(((tt.cwiseQuotient(tau_n)).cwiseProduct(nu_n) - 2 * tn).cwiseQuotient(tsum));
    e -= 0.5 * tn.cwiseProduct(tn).cwiseQuotient(tsum).sum();
    e += 0.5 * (tt.cwiseQuotient(tau_n).array() + 1.0).log().sum();
    r.log_evidence = e;
  }
  // mean of Delta = Sigma nu = M (nu - S M nu), so beta = nu - S M nu.
  r.beta = nu_sum - S * (M * nu_sum);
  return r;
}

EpFit fit_ep(const PreferenceData& data, const Kernel& kernel, double threshold,
             const EpOptions& options) {
  const DifferenceSites sites = difference_sites(data);
  const Eigen::MatrixXd M = difference_prior(data, sites, kernel);
  EpFit fit;
  fit.result = ep_delta(M, sites.outcome, threshold, options, sites.pair);
  fit.posterior =
      LatentPosterior(kernel, data.X, sites.first, sites.second, fit.result.beta, fit.result.S);
  return fit;
}

}  // namespace prefpush::engine
