#include "cli/bench/bench_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "analysis/simulated_expert.hpp"
#include "backends/sim_backend_entry.hpp"
#include "cli/input_files.hpp"
#include "math/normal.hpp"
#include "optimise/quasi_random.hpp"
#include "optimizer.hpp"
#include "pusher/params.hpp"
#include "pusher/simulate.hpp"
#include "rng.hpp"
#include "serialise/learned_cost_json.hpp"
#include "strict_json.hpp"
#include "testfunc/test_functions.hpp"

namespace prefpush::bench {
namespace {

// A problem: its space and the oracle's cost of an experiment (with its own noise seed).
struct Problem {
  engine::Space space;
  double minimum;  // NaN when unknown
  std::function<double(const Eigen::VectorXd& x, std::uint64_t noise_seed)> cost;
  std::function<double(const Eigen::VectorXd& x)> noise_free_cost;
  // What an expert sees of a push (terms, final heading), for the lexicographic oracle (pusher
  // problems only; the same noise seed gives the same push as `cost`).
  std::function<analysis::SeenPush(const Eigen::VectorXd& x, std::uint64_t noise_seed)> seen;
};

// A cost saved by `prefpush learn-cost`: its own space, no known minimum, noise-free.
Problem learned_problem(const std::string& name) {
  const std::string path = learned_cost_file(name);
  nlohmann::json j;
  try {
    j = parse_json_refusing_duplicate_keys(cli::read_input_file(path, "--problem"));
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument("--problem: '" + path + "' is not JSON");
  } catch (const RefusedJson& e) {
    throw std::invalid_argument("--problem: '" + path + "': " + e.what());
  }
  auto c = std::make_shared<const engine::LearnedCost>(engine::learned_cost_from_json(j));
  auto f = [c](const Eigen::VectorXd& x) { return c->cost(x); };
  return {c->space(), std::numeric_limits<double>::quiet_NaN(),
          [f](const Eigen::VectorXd& x, std::uint64_t) { return f(x); }, f, nullptr};
}

Problem make_problem(const std::string& name) {
  if (!learned_cost_file(name).empty()) return learned_problem(name);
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
    auto seen_push = [params](const Eigen::VectorXd& x, std::uint64_t seed) {
      const hw::Tau tau{x[0], x[1], x[2], x[3]};
      return analysis::seen(hw::simulate_episode(tau, params, seed));
    };
    return {s, std::numeric_limits<double>::quiet_NaN(),
            [run](const Eigen::VectorXd& x, std::uint64_t seed) { return run(x, seed, true); },
            [run](const Eigen::VectorXd& x) { return run(x, 0, false); }, seen_push};
  }
  const engine::TestFunction& f = engine::test_function(name);
  auto fn = f.f;
  return {f.space, f.minimum, [fn](const Eigen::VectorXd& x, std::uint64_t) { return fn(x); },
          [fn](const Eigen::VectorXd& x) { return fn(x); }, nullptr};
}

struct Experiment {
  Eigen::VectorXd x;
  double cost;
  analysis::SeenPush seen;  // for the lexicographic oracle
};

// Thrown out of a run when the bench is stopped: the run is dropped, not kept half done.
struct RunStopped {};

RunResult run_one(const BenchConfig& cfg, const Problem& problem, const std::string& method,
                  std::uint64_t seed, const std::function<void(const std::string&)>& progress,
                  const std::atomic<bool>* stop) {
  engine::MethodOptions options = cfg.options;
  options.initial_random_duels = cfg.init;
  engine::Optimizer opt(problem.space, method, options, seed);
  std::vector<Experiment> experiments;
  RunResult r;
  r.seed = seed;
  // Experiment i has noise seed derive_seed(seed ^ 0x5eed, i): the same initial pushes for every
  // method.
  const bool lexicographic = cfg.oracle == "lexicographic";
  analysis::LexicographicExpert expert;
  expert.flip = cfg.oracle_flip;
  bool method_turn = false;  // the method, not the initial design, proposed the duel
  auto evaluate = [&](const Eigen::VectorXd& x, bool known) -> const Experiment& {
    if (known)
      for (const auto& e : experiments)
        if (e.x == x) return e;  // a stored experiment is reused: no new push
    const std::uint64_t noise_seed = derive_seed(seed ^ 0x5eedULL, experiments.size());
    const double c = problem.cost(x, noise_seed);
    // The same push (same noise seed) gives the terms the lexicographic expert looks at.
    const analysis::SeenPush t = lexicographic ? problem.seen(x, noise_seed) : analysis::SeenPush{};
    experiments.push_back({x, c, t});
    if (method_turn) {
      ++r.method_pushes;
      if (on_a_face(problem.space, x)) ++r.pushes_on_a_face;
    }
    r.best_cost_by_experiment.push_back(
        r.best_cost_by_experiment.empty() ? c : std::min(r.best_cost_by_experiment.back(), c));
    if (engine::uses_costs(method)) opt.tell_cost(x, c);
    return experiments.back();
  };
  Rng oracle(derive_seed(seed, 0x0AC1EULL));
  double best = std::numeric_limits<double>::infinity();
  const int total = cfg.init + cfg.iters;
  for (int k = 0; k < total; ++k) {
    if (stop && *stop) throw RunStopped{};
    const auto t0 = std::chrono::steady_clock::now();
    const engine::Duel d = opt.next_duel();
    method_turn = k >= cfg.init;
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t pushes_before = experiments.size();
    const Experiment ea = evaluate(d.a, d.a_is_known);
    const bool new_a = experiments.size() > pushes_before;
    const Experiment eb = evaluate(d.b, d.b_is_known);
    const bool new_b = experiments.size() > pushes_before + (new_a ? 1 : 0);
    const double ca = ea.cost, cb = eb.cost;
    best = std::min({best, ca, cb});
    // The oracle prefers the lower cost; with noise S it prefers a with probability Phi((cb -
    // ca)/S).
    bool a_wins = ca < cb;
    if (cfg.oracle_noise > 0)
      a_wins = oracle.uniform() < engine::normal_cdf((cb - ca) / cfg.oracle_noise);
    else if (ca == cb)
      a_wins = oracle.uniform() < 0.5;
    const engine::Outcome vote =
        lexicographic ? expert.prefer(ea.seen, eb.seen, oracle)
                      : (a_wins ? engine::Outcome::a_better : engine::Outcome::b_better);
    opt.tell(d.a, d.b, vote);
    r.duels.push_back({d.a, d.b, ca, cb, new_a, new_b, vote, method_turn});
    const int iteration = k - cfg.init + 1;  // 0 = end of the initial duels
    const std::string run = method + " seed " + std::to_string(seed) + ": ";
    if (iteration >= 1) r.suggest_seconds.push_back(secs);
    if (progress && iteration < 1)  // the initial duels fit no model but take votes
      progress(run + "initial duel " + std::to_string(k + 1) + "/" + std::to_string(cfg.init));
    if (iteration >= 0) {
      r.best_cost.push_back(best);
      r.experiments.push_back(static_cast<int>(experiments.size()));
      if (progress && iteration > 0)
        progress(run + "iteration " + std::to_string(iteration) + "/" + std::to_string(cfg.iters) +
                 ", best cost " + std::to_string(best));
    }
  }
  if (stop && *stop) throw RunStopped{};  // the final fit may take long (below)
  // The final fit on every vote (33 s after 500 iterations of eubo) said nothing before.
  if (progress) progress(method + " seed " + std::to_string(seed) + ": fitting the recommendation");
  r.recommended = opt.recommend();
  r.recommended_cost = problem.noise_free_cost(r.recommended);
  const auto lowest =
      std::min_element(experiments.begin(), experiments.end(),
                       [](const auto& a, const auto& b) { return a.cost < b.cost; });
  r.best_push = lowest->x;
  r.best_push_cost = problem.noise_free_cost(r.best_push);
  r.lengthscales = opt.state().lengthscales;
  r.outputscale = opt.state().outputscale;
  return r;
}

// The noise-free cost's range over the box, for an oracle noise given relative to it.
double cost_range(const Problem& problem) {
  Rng rng(0x4a4e4745ULL);
  const Eigen::MatrixXd u = engine::shifted_halton(4096, problem.space.dim(), rng);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index i = 0; i < u.rows(); ++i) {
    const double c = problem.noise_free_cost(problem.space.from_unit(u.row(i).transpose()));
    lo = std::min(lo, c);
    hi = std::max(hi, c);
  }
  return hi - (std::isfinite(problem.minimum) ? std::min(problem.minimum, lo) : lo);
}

}  // namespace

