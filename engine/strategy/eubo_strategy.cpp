#include "strategy/eubo_strategy.hpp"

#include <optional>
#include "acquisition/acquisitions.hpp"

#include "model/ep.hpp"

namespace prefpush::engine {
namespace {

double eubo_of_pair(const LatentPosterior& post, const Eigen::VectorXd& x1,
                    const Eigen::VectorXd& x2, Eigen::VectorXd* g1, Eigen::VectorXd* g2) {
  const bool grad = g1 != nullptr;
  const PairPosterior p = post.pair(x1, x2, grad);
  const double v = p.var1 + p.var2 - 2.0 * p.cov;
  const bool floored = v < kEuboSigmaJitter;
  const double s = std::sqrt(floored ? kEuboSigmaJitter : v);
  const EuboTerms t = expected_utility_of_best_option(p.mean1, p.mean2, s);
  if (grad) {
    const double ds = floored ? 0.0 : t.d_s / (2.0 * s);
    *g1 = t.d_mean1 * p.dmean1 + ds * (p.dvar1 - 2.0 * p.dcov_dx1);
    *g2 = t.d_mean2 * p.dmean2 + ds * (p.dvar2 - 2.0 * p.dcov_dx2);
  }
  return t.value;
}

}  // namespace

Duel EuboStrategy::propose(OptimizerState& state, Rng& rng,
                           const std::vector<Eigen::VectorXd>& pool) {
  const FittedModel& f = model(state);
  // By default EUBO reads the EP posterior (hyperparameters still from the Laplace evidence):
  // after a clear loss the probit saturates, Laplace keeps the loser's prior variance, and E[max]
  // rewarded that variance by proposing the same far loser again and again (seen on branin). EP's
  // moment matching shrinks it. Laplace stays the fallback if EP does not converge.
  std::optional<EpFit> ep;
  if (state.options.eubo_posterior == "ep") ep = fit_ep(f.data, f.kernel, f.threshold);
  const LatentPosterior& post = ep && ep->result.converged ? ep->posterior : f.laplace.posterior;
  const int d = state.space.dim();
  if (!pool.empty()) {
    double best = -std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 1;
    for (std::size_t i = 0; i < pool.size(); ++i)
      for (std::size_t j = i + 1; j < pool.size(); ++j) {
        if ((pool[i] - pool[j]).cwiseAbs().maxCoeff() <= 1e-12) continue;
        const double v = eubo_of_pair(post, pool[i], pool[j], nullptr, nullptr);
        if (v > best) best = v, bi = i, bj = j;
      }
    return Duel{pool[bi], pool[bj], true, true};
  }
  const AcquisitionFn joint = [&](const Eigen::VectorXd& z, Eigen::VectorXd* grad) {
    Eigen::VectorXd g1, g2;
    const double v =
        eubo_of_pair(post, z.head(d), z.tail(d), grad ? &g1 : nullptr, grad ? &g2 : nullptr);
    if (grad) {
      grad->resize(2 * d);
      grad->head(d) = g1;
      grad->tail(d) = g2;
    }
    return v;
  };
  // Always start one local run from the incumbent paired with a random point.
  std::vector<Eigen::VectorXd> must;
  if (f.best_index >= 0) {
    Eigen::VectorXd z(2 * d);
    z.head(d) = f.data.X.row(f.best_index).transpose();
    for (int j = 0; j < d; ++j) z[d + j] = rng.uniform();
    must.push_back(z);
  }
  const MaximiseResult r =
      maximise_on_box(joint, 2 * d, must, maximise_options(state, 512, 6), rng);
  return Duel{r.x.head(d), r.x.tail(d), false, false};
}

}  // namespace prefpush::engine
