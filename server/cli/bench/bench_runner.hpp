#pragma once
// The simulated-oracle protocol of the reference paper: K initial duels, then T duels
// chosen by the method; the oracle prefers the lower cost (optionally with probit noise); the
// figure of merit is the cumulative minimum of the oracle cost over all experiments so far.
#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "method_options.hpp"

namespace prefpush::bench {

inline engine::MethodOptions contract_options() {
  engine::MethodOptions o;
  o.initial_design = "uniform";
  o.eubo_first_point = "free";  // BoTorch's EUBO protocol: two new points every duel
  return o;
}

struct BenchConfig {
  std::string problem;  // pusher, pusher-refined or a test function name
  std::vector<std::string> methods;
  int seeds = 3;
  int init = 12;
  int iters = 15;
  int jobs = 1;
  double oracle_noise = 0.0;  // probit scale on the cost difference; 0 = exact oracle
  // oracle_noise is a fraction of the problem's range over the box (`--oracle-noise 5%`), made
  // absolute by run_bench (BenchResult::config then holds the scale, cost_range the range).
  bool oracle_noise_of_range = false;
  // "cost": the oracle prefers the lower cost; "lexicographic": the simulated expert of
  // analysis/simulated_expert.hpp on the pushes' cost terms (pusher problems only), flipping a
  // strict answer with probability oracle_flip.
  std::string oracle = "cost";
  double oracle_flip = 0.1;
  // initial_random_duels is set from `init`. The bench keeps the CLI contract's initial design,
  // K pairs of 2K uniform points (architecture.md), and EUBO's two new points a duel (BoTorch's
  // protocol), unless the options name others.
  engine::MethodOptions options = contract_options();
  void check() const;           // throws std::invalid_argument naming the field
  void check_settings() const;  // the same without reading a learned cost's file
};

// One duel of a run as the oracle saw it: the two settings, their observed costs, whether each
// was a new push (a stored one is reused), and the vote. With it a run can be read duel by duel:
// which incumbent a winner-stays method kept and how far its challengers went.
struct DuelRecord {
  Eigen::VectorXd a, b;
  double cost_a = 0, cost_b = 0;
  bool a_is_new = true, b_is_new = true;
  engine::Outcome outcome = engine::Outcome::a_better;
  bool by_method = false;  // false for the initial design's duels
};

struct RunResult {
  std::uint64_t seed = 0;
  std::vector<DuelRecord> duels;  // in the order they were voted on
  std::vector<double> best_cost;  // index k = after k iterations (0..T)
  std::vector<int> experiments;   // new pushes executed so far (0..T)
  // Index n - 1: the best cost over the first n pushes, initial ones included (pushes cost more
  // than votes: 6-20 s on the robot against a few seconds).
  std::vector<double> best_cost_by_experiment;
  std::vector<double> suggest_seconds;  // iterations 1..T
  Eigen::VectorXd recommended;
  double recommended_cost = 0;  // noise-free cost of the recommendation
  // The push with the lowest observed cost and its noise-free cost: with a noisy problem (the
  // pusher) the lowest observed cost is biased low (the minimum of noisy draws), so this, not
  // best_cost, is what the recommendation's noise-free cost compares with.
  Eigen::VectorXd best_push;
  double best_push_cost = 0;
  // The model's kernel at the end, after the recommendation's fit (bo-ei: its regression GP's):
  // unit-box lengthscales, and the outputscale, which for a preference GP is its confidence in a
  // vote (the probit noise is 1), so what the evidence made of the voter.
  Eigen::VectorXd lengthscales;
  double outputscale = 0;
  // New pushes the method proposed after the initial duels, and how many of them lie on a face of
  // the box (a parameter at its bound): an acquisition maximised over the box often ends on a face,
  // where the posterior variance is largest (Siivola et al. 2018), whether or not an optimum is.
  int method_pushes = 0;
  int pushes_on_a_face = 0;
};

struct MeanAndError {
  double mean = 0, stderr_of_mean = 0;
};
// Mean and standard error of the mean (0 for a single value).
MeanAndError mean_and_error(const std::vector<double>& values);

struct MethodResult {
  std::string name;
  std::vector<RunResult> runs;
  std::vector<double> mean_best_cost, stderr_best_cost;
  // Over the pushes every run reached (the shortest run's best_cost_by_experiment).
  std::vector<double> mean_best_cost_by_experiment, stderr_best_cost_by_experiment;
  MeanAndError recommended_cost;  // noise-free cost of the final recommendation
  MeanAndError best_push_cost;    // noise-free cost of the push with the lowest observed cost
  MeanAndError pushes;            // pushes executed by the end of the run
  double share_on_a_face = 0;     // pushes_on_a_face over method_pushes, all runs pooled
};

struct BenchResult {
  std::string problem;
  int dim = 0;
  // The problem's known minimum (test functions; NaN for the pusher): regret = cost - minimum.
  double minimum = 0;
  BenchConfig config;
  // With a relative oracle noise: the noise-free cost's range over the box, the largest of 4096
  // Halton points less the known minimum (or the smallest of those points).
  double cost_range = 0;
  std::vector<MethodResult> methods;
  // The seeds every method finished: all of config.seeds, unless the bench was stopped
  // (interrupted), when the runs still going were dropped.
  std::vector<int> seeds;
  bool interrupted = false;
};

// run_bench stopped before every method had finished one seed: there is nothing to report.
struct BenchStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Whether a point of the space has a parameter at one of its bounds (to 1e-9 of the range).
bool on_a_face(const engine::Space& space, const Eigen::VectorXd& x);

// Progress lines ("eubo seed 1: iteration 7/15") go to `progress` (may be empty). Once `stop`
// (may be null) is set, no run starts and the runs going end at their next duel or before their
// final fit, dropped (a final fit already going is finished); the result holds the seeds every
// method finished (throws BenchStopped if none).
BenchResult run_bench(const BenchConfig& config,
                      const std::function<void(const std::string&)>& progress,
                      const std::atomic<bool>* stop = nullptr);

// Problem names accepted by --problem, besides "learned:FILE" (a cost saved by learn-cost).
std::vector<std::string> problem_names();
// The FILE of a problem "learned:FILE" (a cost saved by learn-cost); empty for any other problem.
std::string learned_cost_file(const std::string& problem);

}  // namespace prefpush::bench
