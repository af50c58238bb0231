#include "strategy/bo_ei_strategy.hpp"

#include <stdexcept>

#include "acquisition/acquisitions.hpp"
#include "model/gp_regression.hpp"
#include "model/hyperparameters.hpp"
#include "model/lengthscale_prior.hpp"
#include "optimise/maximise.hpp"

namespace prefpush::engine {
namespace {

GpRegression cost_model(OptimizerState& state) {
  const int n = static_cast<int>(state.costs.size()), d = state.space.dim();
  if (n == 0) throw std::logic_error("bo-ei: needs costs (tell_cost) before it can propose");
  Eigen::MatrixXd X(n, d);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    X.row(i) = state.space.to_unit(state.costs[i].x).transpose();
    y[i] = state.costs[i].cost;
  }
  const KernelType type = kernel_type_from_string(state.options.kernel);
  Kernel k = state.lengthscales.size() == d
                 ? Kernel{type, state.lengthscales, state.outputscale}
                 : Kernel{type, Eigen::VectorXd::Constant(d, LengthscalePrior(d).mode()), 1.0};
  const bool stale = state.options.refit_due(n, state.hyper_fitted_at);
  GpRegression gp(X, y, k, 1e-2, stale);
  if (stale) {
    state.lengthscales = gp.kernel().lengthscales;
    state.outputscale = gp.kernel().outputscale;
    state.hyper_fitted_at = n;
  }
  return gp;
}

int best_cost_index(const OptimizerState& state) {
  int best = 0;
  for (std::size_t i = 1; i < state.costs.size(); ++i)
    if (state.costs[i].cost < state.costs[best].cost) best = static_cast<int>(i);
  return best;
}

}  // namespace

Duel BoEiStrategy::propose(OptimizerState& state, Rng& rng,
                           const std::vector<Eigen::VectorXd>& pool) {
  const GpRegression gp = cost_model(state);
  const int bi = best_cost_index(state);
  const Eigen::VectorXd x1 = state.space.to_unit(state.costs[bi].x);
  const double best = state.costs[bi].cost;
  // EI for minimisation = EI of -cost against -best.
  const AcquisitionFn ei = [&](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    double m, v;
    Eigen::VectorXd dm, dv;
    gp.predict(x, m, v, grad ? &dm : nullptr, grad ? &dv : nullptr);
    const double sd = std::sqrt(v);
    const EiTerms e = expected_improvement(-m, sd, -best);
    if (grad) *grad = -e.d_mean * dm + (sd > 1e-12 ? e.d_sd * 0.5 / sd : 0.0) * dv;
    return e.value;
  };
  if (!pool.empty()) {
    const auto others = pool_without(pool, x1);
    return Duel{x1, others[argmax_over(ei, others)], true, true};
  }
  MaximiseOptions o;
  o.raw_samples = state.options.raw_samples > 0 ? state.options.raw_samples : 512;
  o.restarts = state.options.restarts > 0 ? state.options.restarts : 6;
  const MaximiseResult r = maximise_on_box(ei, state.space.dim(), {x1}, o, rng);
  return Duel{x1, r.x, true, false};
}

Eigen::VectorXd BoEiStrategy::recommend(OptimizerState& state) {
  if (state.costs.empty()) return Eigen::VectorXd::Constant(state.space.dim(), 0.5);
  return state.space.to_unit(state.costs[best_cost_index(state)].x);
}

Prediction BoEiStrategy::predict(OptimizerState& state, const Eigen::MatrixXd& unit_points) {
  Prediction p{Eigen::VectorXd(unit_points.rows()), Eigen::VectorXd(unit_points.rows())};
  if (state.costs.empty()) {
    p.mean.setZero();
    p.std.setOnes();
    return p;
  }
  const GpRegression gp = cost_model(state);
  for (Eigen::Index r = 0; r < unit_points.rows(); ++r) {
    double m, v;
    gp.predict(unit_points.row(r).transpose(), m, v, nullptr, nullptr);
    p.mean[r] = m;
    p.std[r] = std::sqrt(v);
  }
  return p;
}

}  // namespace prefpush::engine