std::string learned_cost_file(const std::string& problem) {
  constexpr std::string_view prefix = "learned:";
  return problem.starts_with(prefix) ? problem.substr(prefix.size()) : std::string();
}

bool on_a_face(const engine::Space& space, const Eigen::VectorXd& x) {
  const Eigen::VectorXd u = space.to_unit(x);
  for (Eigen::Index i = 0; i < u.size(); ++i)
    if (engine::on_a_face(u[i])) return true;
  return false;
}

MeanAndError mean_and_error(const std::vector<double>& values) {
  MeanAndError out;
  if (values.empty()) return out;
  double s = 0, s2 = 0;
  for (double v : values) s += v, s2 += v * v;
  const double n = static_cast<double>(values.size());
  out.mean = s / n;
  const double var = n > 1 ? std::max(s2 - n * out.mean * out.mean, 0.0) / (n - 1) : 0.0;
  out.stderr_of_mean = std::sqrt(var / n);
  return out;
}

std::vector<std::string> problem_names() {
  std::vector<std::string> names = {"pusher", "pusher-refined"};
  for (const auto& n : engine::test_function_names()) names.push_back(n);
  return names;
}

void BenchConfig::check() const {
  check_settings();
  if (!learned_cost_file(problem).empty())
    make_problem(problem);  // a file that cannot be read is bad input
}

