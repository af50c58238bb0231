#include "strategy/la_ei_strategy.hpp"

#include "acquisition/acquisitions.hpp"

namespace prefpush::engine {

Duel LaEiStrategy::propose(OptimizerState& state, Rng& rng,
                           const std::vector<Eigen::VectorXd>& pool) {
  const FittedModel& f = model(state);
  const LatentPosterior& post = f.laplace.posterior;
  Eigen::VectorXd x1 = f.data.X.row(f.best_index).transpose();
  if (!pool.empty())
    x1 = pool[argmax_over([&](const Eigen::VectorXd& x, Eigen::VectorXd*) { return post.mean(x); },
                          pool)];
  const double incumbent = post.mean(x1);
  const AcquisitionFn ei = [&](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const PointPosterior p = post.at(x, grad != nullptr);
    const double sd = std::sqrt(p.var);
    const EiTerms e = expected_improvement(p.mean, sd, incumbent);
    if (grad) *grad = e.d_mean * p.dmean + (sd > 1e-12 ? e.d_sd * 0.5 / sd : 0.0) * p.dvar;
    return e.value;
  };
  if (!pool.empty()) {
    const auto others = pool_without(pool, x1);
    return Duel{x1, others[argmax_over(ei, others)], true, true};
  }
  const MaximiseResult r =
      maximise_on_box(ei, state.space.dim(), {}, maximise_options(state, 512, 6), rng);
  return Duel{x1, r.x, true, false};
}

}  // namespace prefpush::engine
