#include "model/probit_regression.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <stdexcept>

#include "math/normal.hpp"

namespace prefpush::engine {

double probit_objective(const Eigen::MatrixXd& D, const std::vector<Outcome>& outcomes,
                        const Eigen::VectorXd& theta, bool fit_delta, double ridge,
                        Eigen::VectorXd* grad) {
  const Eigen::Index p = D.cols();
  const Eigen::VectorXd w = theta.head(p);
  const double delta = fit_delta ? theta[p] : 0.0;
  Eigen::VectorXd gw = ridge * w;
  double gd = 0;
  double f = 0.5 * ridge * w.squaredNorm();
  for (Eigen::Index k = 0; k < D.rows(); ++k) {
    const double s = D.row(k).dot(w);
    double ds = 0, ddelta = 0;  // d(-log P)/ds, d(-log P)/d delta
    switch (outcomes[static_cast<std::size_t>(k)]) {
      case Outcome::a_better: {
        const double z = -s - delta;
        f -= normal_log_cdf(z);
        const double h = inverse_mills(z);
        ds = h, ddelta = h;
        break;
      }
      case Outcome::b_better: {
        const double z = s - delta;
        f -= normal_log_cdf(z);
        const double h = inverse_mills(z);
        ds = -h, ddelta = h;
        break;
      }
      case Outcome::tie: {
        const double hi = delta - s, lo = -delta - s;
        // P = Phi(hi) - Phi(lo), computed from the side where it does not cancel.
        const double P =
            hi <= 0 ? normal_cdf(hi) - normal_cdf(lo) : normal_cdf(-lo) - normal_cdf(-hi);
        const double Pc = std::max(P, 1e-300);
        f -= std::log(Pc);
        const double ph = normal_pdf(hi), pl = normal_pdf(lo);
        ds = (ph - pl) / Pc;       // dP/ds = -ph + pl
        ddelta = -(ph + pl) / Pc;  // dP/d delta = ph + pl
        break;
      }
    }
    gw += ds * D.row(k).transpose();
    gd += ddelta;
  }
  if (grad) {
    grad->resize(theta.size());
    grad->head(p) = gw;
    if (fit_delta) (*grad)[p] = gd;
  }
  return f;
}

namespace {
struct Problem {
  const Eigen::MatrixXd* D;
  const std::vector<Outcome>* outcomes;
  bool fit_delta;
  double ridge;
};
double nlopt_objective(unsigned n, const double* x, double* g, void* data) {
  const auto* pr = static_cast<const Problem*>(data);
  const Eigen::Map<const Eigen::VectorXd> theta(x, n);
  Eigen::VectorXd grad;
  const double f =
      probit_objective(*pr->D, *pr->outcomes, theta, pr->fit_delta, pr->ridge, g ? &grad : nullptr);
  if (g) Eigen::Map<Eigen::VectorXd>(g, n) = grad;
  return f;
}
}  // namespace

ProbitFit fit_nonnegative_probit(const Eigen::MatrixXd& D, const std::vector<Outcome>& outcomes,
                                 double ridge) {
  if (D.rows() == 0) throw std::invalid_argument("probit fit: no duels");
  if (static_cast<std::size_t>(D.rows()) != outcomes.size())
    throw std::invalid_argument("probit fit: one outcome per row is needed");
  if (!D.allFinite()) throw std::invalid_argument("probit fit: a feature is not finite");
  const Eigen::Index p = D.cols();
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double rms = std::sqrt(D.col(j).squaredNorm() / static_cast<double>(D.rows()));
    scale[j] = rms > 0 ? rms : 1.0;
  }
  const Eigen::MatrixXd Ds = D * scale.cwiseInverse().asDiagonal();
  const bool ties =
      std::any_of(outcomes.begin(), outcomes.end(), [](Outcome o) { return o == Outcome::tie; });
  const unsigned n = static_cast<unsigned>(p + (ties ? 1 : 0));
  Problem pr{&Ds, &outcomes, ties, ridge};
  nlopt::opt opt(nlopt::LD_LBFGS, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_min_objective(nlopt_objective, &pr);
  opt.set_xtol_rel(1e-10);
  opt.set_ftol_rel(1e-12);
  opt.set_maxeval(2000);
  std::vector<double> x(n, 0.1);
  if (ties) x[p] = 0.5;
  double f = 0;
  ProbitFit out;
  try {
    const nlopt::result r = opt.optimize(x, f);
    out.converged = r > 0;
  } catch (const nlopt::roundoff_limited&) {
    out.converged = true;  // at the optimum to machine precision
  } catch (const std::exception&) {
    out.converged = false;
  }
  const Eigen::Map<const Eigen::VectorXd> theta(x.data(), n);
  out.weights = theta.head(p).cwiseQuotient(scale);
  out.delta = ties ? theta[p] : 0.0;
  out.log_likelihood = -(probit_objective(Ds, outcomes, theta, ties, 0.0, nullptr));
  return out;
}

}  // namespace prefpush::engine
