// RSI codec time per cycle: parse the robot's <Rob>, run the correction shaper tick, build the
// <Sen> answer. It must leave the 4 ms (#IPO_FAST) cycle almost whole.
// Run: build/release/tests/bench/bench_rsi
#include <benchmark/benchmark.h>

#include "robot/correction_shaper.hpp"
#include "robot/rsi_codec.hpp"

using namespace prefpush::hw::robot;

namespace {

std::string robot_message(std::uint64_t ipoc) {
  rsi::RobMessage m;
  m.ipoc = ipoc;
  m.actual = rsi::Frame6{445.123, -12.456, 500.25, 90, 0, 180};
  m.setpoint = rsi::Frame6{445.2, -12.4, 500.25, 90, 0, 180};
  m.delay = 0;
  return rsi::write_rob(m);
}

void BM_ParseRob(benchmark::State& state) {
  const std::string xml = robot_message(4208163712u);
  for (auto _ : state) benchmark::DoNotOptimize(rsi::parse_rob(xml));
}
BENCHMARK(BM_ParseRob);

void BM_WriteSen(benchmark::State& state) {
  rsi::SenMessage s;
  s.correction = {12.3456, -7.5, 0, 0, 0, 0};
  s.ipoc = 4208163712u;
  for (auto _ : state) benchmark::DoNotOptimize(rsi::write_sen(s));
}
BENCHMARK(BM_WriteSen);

// One whole cycle as the RSI responder runs it.
void BM_RsiCycle(benchmark::State& state) {
  const std::string xml = robot_message(4208163712u);
  ShaperLimits l;
  l.period_s = 0.004;
  l.workspace_mm = {0, 1000, -500, 500};
  CorrectionShaper shaper(l, {445, -12});
  rsi::SenMessage s;
  for (auto _ : state) {
    const rsi::RobMessage m = rsi::parse_rob(xml);
    const Vec2 o = shaper.tick({50, 10});
    s.correction.x = o.x;
    s.correction.y = o.y;
    s.ipoc = m.ipoc;
    benchmark::DoNotOptimize(rsi::write_sen(s));
  }
}
BENCHMARK(BM_RsiCycle);

}  // namespace

BENCHMARK_MAIN();
