// Time of one next duel (hyperparameter refit + Laplace/EP fit + acquisition optimisation) for
// the preference methods, at a given number of comparisons, single-threaded.
//   build/release/tests/bench/bench_engine --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>

#include "optimizer.hpp"
#include "random/rng.hpp"

namespace {
using namespace prefpush::engine;

// A state with `m` comparisons of random points on a smooth synthetic cost, as after m votes,
// with its hyperparameters last fitted one comparison ago (so next_duel refits them).
OptimizerState state_with(const std::string& method, int m, int dim) {
  Space s;
  for (int i = 0; i < dim; ++i) s.params.push_back({"x" + std::to_string(i), 0.0, 1.0, ""});
  Optimizer warm(s, method, MethodOptions{}, 1);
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
  st.hyper_fitted_at = m - 1;
  return st;
}

void NextDuel(benchmark::State& bm, const std::string& method, int dim) {
  const int m = static_cast<int>(bm.range(0));
  const OptimizerState st = state_with(method, m, dim);
  for (auto _ : bm) {
    Optimizer opt(st);
    benchmark::DoNotOptimize(opt.next_duel());
  }
  bm.SetLabel(method + " " + std::to_string(dim) + "-D");
}

#define PREFPUSH_NEXT_DUEL(name, method, dim) \
  void name(benchmark::State& s) {            \
    NextDuel(s, method, dim);                 \
  }                                           \
  BENCHMARK(name)->Arg(15)->Arg(30)->Arg(60)->Arg(120)->Arg(240)->Unit(benchmark::kMillisecond)

PREFPUSH_NEXT_DUEL(Eubo4D, "eubo", 4);
PREFPUSH_NEXT_DUEL(LaEi4D, "la-ei", 4);
PREFPUSH_NEXT_DUEL(EpMuc4D, "ep-muc", 4);
PREFPUSH_NEXT_DUEL(Eubo6D, "eubo", 6);
PREFPUSH_NEXT_DUEL(LaEi6D, "la-ei", 6);
PREFPUSH_NEXT_DUEL(EpMuc6D, "ep-muc", 6);

}  // namespace

BENCHMARK_MAIN();
