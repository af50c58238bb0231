#include "cli/bench/bench_runner.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "backends/sim_backend_entry.hpp"
#include "math/normal.hpp"
#include "optimizer.hpp"
#include "pusher/params.hpp"
#include "pusher/simulate.hpp"
#include "random/rng.hpp"
#include "testfunc/test_functions.hpp"

namespace prefpush::bench {
namespace {

// A problem: its space and the oracle's cost of an experiment (with its own noise seed).
struct Problem {
  engine::Space space;
  std::function<double(const Eigen::VectorXd& x, std::uint64_t noise_seed)> cost;
  std::function<double(const Eigen::VectorXd& x)> noise_free_cost;
};

Problem make_problem(const std::string& name) {
  if (name == "pusher" || name == "pusher-refined") {
    const hw::CostWeights w =
        name == "pusher" ? hw::CostWeights::initial() : hw::CostWeights::refined();
    const hw::PusherParams params;
    const engine::Space s = backends::tau_space(params);
    auto run = [w, params](const Eigen::VectorXd& x, std::uint64_t seed, bool noise) {
      hw::PusherParams p = params;
      p.noise_enabled = noise;
      const hw::Tau tau{x[0], x[1], x[2], x[3]};
      return w.total(hw::simulate_episode(tau, p, seed).cost);
    };
    return {s, [run](const Eigen::VectorXd& x, std::uint64_t seed) { return run(x, seed, true); },
            [run](const Eigen::VectorXd& x) { return run(x, 0, false); }};
  }
  const engine::TestFunction& f = engine::test_function(name);
  auto fn = f.f;
  return {f.space, [fn](const Eigen::VectorXd& x, std::uint64_t) { return fn(x); },
          [fn](const Eigen::VectorXd& x) { return fn(x); }};
}

struct Experiment {
  Eigen::VectorXd x;
  double cost;
};

RunResult run_one(const BenchConfig& cfg, const Problem& problem, const std::string& method,
                  std::uint64_t seed, const std::function<void(const std::string&)>& progress) {
  engine::MethodOptions options = cfg.options;
  options.initial_random_duels = cfg.init;
  engine::Optimizer opt(problem.space, method, options, seed);
  std::vector<Experiment> experiments;
  // Experiment i has noise seed derive_seed(seed ^ 0x5eed, i): the same initial pushes for every
  // method.
  auto evaluate = [&](const Eigen::VectorXd& x, bool known) {
    if (known)
      for (const auto& e : experiments)
        if (e.x == x) return e.cost;  // a stored experiment is reused: no new push
    const double c = problem.cost(x, derive_seed(seed ^ 0x5eedULL, experiments.size()));
    experiments.push_back({x, c});
    if (engine::uses_costs(method)) opt.tell_cost(x, c);
    return c;
  };
  Rng oracle(derive_seed(seed, 0x0AC1EULL));
  RunResult r;
  r.seed = seed;
  double best = std::numeric_limits<double>::infinity();
  const int total = cfg.init + cfg.iters;
  for (int k = 0; k < total; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const engine::Duel d = opt.next_duel();
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double ca = evaluate(d.a, d.a_is_known), cb = evaluate(d.b, d.b_is_known);
    best = std::min({best, ca, cb});
    // The oracle prefers the lower cost; with noise S it prefers a with probability Phi((cb -
    // ca)/S).
    bool a_wins = ca < cb;
    if (cfg.oracle_noise > 0)
      a_wins = oracle.uniform() < engine::normal_cdf((cb - ca) / cfg.oracle_noise);
    else if (ca == cb)
      a_wins = oracle.uniform() < 0.5;
    opt.tell(d.a, d.b, a_wins ? engine::Outcome::a_better : engine::Outcome::b_better);
    const int iteration = k - cfg.init + 1;  // 0 = end of the initial duels
    if (iteration >= 1) r.suggest_seconds.push_back(secs);
    if (iteration >= 0) {
      r.best_cost.push_back(best);
      r.experiments.push_back(static_cast<int>(experiments.size()));
      if (progress && iteration > 0)
        progress(method + " seed " + std::to_string(seed) + ": iteration " +
                 std::to_string(iteration) + "/" + std::to_string(cfg.iters) + ", best cost " +
                 std::to_string(best));
    }
  }
  r.recommended = opt.recommend();
  r.recommended_cost = problem.noise_free_cost(r.recommended);
  return r;
}

}  // namespace

std::vector<std::string> problem_names() {
  std::vector<std::string> names = {"pusher", "pusher-refined"};
  for (const auto& n : engine::test_function_names()) names.push_back(n);
  return names;
}

void BenchConfig::check() const {
  bool known = false;
  for (const auto& p : problem_names()) known = known || p == problem;
  if (!known) {
    std::string list;
    for (const auto& p : problem_names()) list += (list.empty() ? "" : ", ") + p;
    throw std::invalid_argument("--problem: unknown problem '" + problem + "' (known: " + list +
                                ")");
  }
  if (methods.empty()) throw std::invalid_argument("--methods: give at least one method");
  for (const auto& m : methods)
    if (!engine::is_method(m)) {
      std::string list;
      for (const auto& n : engine::method_names()) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("--methods: unknown method '" + m + "' (known: " + list + ")");
    }
  if (seeds < 1 || seeds > 1000) throw std::invalid_argument("--seeds: must be in [1, 1000]");
  if (init < 1 || init > 1000) throw std::invalid_argument("--init: must be in [1, 1000]");
  if (iters < 0 || iters > 1000) throw std::invalid_argument("--iters: must be in [0, 1000]");
  if (jobs < 1 || jobs > 256) throw std::invalid_argument("--jobs: must be in [1, 256]");
  if (!(oracle_noise >= 0) || !std::isfinite(oracle_noise))
    throw std::invalid_argument("--oracle-noise: must be >= 0");
  options.check();
}

BenchResult run_bench(const BenchConfig& cfg,
                      const std::function<void(const std::string&)>& progress) {
  cfg.check();
  const Problem problem = make_problem(cfg.problem);
  BenchResult out;
  out.problem = cfg.problem;
  out.dim = problem.space.dim();
  out.config = cfg;
  const int nm = static_cast<int>(cfg.methods.size());
  std::vector<std::vector<RunResult>> runs(nm, std::vector<RunResult>(cfg.seeds));
  // Tasks are (method, seed) pairs; each is deterministic, so results do not depend on --jobs.
  std::atomic<int> next{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  auto say = [&](const std::string& s) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(s);
  };
  auto worker = [&] {
    for (int t = next++; t < nm * cfg.seeds; t = next++) {
      try {
        runs[t / cfg.seeds][t % cfg.seeds] =
            run_one(cfg, problem, cfg.methods[t / cfg.seeds],
                    static_cast<std::uint64_t>(t % cfg.seeds), say);
      } catch (...) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min(cfg.jobs, nm * cfg.seeds); ++j) threads.emplace_back(worker);
  for (auto& th : threads) th.join();
  if (failure) std::rethrow_exception(failure);
  for (int m = 0; m < nm; ++m) {
    MethodResult mr;
    mr.name = cfg.methods[m];
    mr.runs = std::move(runs[m]);
    const std::size_t T = mr.runs[0].best_cost.size();
    for (std::size_t k = 0; k < T; ++k) {
      double s = 0, s2 = 0;
      for (const auto& r : mr.runs) s += r.best_cost[k], s2 += r.best_cost[k] * r.best_cost[k];
      const double n = static_cast<double>(mr.runs.size());
      const double mean = s / n;
      const double var = n > 1 ? std::max(s2 - n * mean * mean, 0.0) / (n - 1) : 0.0;
      mr.mean_best_cost.push_back(mean);
      mr.stderr_best_cost.push_back(std::sqrt(var / n));
    }
    out.methods.push_back(std::move(mr));
  }
  return out;
}

}  // namespace prefpush::bench
