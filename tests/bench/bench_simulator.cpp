// Simulator throughput, single-threaded: noise-free episodes per second for the seed's good and
// bad tau (pusher-slider.md §7.8) and RK4 model sub-steps per second. Target: >= 10,000
// good-tau episodes per second. Run: build/<dir>/tests/bench/bench_simulator
#include <benchmark/benchmark.h>

#include "pusher/model.hpp"
#include "pusher/simulate.hpp"

namespace {

using prefpush::hw::Episode;
using prefpush::hw::PusherParams;
using prefpush::hw::Tau;

void episodes(benchmark::State& state, const Tau& tau, bool noise) {
  PusherParams p;
  p.noise_enabled = noise;
  std::uint64_t seed = 0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const Episode e = prefpush::hw::simulate_episode(tau, p, seed++);
    steps += e.steps - 1;
    benchmark::DoNotOptimize(e.cost.j3);
  }
  state.SetItemsProcessed(state.iterations());  // items = episodes
  state.counters["substeps/s"] =
      benchmark::Counter(static_cast<double>(steps * p.substeps), benchmark::Counter::kIsRate);
  state.counters["steps/episode"] =
      static_cast<double>(steps) / static_cast<double>(state.iterations()) + 1;
}

void BM_EpisodeNoiseFreeGoodTau(benchmark::State& state) {
  episodes(state, {1.0, 3.45, 0.14, 2.0}, false);
}
void BM_EpisodeNoiseFreeBadTau(benchmark::State& state) {
  episodes(state, {4.0, 1.0, 0.31, 0.1}, false);
}
void BM_EpisodeNoisyGoodTau(benchmark::State& state) {
  episodes(state, {1.0, 3.45, 0.14, 2.0}, true);
}

// One RK4 sub-step of the model (four evaluations of the state derivative).
void model_substeps(benchmark::State& state, double mu_p) {
  PusherParams p;
  p.mu_p = mu_p;
  const prefpush::hw::PusherModel model(p);
  prefpush::hw::PusherState x{4.74, -11.43, -0.876, -1.0};
  const prefpush::hw::PusherInput u{12.0, -4.0};
  const double h = p.dt_s / p.substeps;
  for (auto _ : state) {
    x = model.rk4_substep(x, u, h);
    x.d = -1.0;  // keep the contact offset (and the mode) steady
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations());  // items = sub-steps
}
void BM_ModelSubstepFrictionless(benchmark::State& state) {
  model_substeps(state, 0.0);
}
void BM_ModelSubstepFrictional(benchmark::State& state) {
  model_substeps(state, 0.3);
}

BENCHMARK(BM_EpisodeNoiseFreeGoodTau);
BENCHMARK(BM_EpisodeNoiseFreeBadTau);
BENCHMARK(BM_EpisodeNoisyGoodTau);
BENCHMARK(BM_ModelSubstepFrictionless);
BENCHMARK(BM_ModelSubstepFrictional);

}  // namespace

BENCHMARK_MAIN();
