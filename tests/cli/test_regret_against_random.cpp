// Issue criterion: with fixed seeds, every method beats `random` in mean regret over 10 seeds on
// forrester and branin after 20 iterations. Run through the bench runner, i.e. exactly
//   prefpush bench --problem forrester --init 9  --seeds 10 --iters 20 --methods <all ten>
//                  --options '{"initial_design": "knockout"}'
//   prefpush bench --problem branin    --init 11 ... (the same)
// (knockout initial duels: 10 initial points on forrester as Benavoli et al., 12 on branin as the
// 3d duels of Takeno et al.). Both regrets are asserted: of the best push so far (the paper's
// cumulative minimum cost) and of the final recommendation (what the expert is left with).
#include <gtest/gtest.h>

#include <cstdio>

#include "cli/bench/bench_runner.hpp"
#include "optimizer.hpp"
#include "testfunc/test_functions.hpp"

namespace {

using prefpush::bench::BenchConfig;
using prefpush::bench::BenchResult;

struct Regret {
  double best = 0, recommended = 0;
};

Regret mean_regret(const prefpush::bench::MethodResult& m, double minimum) {
  Regret r;
  for (const auto& run : m.runs) {
    r.best += run.best_cost.back() - minimum;
    r.recommended += run.recommended_cost - minimum;
  }
  r.best /= static_cast<double>(m.runs.size());
  r.recommended /= static_cast<double>(m.runs.size());
  return r;
}

void expect_every_method_beats_random(const std::string& problem, int init) {
  BenchConfig cfg;
  cfg.problem = problem;
  cfg.methods = prefpush::engine::method_names();
  cfg.seeds = 10;
  cfg.init = init;
  cfg.iters = 20;
  cfg.jobs = 2;
  cfg.options.initial_design = "knockout";
  const BenchResult res = prefpush::bench::run_bench(cfg, {});
  const double minimum = prefpush::engine::test_function(problem).minimum;
  Regret random;
  for (const auto& m : res.methods)
    if (m.name == "random") random = mean_regret(m, minimum);
  std::printf("%s: mean regret over 10 seeds after 20 iterations (best push / recommendation)\n",
              problem.c_str());
  for (const auto& m : res.methods) {
    const Regret r = mean_regret(m, minimum);
    std::printf("  %-9s %8.4f %8.4f\n", m.name.c_str(), r.best, r.recommended);
    if (m.name == "random") continue;
    EXPECT_LT(r.best, random.best) << m.name << " on " << problem;
    EXPECT_LT(r.recommended, random.recommended) << m.name << " on " << problem;
  }
}

TEST(RegretAgainstRandom, EveryMethodBeatsRandomOnForrester) {
  expect_every_method_beats_random("forrester", 9);
}

TEST(RegretAgainstRandom, EveryMethodBeatsRandomOnBranin) {
  expect_every_method_beats_random("branin", 11);
}

}  // namespace
