#include "strategy/ep_muc_strategy.hpp"

#include "acquisition/chained_acquisitions.hpp"

namespace prefpush::engine {

Duel EpMucStrategy::propose(OptimizerState& state, Rng& rng,
                            const std::vector<Eigen::VectorXd>& pool) {
  const FittedModel& f = model(state);
  const LatentPosterior& post = f.posterior();
  const AcquisitionFn mean = [&](const Eigen::VectorXd& x, Eigen::VectorXd*) {
    return post.mean(x);
  };
  std::vector<Eigen::VectorXd> training;
  for (int i = 0; i < f.data.points(); ++i) training.push_back(f.data.X.row(i).transpose());
  // x1 = argmax of the posterior mean over the box, started from the best training point: Fauvel
  // and Chalk's "identify" step. HB's re-implementation takes the best training point itself; then
  // x1 stayed on a point with many wins after a neighbour had beaten it, and on forrester the
  // method stopped refining (README, "Regret against random", has both).
  Eigen::VectorXd x1 = !pool.empty()      ? pool[argmax_over(mean, pool)]
                       : training.empty() ? f.best_point(state.space.dim())
                                          : training[argmax_over(mean, training)];
  if (pool.empty()) {
    const AcquisitionFn mean_with_gradient = [&](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
      const PointPosterior p = post.at(x, grad != nullptr);
      if (grad) *grad = p.dmean;
      return p.mean;
    };
    x1 = maximise_on_box(mean_with_gradient, state.space.dim(), {x1},
                         maximise_options(state, 512, 6), rng)
             .x;
  }
  // g = (u(x) - u(x1)) / sqrt(2): the latent of P(x beats x1) on the probit scale of the model.
  const AcquisitionFn muc = muc_against(post, x1);
  if (!pool.empty()) {
    const auto others = pool_without(pool, x1);
    return Duel{x1, others[argmax_over(muc, others)], true, true};
  }
  const MaximiseResult r =
      maximise_on_box(muc, state.space.dim(), {}, maximise_options(state, 512, 6), rng);
  // x1 is snapped to a seen point if it is one.
  return Duel{x1, off_unfavoured_faces(state, f, muc, r.x), false, false};
}

}  // namespace prefpush::engine
