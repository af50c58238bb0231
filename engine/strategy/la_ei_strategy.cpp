#include "strategy/la_ei_strategy.hpp"

#include "acquisition/chained_acquisitions.hpp"

namespace prefpush::engine {

Duel LaEiStrategy::propose(OptimizerState& state, Rng& rng,
                           const std::vector<Eigen::VectorXd>& pool) {
  const FittedModel& f = model(state);
  const LatentPosterior& post = f.laplace.posterior;
  Eigen::VectorXd x1 = f.best_point(state.space.dim());
  if (!pool.empty())
    x1 = pool[argmax_over([&](const Eigen::VectorXd& x, Eigen::VectorXd*) { return post.mean(x); },
                          pool)];
  // EI of the improvement u(x) - u(x1) under the joint posterior of both latents, not of u(x)
  // against the incumbent's mean alone (Brochu's form): the incumbent's latent is uncertain too,
  // and the marginal form rates x = x1 at 0.4 sd(u(x1)), so it proposes near-copies of the
  // incumbent whose duels carry no information (seen on forrester: 8 duels within 0.001 of x1).
  const AcquisitionFn ei = ei_against(post, x1);
  if (!pool.empty()) {
    const auto others = pool_without(pool, x1);
    return Duel{x1, others[argmax_over(ei, others)], true, true};
  }
  const MaximiseResult r =
      maximise_on_box(ei, state.space.dim(), {}, maximise_options(state, 512, 6), rng);
  return Duel{x1, off_unfavoured_faces(state, f, ei, r.x), true, false};
}

}  // namespace prefpush::engine