void BenchConfig::check_settings() const {
  bool known = !learned_cost_file(problem).empty();
  for (const auto& p : problem_names()) known = known || p == problem;
  if (!known) {
    std::string list;
    for (const auto& p : problem_names()) list += (list.empty() ? "" : ", ") + p;
    throw std::invalid_argument("--problem: unknown problem '" + problem + "' (known: " + list +
                                ", learned:FILE)");
  }
  if (oracle != "cost" && oracle != "lexicographic")
    throw std::invalid_argument("--oracle: cost or lexicographic, got '" + oracle + "'");
  if (oracle == "lexicographic" && problem != "pusher" && problem != "pusher-refined")
    throw std::invalid_argument("--oracle lexicographic: needs the cost terms of a pusher problem");
  if (!(oracle_flip >= 0 && oracle_flip <= 1))
    throw std::invalid_argument("--oracle-flip: must be in [0, 1]");
  if (methods.empty()) throw std::invalid_argument("--methods: give at least one method");
  for (const auto& m : methods)
    if (!engine::is_method(m)) {
      std::string list;
      for (const auto& n : engine::method_names()) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("--methods: unknown method '" + m + "' (known: " + list + ")");
    }
  for (std::size_t i = 0; i < methods.size(); ++i)  // a second run of a method is the same run
    if (std::find(methods.begin(), methods.begin() + i, methods[i]) != methods.begin() + i)
      throw std::invalid_argument("--methods: '" + methods[i] + "' is given twice");
  if (seeds < 1 || seeds > 1000) throw std::invalid_argument("--seeds: must be in [1, 1000]");
  // 400 initial points fit in seconds; 2,000 took minutes in one silent fit (a CLI review).
  if (init < 1 || init > 200) throw std::invalid_argument("--init: must be in [1, 200]");
  if (iters < 0 || iters > 1000) throw std::invalid_argument("--iters: must be in [0, 1000]");
  if (jobs < 1 || jobs > 256) throw std::invalid_argument("--jobs: must be in [1, 256]");
  if (!(oracle_noise >= 0) || !std::isfinite(oracle_noise))
    throw std::invalid_argument("--oracle-noise: must be >= 0");
  if (oracle_noise_of_range && oracle_noise > 10)
    throw std::invalid_argument("--oracle-noise: a share of the range is at most 1000%");
  options.check();
}

