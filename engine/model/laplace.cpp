#include "model/laplace.hpp"

#include <cmath>
#include <limits>

#include "model/delta_space.hpp"
#include "model/likelihood.hpp"

namespace prefpush::engine {
namespace {

struct Terms {
  Eigen::VectorXd d1, d2, d3;
  double log_lik = 0;
};

// The coordinate of vote k: its pair, or k itself when every vote has its own.
int coordinate(const std::vector<int>& pair, std::size_t k) {
  return pair.empty() ? static_cast<int>(k) : pair[k];
}

// Derivatives of the log likelihood in each coordinate: the sums over its votes.
Terms likelihood_terms(const Eigen::VectorXd& delta, const std::vector<Outcome>& outcomes,
                       const std::vector<int>& pair, double threshold) {
  const Eigen::Index p = delta.size();
  Terms t{Eigen::VectorXd::Zero(p), Eigen::VectorXd::Zero(p), Eigen::VectorXd::Zero(p), 0.0};
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const int j = coordinate(pair, k);
    const LogLikDerivs l = comparison_log_lik(outcomes[k], delta[j], threshold, kProbitScale);
    t.log_lik += l.log_p;
    t.d1[j] += l.d1;
    t.d2[j] += l.d2;
    t.d3[j] += l.d3;
  }
  return t;
}

// Newton objective psi(beta) = -log p(Delta) + beta' M beta / 2 with Delta = M beta.
double objective(const Eigen::VectorXd& beta, const Eigen::VectorXd& delta,
                 const std::vector<Outcome>& outcomes, const std::vector<int>& pair,
                 double threshold) {
  double ll = 0;
  for (std::size_t k = 0; k < outcomes.size(); ++k)
    ll +=
        comparison_log_lik(outcomes[k], delta[coordinate(pair, k)], threshold, kProbitScale).log_p;
  return -ll + 0.5 * beta.dot(delta);
}

}  // namespace

