#include "strategy/eubo_strategy.hpp"

#include "acquisition/chained_acquisitions.hpp"

namespace prefpush::engine {
namespace {

// The stored push EUBO keeps as first point under eubo_first_point "winner" or "best".
Eigen::VectorXd kept_first_point(const OptimizerState& state, const FittedModel& f,
                                 const LatentPosterior& post) {
  if (state.options.eubo_first_point == "winner" && !state.comparisons.empty()) {
    // The winner of the newest duel (BoTorch's "previous winner"); a tie keeps the side the
    // posterior ranks higher.
    const Comparison& c = state.comparisons.back();
    const Eigen::VectorXd a = state.space.to_unit(c.a), b = state.space.to_unit(c.b);
    if (c.outcome == Outcome::a_better) return a;
    if (c.outcome == Outcome::b_better) return b;
    return post.mean(a) >= post.mean(b) ? a : b;
  }
  return f.best_point(state.space.dim());  // "best": the training point of highest mean
}

}  // namespace

Duel EuboStrategy::propose(OptimizerState& state, Rng& rng,
                           const std::vector<Eigen::VectorXd>& pool) {
  const FittedModel& f = model(state);
  // By default EUBO reads the EP posterior of the fitted model (model_strategy.hpp): after a clear
  // loss the probit saturates, Laplace keeps the loser's prior variance, and E[max]
  // rewarded that variance by proposing the same far loser again and again (seen on branin). EP's
  // moment matching shrinks it. Laplace stays the fallback if EP does not converge.
  const LatentPosterior& post =
      state.options.eubo_posterior == "ep" ? f.posterior() : f.laplace.posterior;
  const int d = state.space.dim();
  if (!pool.empty()) {
    // Both points are stored pushes already: the best pair, whatever eubo_first_point says.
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
  if (state.options.eubo_first_point != "free") {
    // One side stays at a stored push, so each duel costs one new push instead of two.
    const Eigen::VectorXd x1 = kept_first_point(state, f, post);
    const AcquisitionFn eubo = eubo_against(post, x1);
    const MaximiseResult r = maximise_on_box(eubo, d, {}, maximise_options(state, 512, 6), rng);
    return Duel{x1, off_unfavoured_faces(state, f, eubo, r.x), !state.comparisons.empty(), false};
  }
  // Always start one local run from the incumbent paired with a random point.
  std::vector<Eigen::VectorXd> must;
  if (f.best_index >= 0) {
    Eigen::VectorXd z(2 * d);
    z.head(d) = f.data.X.row(f.best_index).transpose();
    for (int j = 0; j < d; ++j) z[d + j] = rng.uniform();
    must.push_back(z);
  }
  const AcquisitionFn joint = eubo_joint(post, d);
  const MaximiseResult r =
      maximise_on_box(joint, 2 * d, must, maximise_options(state, 512, 6), rng);
  const Eigen::VectorXd pair = off_unfavoured_faces(state, f, joint, r.x);
  return Duel{pair.head(d), pair.tail(d), false, false};
}

}  // namespace prefpush::engine
