// Time of one next duel (hyperparameter refit + Laplace/EP fit + acquisition optimisation) for
// the preference methods, at a given number of comparisons, single-threaded.
//   build/release/tests/bench/bench_engine --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>

#include "optimizer.hpp"
#include "rng.hpp"

namespace {
using namespace prefpush::engine;

// A state with `m` comparisons of random points on a smooth synthetic cost, as after m votes,
// with its hyperparameters last fitted `since` comparisons ago: since = 1 is the iteration that
// follows a vote (hyperparameters refitted when the schedule says so: every vote up to 30
// comparisons, from all hyper_starts starts when m is a multiple of 10, so m = 25 is the typical
// iteration and m = 30 the slowest of 15-30); since = 10 forces a hyperparameter refit at any m.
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

void NextDuel(benchmark::State& bm, const std::string& method, int dim, int since,
              const std::string& eubo_first_point = MethodOptions{}.eubo_first_point) {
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

#define PREFPUSH_NEXT_DUEL(name, method, dim, since)                             \
  void name(benchmark::State& s) {                                               \
    NextDuel(s, method, dim, since);                                             \
  }                                                                              \
  BENCHMARK(name)->Arg(15)->Arg(25)->Arg(30)->Arg(60)->Arg(120)->Arg(240)->Unit( \
      benchmark::kMillisecond)

PREFPUSH_NEXT_DUEL(Eubo4D, "eubo", 4, 1);
PREFPUSH_NEXT_DUEL(LaEi4D, "la-ei", 4, 1);
PREFPUSH_NEXT_DUEL(EpMuc4D, "ep-muc", 4, 1);
PREFPUSH_NEXT_DUEL(Eubo6D, "eubo", 6, 1);
PREFPUSH_NEXT_DUEL(LaEi6D, "la-ei", 6, 1);
PREFPUSH_NEXT_DUEL(EpMuc6D, "ep-muc", 6, 1);
PREFPUSH_NEXT_DUEL(Eubo4DRefit, "eubo", 4, 10);

// EUBO's other first points: keeping the best training point (a d-dimensional search, like the
// default winner form) and the free form of the bench's contract (a joint 2d-dimensional search).
#define PREFPUSH_NEXT_DUEL_EUBO(name, dim, first_point) \
  void name(benchmark::State& s) {                      \
    NextDuel(s, "eubo", dim, 1, first_point);           \
  }                                                     \
  BENCHMARK(name)->Arg(15)->Arg(25)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond)

PREFPUSH_NEXT_DUEL_EUBO(Eubo4DBest, 4, "best");
PREFPUSH_NEXT_DUEL_EUBO(Eubo6DBest, 6, "best");
PREFPUSH_NEXT_DUEL_EUBO(Eubo4DFree, 4, "free");
PREFPUSH_NEXT_DUEL_EUBO(Eubo6DFree, 6, "free");

// Skew-GP methods. Targets of issue 11 at 15-30 comparisons: duel-ucb and eiig <= 0.2 s (the
// Gaussian-approximation methods and eubo above: <= 5 ms).
#define PREFPUSH_NEXT_DUEL_SKEW(name, method) \
  void name(benchmark::State& s) {            \
    NextDuel(s, method, 4, 1);                \
  }                                           \
  BENCHMARK(name)->Arg(15)->Arg(25)->Arg(30)->Arg(120)->Unit(benchmark::kMillisecond)

PREFPUSH_NEXT_DUEL_SKEW(DuelTs4D, "duel-ts");
PREFPUSH_NEXT_DUEL_SKEW(DuelUcb4D, "duel-ucb");
PREFPUSH_NEXT_DUEL_SKEW(Eiig4D, "eiig");
PREFPUSH_NEXT_DUEL_SKEW(HbEi4D, "hb-ei");
PREFPUSH_NEXT_DUEL_SKEW(HbUcb4D, "hb-ucb");

}  // namespace

BENCHMARK_MAIN();
