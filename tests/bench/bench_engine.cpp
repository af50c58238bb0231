// Time of one next duel (hyperparameter refit + Laplace/EP fit + acquisition optimisation) for
// the preference methods, at a given number of comparisons, single-threaded; and of the learned
// cost's fit (issue 12) on many experts' votes.
//   build/release/tests/bench/bench_engine --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>

#include "model/learned_cost.hpp"
#include "optimizer.hpp"
#include "rng.hpp"

namespace {
using namespace prefpush::engine;

// A state with `m` comparisons of random points on a smooth synthetic cost, as after m votes,
// with its hyperparameters last fitted `since` comparisons ago: since = 1 is the iteration that
// follows a vote (hyperparameters refitted when the schedule says so: every vote up to 100
// comparisons, from all hyper_starts starts when m is a multiple of 10 up to 100, so m = 25 is the
// typical iteration, m = 30 the slowest of 15-30, and m = 60 a refit from all starts too; then
// every tenth, from the current values); since = 10 forces a hyperparameter refit at any m.
OptimizerState state_with(const std::string& method, int m, int dim, int since,
                          const MethodOptions& options) {
  Space s;
  for (int i = 0; i < dim; ++i) s.params.push_back({"x" + std::to_string(i), 0.0, 1.0, ""});
  Optimizer warm(s, method, options, 1);
  prefpush::Rng rng(11);
  auto cost = [](const Eigen::VectorXd& x) {
    return (x.array() - 0.3).square().sum() + 0.3 * std::sin(5 * x[0]);
  };
  for (int k = 0; k < m; ++k) {
    Eigen::VectorXd a(dim), b(dim);
    for (int i = 0; i < dim; ++i) a[i] = rng.uniform(), b[i] = rng.uniform();
    warm.tell(a, b, cost(a) < cost(b) ? Outcome::a_better : Outcome::b_better);
  }
  warm.recommend();  // fits hyperparameters and the warm start at m comparisons
  OptimizerState st = warm.state();
  st.hyper_fitted_at = m - since;
  return st;
}

// eubo_first_point is read by eubo only.
void NextDuel(benchmark::State& bm, const std::string& method, int dim, int since,
              const std::string& eubo_first_point) {
  const int m = static_cast<int>(bm.range(0));
  MethodOptions options;
  options.eubo_first_point = eubo_first_point;
  const OptimizerState st = state_with(method, m, dim, since, options);
  for (auto _ : bm) {
    Optimizer opt(st);
    benchmark::DoNotOptimize(opt.next_duel());
  }
  bm.SetLabel(method + " " + std::to_string(dim) + "-D" +
              (method == "eubo" ? " first point " + eubo_first_point : "") +
              (since > 1 ? " with hyperparameter refit" : ""));
}

// The numbers of comparisons a row is timed at: the Gaussian-approximation methods up to 240, the
// other EUBO forms up to 60, the skew-GP methods (seconds at large m) up to 120.
void UpTo240(benchmark::internal::Benchmark* b) {
  for (int m : {15, 25, 30, 60, 120, 240}) b->Arg(m);
}
void UpTo60(benchmark::internal::Benchmark* b) {
  for (int m : {15, 25, 30, 60}) b->Arg(m);
}
void SkewCounts(benchmark::internal::Benchmark* b) {
  for (int m : {15, 25, 30, 120}) b->Arg(m);
}

#define PREFPUSH_NEXT_DUEL(name, counts, method, dim, since, first_point) \
  void name(benchmark::State& s) {                                        \
    NextDuel(s, method, dim, since, first_point);                         \
  }                                                                       \
  BENCHMARK(name)->Apply(counts)->Unit(benchmark::kMillisecond)

const std::string kEuboDefault = MethodOptions{}.eubo_first_point;

PREFPUSH_NEXT_DUEL(Eubo4D, UpTo240, "eubo", 4, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(LaEi4D, UpTo240, "la-ei", 4, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(EpMuc4D, UpTo240, "ep-muc", 4, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(Eubo6D, UpTo240, "eubo", 6, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(LaEi6D, UpTo240, "la-ei", 6, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(EpMuc6D, UpTo240, "ep-muc", 6, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(Eubo4DRefit, UpTo240, "eubo", 4, 10, kEuboDefault);

// EUBO's other first points: keeping the best training point (a d-dimensional search, like the
// default winner form) and the free form of the bench's contract (a joint 2d-dimensional search).
PREFPUSH_NEXT_DUEL(Eubo4DBest, UpTo60, "eubo", 4, 1, "best");
PREFPUSH_NEXT_DUEL(Eubo6DBest, UpTo60, "eubo", 6, 1, "best");
PREFPUSH_NEXT_DUEL(Eubo4DFree, UpTo60, "eubo", 4, 1, "free");
PREFPUSH_NEXT_DUEL(Eubo6DFree, UpTo60, "eubo", 6, 1, "free");

// Skew-GP methods. Targets of issue 11 at 15-30 comparisons: duel-ucb and eiig <= 0.2 s (the
// Gaussian-approximation methods and eubo above: <= 5 ms).
PREFPUSH_NEXT_DUEL(DuelTs4D, SkewCounts, "duel-ts", 4, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(DuelUcb4D, SkewCounts, "duel-ucb", 4, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(Eiig4D, SkewCounts, "eiig", 4, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(HbEi4D, SkewCounts, "hb-ei", 4, 1, kEuboDefault);
PREFPUSH_NEXT_DUEL(HbUcb4D, SkewCounts, "hb-ucb", 4, 1, kEuboDefault);

// The learned cost (model/learned_cost.hpp: the hyperparameter fit, then the frozen EP posterior)
// of `votes` votes on `duels` duels of a campaign in 4-D, as when that many experts' votes on its
// recorded pushes are learned from; duels == votes is every vote on a duel of its own, which is
// also what any number of votes cost before votes on one pair shared a coordinate.
void LearnedCostFit(benchmark::State& bm) {
  const int votes = static_cast<int>(bm.range(0)), duels = static_cast<int>(bm.range(1));
  Space s;
  for (int i = 0; i < 4; ++i) s.params.push_back({"x" + std::to_string(i), 0.0, 1.0, ""});
  prefpush::Rng rng(5);
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs;
  for (int j = 0; j < duels; ++j)
    pairs.emplace_back(Eigen::VectorXd::NullaryExpr(4, [&] { return rng.uniform(); }),
                       Eigen::VectorXd::NullaryExpr(4, [&] { return rng.uniform(); }));
  std::vector<Comparison> comps;
  for (int k = 0; k < votes; ++k) {
    const auto& [a, b] = pairs[static_cast<std::size_t>(k % duels)];
    // A noisy expert: the closer the two costs, the likelier a vote against the sign.
    const double diff = (b.array() - 0.3).square().sum() - (a.array() - 0.3).square().sum();
    comps.push_back({a, b, diff + 0.1 * rng.normal() > 0 ? Outcome::a_better : Outcome::b_better});
  }
  for (auto _ : bm) benchmark::DoNotOptimize(fit_learned_cost(s, comps));
  bm.SetLabel(std::to_string(votes) + " votes on " + std::to_string(duels) + " duels");
}
BENCHMARK(LearnedCostFit)
    ->Args({60, 60})
    ->Args({240, 24})
    ->Args({240, 240})
    ->Args({1000, 50})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
