#include "strategy/skew_strategy.hpp"

namespace prefpush::engine {

Eigen::VectorXd winner_stays_incumbent(const OptimizerState& state, const FittedModel& model) {
  if (state.incumbent.size() == state.space.dim() && !state.comparisons.empty()) {
    // The winner of the newest duel becomes the current best (a tie keeps the incumbent if it
    // took part, else the first point).
    const Comparison& c = state.comparisons.back();
    if (c.outcome == Outcome::a_better) return state.space.to_unit(c.a);
    if (c.outcome == Outcome::b_better) return state.space.to_unit(c.b);
    const Eigen::VectorXd inc = state.space.to_unit(state.incumbent);
    if ((state.space.to_unit(c.b) - inc).cwiseAbs().maxCoeff() < kSamePointTolerance)
      return state.space.to_unit(c.b);
    return state.space.to_unit(c.a);
  }
  return model.best_point(state.space.dim());
}

MaximiseOptions SkewStrategy::optimiser(const OptimizerState& state) const {
  return maximise_options(state, 256, 4);
}

Duel SkewStrategy::propose(OptimizerState& state, Rng& rng,
                           const std::vector<Eigen::VectorXd>& pool) {
  const FittedModel& f = model(state);
  const int t = static_cast<int>(state.comparisons.size());
  const int d = state.space.dim();
  Eigen::MatrixXd first(t, d), second(t, d);
  std::vector<Outcome> outcomes;
  for (int i = 0; i < t; ++i) {
    first.row(i) = state.space.to_unit(state.comparisons[i].a).transpose();
    second.row(i) = state.space.to_unit(state.comparisons[i].b).transpose();
    outcomes.push_back(state.comparisons[i].outcome);
  }
  const DuelSpace space(f.kernel, first, second, outcomes, f.threshold);
  const TruncatedMvn target(space.covariance_llt(), space.lower(), space.upper());
  TmvnSamplerOptions so;
  so.kind = tmvn_kind_from_string(state.options.sampler);
  // A cold chain (first proposal, or after an undo shortened the data) burns in longer.
  const bool cold = state.chain_state.size() == 0 || state.chain_state.size() > t;
  so.burnin = cold ? std::max(state.options.mcmc_burnin, 1000) : state.options.mcmc_burnin;
  so.samples = samples_needed(state);
  so.thin = state.options.mcmc_thin;
  const TmvnDraws draws =
      sample_tmvn(target, cold ? Eigen::VectorXd() : state.chain_state, so, rng);
  state.chain_state = draws.final_state;

  Context ctx{&f, &space, draws.samples, winner_stays_incumbent(state, f), &rng};
  if (!pool.empty()) {
    bool in_pool = false;
    for (const auto& p : pool) in_pool = in_pool || (p - ctx.x1).cwiseAbs().maxCoeff() == 0;
    if (!in_pool) {
      const AcquisitionFn mean = [&](const Eigen::VectorXd& x, Eigen::VectorXd*) {
        return f.posterior().mean(x);
      };
      ctx.x1 = pool[argmax_over(mean, pool)];
    }
  }
  state.incumbent = state.space.from_unit(ctx.x1);
  const AcquisitionFn acq = acquisition(state, ctx);
  if (!pool.empty()) {
    const auto others = pool_without(pool, ctx.x1);
    return Duel{ctx.x1, others[argmax_over(acq, others)], true, true};
  }
  const MaximiseResult r = maximise_on_box(acq, d, {}, optimiser(state), rng);
  return Duel{ctx.x1, off_unfavoured_faces(state, f, acq, r.x), true, false};
}

}  // namespace prefpush::engine
