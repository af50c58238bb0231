// "random": two independent uniform points each iteration (the baseline of every comparison).
#include "strategy/random_strategy.hpp"

namespace prefpush::engine {

Duel RandomStrategy::propose(OptimizerState& state, Rng& rng,
                             const std::vector<Eigen::VectorXd>& pool) {
  const int d = state.space.dim();
  if (!pool.empty()) {
    const std::size_t i = rng.below(pool.size());
    std::size_t j = rng.below(pool.size() - 1);
    if (j >= i) ++j;
    return Duel{pool[i], pool[j], true, true};
  }
  Eigen::VectorXd a(d), b(d);
  for (int k = 0; k < d; ++k) a[k] = rng.uniform();
  for (int k = 0; k < d; ++k) b[k] = rng.uniform();
  return Duel{a, b, false, false};
}

}  // namespace prefpush::engine
