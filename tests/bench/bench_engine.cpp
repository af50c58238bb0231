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

}  // namespace

BENCHMARK_MAIN();
