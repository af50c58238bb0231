#include "optimizer.hpp"

#include <stdexcept>

#include "model/preference_data.hpp"
#include "optimise/quasi_random.hpp"
#include "strategy/strategy.hpp"

namespace prefpush::engine {
namespace {
Eigen::VectorXd uniform_unit(int dim, Rng& rng) {
  Eigen::VectorXd u(dim);
  for (int i = 0; i < dim; ++i) u[i] = rng.uniform();
  return u;
}

// Initial duel k (unit box), see MethodOptions::initial_design. One shifted Halton design per seed:
// the initial set is space-filling and each duel depends only on (seed, k, the votes so far).
Duel initial_duel(const OptimizerState& state, int k, Rng& rng) {
  const int dim = state.space.dim();
  if (state.options.initial_design == "uniform")
    return Duel{uniform_unit(dim, rng), uniform_unit(dim, rng), false, false};
  Rng design_rng(derive_seed(state.seed, 0x1417D5E5ULL));
  const Eigen::MatrixXd h = shifted_halton(2 * state.options.initial_random_duels, dim, design_rng);
  if (state.options.initial_design == "knockout" && k > 0) {
    // The running winner; a tie keeps the first point, the one that was already there.
    const Comparison& c = state.comparisons.back();
    const Eigen::VectorXd& w = c.outcome == Outcome::b_better ? c.b : c.a;
    return Duel{state.space.to_unit(w), h.row(k + 1).transpose(), true, false};
  }
  return Duel{h.row(2 * k).transpose(), h.row(2 * k + 1).transpose(), false, false};
}
}  // namespace

Optimizer::Optimizer(Space space, std::string method, MethodOptions options, std::uint64_t seed)
    : Optimizer(OptimizerState{std::move(space),
                               std::move(method),
                               std::move(options),
                               seed,
                               {},
                               {},
                               0,
                               {},
                               0.0,
                               -1,
                               {},
                               {},
                               {}}) {}

Optimizer::Optimizer(OptimizerState state) : state_(std::move(state)) {
  state_.space.check();
  state_.options.check();
  strategy_ = make_strategy(state_.method);
  for (std::size_t i = 0; i < state_.comparisons.size(); ++i) {
    state_.space.check_point(state_.comparisons[i].a, "comparisons[" + std::to_string(i) + "].a");
    state_.space.check_point(state_.comparisons[i].b, "comparisons[" + std::to_string(i) + "].b");
  }
}

Optimizer::~Optimizer() = default;
Optimizer::Optimizer(Optimizer&&) noexcept = default;
Optimizer& Optimizer::operator=(Optimizer&&) noexcept = default;

// A proposal that lands on an experiment the optimiser has seen (the incumbent, an optimiser
// stopping on a training point) is that experiment: returned exactly, so the stored push is reused.
void Optimizer::snap_to_seen(Eigen::VectorXd& unit, bool& known) const {
  for (const auto& c : state_.comparisons)
    for (const Eigen::VectorXd* p : {&c.a, &c.b}) {
      const Eigen::VectorXd u = state_.space.to_unit(*p);
      if ((u - unit).cwiseAbs().maxCoeff() < 1e-6) {
        unit = u;
        known = true;
        return;
      }
    }
}

Duel Optimizer::next_duel(const std::vector<Eigen::VectorXd>& pool) {
  const Space& sp = state_.space;
  std::vector<Eigen::VectorXd> pool_unit;
  pool_unit.reserve(pool.size());
  for (std::size_t i = 0; i < pool.size(); ++i) {
    sp.check_point(pool[i], "pool[" + std::to_string(i) + "]");
    pool_unit.push_back(sp.to_unit(pool[i]));
  }
  if (!pool.empty() && pool.size() < 2)
    throw std::invalid_argument("pool: needs at least two points");
  // One random stream per proposal: the duel depends only on (seed, iteration, data, state).
  Rng rng(derive_seed(state_.seed, static_cast<std::uint64_t>(state_.duels_proposed)));
  Duel unit;
  const int initial = state_.options.initial_random_duels;
  if (static_cast<int>(state_.comparisons.size()) < initial) {
    if (pool_unit.empty()) {
      unit = initial_duel(state_, static_cast<int>(state_.comparisons.size()), rng);
    } else {
      const std::size_t i = rng.below(pool_unit.size());
      std::size_t j = rng.below(pool_unit.size() - 1);
      if (j >= i) ++j;
      unit = Duel{pool_unit[i], pool_unit[j], true, true};
    }
  } else {
    unit = strategy_->propose(state_, rng, pool_unit);
  }
  snap_to_seen(unit.a, unit.a_is_known);
  snap_to_seen(unit.b, unit.b_is_known);
  // A duel of a point with itself carries no information, and a method that proposes one would
  // propose it again forever: the second point becomes a uniform random one (pool: another).
  if ((unit.a - unit.b).cwiseAbs().maxCoeff() < kSamePointTolerance) {
    if (pool_unit.empty()) {
      unit.b = uniform_unit(sp.dim(), rng);
      unit.b_is_known = false;
    } else {
      for (const auto& p : pool_unit)
        if ((p - unit.a).cwiseAbs().maxCoeff() >= kSamePointTolerance) {
          unit.b = p;
          break;
        }
    }
  }
  ++state_.duels_proposed;
  // Known points are returned in the caller's exact values, not through a unit-box round trip.
  auto exact = [&](const Eigen::VectorXd& u, bool known) {
    if (known) {
      for (const auto& p : pool)
        if ((sp.to_unit(p) - u).cwiseAbs().maxCoeff() == 0) return p;
      for (const auto& c : state_.comparisons)
        for (const Eigen::VectorXd* p : {&c.a, &c.b})
          if ((sp.to_unit(*p) - u).cwiseAbs().maxCoeff() == 0) return *p;
    }
    return sp.from_unit(u);
  };
  return Duel{exact(unit.a, unit.a_is_known), exact(unit.b, unit.b_is_known), unit.a_is_known,
              unit.b_is_known};
}

void Optimizer::tell(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Outcome outcome) {
  state_.space.check_point(a, "a");
  state_.space.check_point(b, "b");
  state_.comparisons.push_back(Comparison{a, b, outcome});
}

void Optimizer::tell_cost(const Eigen::VectorXd& x, double cost) {
  state_.space.check_point(x, "x");
  if (!std::isfinite(cost)) throw std::invalid_argument("cost: must be a finite number");
  state_.costs.push_back(CostObservation{x, cost});
}

Eigen::VectorXd Optimizer::recommend() {
  return state_.space.from_unit(strategy_->recommend(state_));
}

Prediction Optimizer::predict(const Eigen::MatrixXd& X) {
  const Space& sp = state_.space;
  if (X.cols() != sp.dim())
    throw std::invalid_argument("predict: points have " + std::to_string(X.cols()) +
                                " columns, the space has " + std::to_string(sp.dim()));
  Eigen::MatrixXd U(X.rows(), X.cols());
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    const Eigen::VectorXd x = X.row(r).transpose();
    if (!x.allFinite())
      throw std::invalid_argument("predict: row " + std::to_string(r) + " has a NaN");
    U.row(r) = sp.to_unit(x).transpose();
  }
  return strategy_->predict(state_, U);
}

}  // namespace prefpush::engine
