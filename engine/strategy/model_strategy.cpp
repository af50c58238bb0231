#include "strategy/model_strategy.hpp"

#include <stdexcept>

#include "model/hyperparameters.hpp"
#include "model/likelihood.hpp"
#include "strategy/face_margin.hpp"

namespace prefpush::engine {

const FittedModel& ModelStrategy::model(OptimizerState& state) {
  const int m = static_cast<int>(state.comparisons.size());
  if (cache_ && cache_comparisons_ == m) return *cache_;
  FittedModel f;
  f.data = make_preference_data(state.comparisons, state.space);
  f.threshold = effective_threshold(f.data.outcome, state.options.tie_threshold);
  const KernelType type = kernel_type_from_string(state.options.kernel);
  const int d = state.space.dim();
  Kernel kernel = (state.lengthscales.size() == d && state.outputscale > 0)
                      ? Kernel{type, state.lengthscales, state.outputscale}
                      : default_kernel(type, d);
  const bool stale = state.options.refit_due(m, state.hyper_fitted_at);
  if (stale && f.data.comparisons() > 0) {
    // Its own random stream, keyed by the data size: the fit does not depend on which call
    // (next_duel, recommend, predict) triggered it.
    Rng rng(derive_seed(state.seed, 0x4859504552ULL + static_cast<std::uint64_t>(m)));
    // A refit starts from the current values only (they move little between votes); at the
    // first fit, and every tenth comparison up to refit_late_after, all starts are tried.
    const bool warm =
        state.lengthscales.size() == d && (m % 10 != 0 || m > state.options.refit_late_after);
    const int starts = warm ? 1 : state.options.hyper_starts;
    kernel =
        fit_preference_hyperparameters(f.data, kernel, f.threshold, starts, rng, state.latent_warm,
                                       outputscale_evidence(), state.options.fixed_outputscale)
            .kernel;
    state.lengthscales = kernel.lengthscales;
    state.outputscale = kernel.outputscale;
    state.hyper_fitted_at = m;
  }
  f.kernel = kernel;
  f.laplace = fit_laplace(f.data, kernel, f.threshold, state.latent_warm);
  if (f.laplace.result.converged) state.latent_warm = f.laplace.result.beta;
  if (outputscale_evidence() == OutputscaleEvidence::ep && f.data.comparisons() > 0)
    f.ep = fit_ep(f.data, kernel, f.threshold);
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < f.data.points(); ++i) {
    const double mu = f.posterior().mean(f.data.X.row(i).transpose());
    if (mu > best) best = mu, f.best_index = i;
  }
  cache_ = std::move(f);
  cache_comparisons_ = m;
  return *cache_;
}

Eigen::VectorXd ModelStrategy::recommend(OptimizerState& state) {
  const FittedModel& f = model(state);
  return f.best_point(state.space.dim());
}

Prediction ModelStrategy::predict(OptimizerState& state, const Eigen::MatrixXd& unit_points) {
  const FittedModel& f = model(state);
  Prediction p;
  f.posterior().predict(unit_points, p.mean, p.std);
  p.mean = -p.mean;  // utility -> cost
  return p;
}

Eigen::VectorXd ModelStrategy::off_unfavoured_faces(const OptimizerState& state,
                                                    const FittedModel& f,
                                                    const AcquisitionFn& acquisition,
                                                    const Eigen::VectorXd& x) {
  return engine::off_unfavoured_faces(f.posterior(), acquisition, x, state.space.dim(),
                                      state.options.face_margin);
}

MaximiseOptions ModelStrategy::maximise_options(const OptimizerState& state, int default_raw,
                                                int default_restarts) {
  MaximiseOptions o;
  o.raw_samples = state.options.raw_samples > 0 ? state.options.raw_samples : default_raw;
  o.restarts = state.options.restarts > 0 ? state.options.restarts : default_restarts;
  return o;
}

}  // namespace prefpush::engine