LaplaceResult laplace_delta(const Eigen::MatrixXd& M, const std::vector<Outcome>& outcomes,
                            double threshold, const Eigen::VectorXd& warm_beta,
                            const std::vector<Eigen::MatrixXd>* dM, const std::vector<int>& pair) {
  const Eigen::Index m = M.rows();
  LaplaceResult r;
  if (m == 0) {
    r.converged = true;
    r.beta = r.delta = Eigen::VectorXd();
    r.S = Eigen::MatrixXd();
    if (dM) r.gradient = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dM->size()));
    return r;
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(m);
  double psi = objective(beta, delta, outcomes, pair, threshold);
  if (warm_beta.size() > 0) {
    Eigen::VectorXd wb = Eigen::VectorXd::Zero(m);
    const Eigen::Index k = std::min(m, warm_beta.size());
    wb.head(k) = warm_beta.head(k);
    const Eigen::VectorXd wd = M * wb;
    const double wpsi = objective(wb, wd, outcomes, pair, threshold);
    if (std::isfinite(wpsi) && wpsi < psi) {
      beta = wb;
      delta = wd;
      psi = wpsi;
    }
  }

  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::VectorXd sw(m);
  for (int it = 0; it < 100; ++it) {
    r.iterations = it + 1;
    const Terms t = likelihood_terms(delta, outcomes, pair, threshold);
    const Eigen::VectorXd lambda = (-t.d2).cwiseMax(0.0);
    sw = lambda.cwiseSqrt();
    Eigen::MatrixXd B = sw.asDiagonal() * M * sw.asDiagonal();
    B.diagonal().array() += 1.0;
    if (!robust_cholesky(B, llt)) break;
    const Eigen::VectorXd c = lambda.cwiseProduct(delta) + t.d1;
    const Eigen::VectorXd Mc = M * c;
    const Eigen::VectorXd beta_newton = c - sw.cwiseProduct(llt.solve(sw.cwiseProduct(Mc)));
    const Eigen::VectorXd step = beta_newton - beta;
    // Backtracking line search on psi: the full Newton step is taken whenever it descends.
    double tstep = 1.0;
    Eigen::VectorXd beta_new, delta_new;
    double psi_new = std::numeric_limits<double>::infinity();
    for (int ls = 0; ls < 30; ++ls) {
      beta_new = beta + tstep * step;
      delta_new = M * beta_new;
      psi_new = objective(beta_new, delta_new, outcomes, pair, threshold);
      if (std::isfinite(psi_new) && psi_new <= psi + 1e-12 * (1.0 + std::abs(psi))) break;
      tstep *= 0.5;
    }
    if (!std::isfinite(psi_new)) break;  // diverged: report not converged
    const double change = (delta_new - delta).cwiseAbs().maxCoeff();
    beta = beta_new;
    delta = delta_new;
    const double dpsi = psi - psi_new;
    psi = psi_new;
    if (change < 1e-9 || (tstep == 1.0 && dpsi < 1e-14 * (1.0 + std::abs(psi)) && change < 1e-6)) {
      r.converged = true;
      break;
    }
  }

  // Quantities at the MAP.
  const Terms t = likelihood_terms(delta, outcomes, pair, threshold);
  const Eigen::VectorXd lambda = (-t.d2).cwiseMax(0.0);
  sw = lambda.cwiseSqrt();
  Eigen::MatrixXd B = sw.asDiagonal() * M * sw.asDiagonal();
  B.diagonal().array() += 1.0;
  if (!robust_cholesky(B, llt)) {
    r.converged = false;
    r.log_evidence = -std::numeric_limits<double>::infinity();
    return r;
  }
  const Eigen::MatrixXd Binv_sw = llt.solve(Eigen::MatrixXd(sw.asDiagonal()));
  r.S = sw.asDiagonal() * Binv_sw;
  r.S = 0.5 * (r.S + r.S.transpose());
  const double logdet_B = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  r.beta = beta;
  r.delta = delta;
  r.log_evidence = t.log_lik - 0.5 * beta.dot(delta) - 0.5 * logdet_B;
  if (!std::isfinite(r.log_evidence)) r.converged = false;

  if (dM) {
    const Eigen::MatrixXd MS = M * r.S;
    // diag of the posterior covariance of Delta: M - M S M.
    const Eigen::VectorXd post_var = M.diagonal() - MS.cwiseProduct(M).rowwise().sum();
    const Eigen::VectorXd e = 0.5 * t.d3.cwiseProduct(post_var);  // d log Z / d Delta_hat
    r.gradient.resize(static_cast<Eigen::Index>(dM->size()));
    for (std::size_t j = 0; j < dM->size(); ++j) {
      const Eigen::MatrixXd& C = (*dM)[j];
      const double explicit_term = 0.5 * beta.dot(C * beta) - 0.5 * r.S.cwiseProduct(C).sum();
      const Eigen::VectorXd b = C * t.d1;
      const Eigen::VectorXd s3 = b - MS * b;
      r.gradient[static_cast<Eigen::Index>(j)] = explicit_term + e.dot(s3);
    }
  }
  return r;
}

LaplaceFit fit_laplace(const PreferenceData& data, const Kernel& kernel, double threshold,
                       const Eigen::VectorXd& warm_beta, bool gradient) {
  const DifferenceSites sites = difference_sites(data);
  const Eigen::MatrixXd M = difference_prior(data, sites, kernel);
  std::vector<Eigen::MatrixXd> dM;
  if (gradient) dM = difference_prior_gradients(data, sites, kernel, M);
  LaplaceFit fit;
  fit.result =
      laplace_delta(M, sites.outcome, threshold, warm_beta, gradient ? &dM : nullptr, sites.pair);
  fit.posterior =
      LatentPosterior(kernel, data.X, sites.first, sites.second, fit.result.beta, fit.result.S);
  return fit;
}

}  // namespace prefpush::engine