BenchResult run_bench(const BenchConfig& config,
                      const std::function<void(const std::string&)>& progress,
                      const std::atomic<bool>* stop) {
  config.check_settings();  // and make_problem reads a learned cost's file, once
  const Problem problem = make_problem(config.problem);
  BenchResult out;
  out.problem = config.problem;
  out.dim = problem.space.dim();
  out.minimum = problem.minimum;
  BenchConfig cfg = config;
  if (cfg.oracle_noise_of_range) {
    out.cost_range = cost_range(problem);
    cfg.oracle_noise *= out.cost_range;
    cfg.oracle_noise_of_range = false;
  }
  out.config = cfg;
  const int nm = static_cast<int>(cfg.methods.size());
  std::vector<std::vector<RunResult>> runs(nm, std::vector<RunResult>(cfg.seeds));
  std::vector<std::vector<char>> finished(nm, std::vector<char>(cfg.seeds, 0));
  // Tasks are (method, seed) pairs; each is deterministic, so results do not depend on --jobs.
  // Seed by seed, every method's run of a seed before the next seed: a bench stopped early
  // keeps whole seeds, the same ones for every method.
  std::atomic<int> next{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  auto say = [&](const std::string& s) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(s);
  };
  auto worker = [&] {
    for (int t = next++; t < nm * cfg.seeds && !(stop && *stop); t = next++) {
      const int m = t % nm, seed = t / nm;
      try {
        runs[m][seed] =
            run_one(cfg, problem, cfg.methods[m], static_cast<std::uint64_t>(seed), say, stop);
        finished[m][seed] = 1;
      } catch (const RunStopped&) {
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
  for (int seed = 0; seed < cfg.seeds; ++seed) {
    bool whole = true;
    for (int m = 0; m < nm; ++m) whole = whole && finished[m][seed];
    if (whole) out.seeds.push_back(seed);
  }
  out.interrupted = static_cast<int>(out.seeds.size()) < cfg.seeds;
  if (out.seeds.empty()) throw BenchStopped("stopped before any seed was finished by every method");
  for (int m = 0; m < nm; ++m) {
    MethodResult mr;
    mr.name = cfg.methods[m];
    for (const int seed : out.seeds) mr.runs.push_back(std::move(runs[m][seed]));
    const std::size_t T = mr.runs[0].best_cost.size();
    for (std::size_t k = 0; k < T; ++k) {
      std::vector<double> at;
      for (const auto& r : mr.runs) at.push_back(r.best_cost[k]);
      const MeanAndError e = mean_and_error(at);
      mr.mean_best_cost.push_back(e.mean);
      mr.stderr_best_cost.push_back(e.stderr_of_mean);
    }
    std::size_t pushes = std::numeric_limits<std::size_t>::max();
    for (const auto& r : mr.runs) pushes = std::min(pushes, r.best_cost_by_experiment.size());
    for (std::size_t n = 0; n < pushes; ++n) {
      std::vector<double> at;
      for (const auto& r : mr.runs) at.push_back(r.best_cost_by_experiment[n]);
      const MeanAndError e = mean_and_error(at);
      mr.mean_best_cost_by_experiment.push_back(e.mean);
      mr.stderr_best_cost_by_experiment.push_back(e.stderr_of_mean);
    }
    std::vector<double> rec, best_push, count;
    for (const auto& r : mr.runs) {
      rec.push_back(r.recommended_cost);
      best_push.push_back(r.best_push_cost);
      count.push_back(static_cast<double>(r.best_cost_by_experiment.size()));
    }
    mr.recommended_cost = mean_and_error(rec);
    mr.best_push_cost = mean_and_error(best_push);
    mr.pushes = mean_and_error(count);
    int proposed = 0, on_face = 0;
    for (const auto& r : mr.runs) proposed += r.method_pushes, on_face += r.pushes_on_a_face;
    mr.share_on_a_face = proposed > 0 ? static_cast<double>(on_face) / proposed : 0.0;
    out.methods.push_back(std::move(mr));
  }
  return out;
}

}  // namespace prefpush::bench
