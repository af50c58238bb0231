#pragma once
// Options of every method, with the reference defaults of pbo-methods.md. One struct for all
// methods keeps the registry, the JSON state and the CLI simple; each method reads the fields it
// needs. check() is the one place that says what is valid.
#include <string>

namespace prefpush::engine {

struct MethodOptions {
  // Random duels proposed before the method takes over, and their design. The points come from a
  // Halton sequence with a random shift drawn from the seed, so they cover the box evenly
  // (independent uniform draws clump, and left forrester's global basin unvisited in some seeds).
  //   "knockout" (default): the first duel is points 0 and 1, every later one the running winner
  //     against the next point (Benavoli et al.'s protocol): K duels cost K + 1 pushes, and the
  //     best initial push has won every duel it was in, so the model usually ranks it first.
  //   "halton": disjoint pairs of Halton points (2K pushes).
  //   "uniform": disjoint pairs of independent uniform points (Takeno et al.'s protocol).
  int initial_random_duels = 0;
  std::string initial_design = "knockout";
  // "se" (squared exponential, ARD) or "matern52" (Matérn 5/2, ARD). Issue 11's suite with
  // matern52 (tests/bench/regret_suite.py DIR --options '{"kernel": "matern52"}' --against SE_DIR):
  // best regret x0.979 over 36 cells, better for 7 of 8 preference methods on branin and worse for
  // 6 on hartmann6, 13 of 32 peer targets against 15; on the pusher (`prefpush bench --problem
  // pusher ... --seeds 30 --init 12 --iters 15`) the noise-free best push was worse for 7 of the 8
  // (eubo 6.64 -> 7.20, duel-ucb 6.57 -> 7.02; ep-muc 6.92 -> 6.56 better), so SE stays.
  std::string kernel = "se";
  // Indifference threshold delta of the ordinal probit tie model, in probit units: the expert
  // says "tie" when |u_a - u_b + noise| < delta. Used once the data hold a tie; before that the
  // model is the plain probit (see model/likelihood.hpp, effective_threshold).
  double tie_threshold = 0.5;
  // Hyperparameters are refitted when the number of data (comparisons; costs for bo-ei) has
  // grown by refit_every since the last fit while there are at most refit_late_after of them,
  // and by refit_every_late afterwards. Between refits the MAP is still refitted to every new
  // vote. Benavoli et al.'s schedule goes to every 10 after 30; refitting every vote up to 100
  // (as BoTorch refits at every iteration) gave a lower mean regret after 50 duels in 36 of 49
  // cells (bo-ei and six preference methods on seven functions; 5 lower and none higher by more
  // than 2 s.e. of the seed-by-seed difference) and was level on the pusher. Near 100
  // comparisons a refit costs about 30 ms, up to 0.3 s with all starts (README, "Refits after 30
  // comparisons").
  int refit_every = 1;
  int refit_every_late = 10;
  int refit_late_after = 100;
  // Starts of the hyperparameter optimisation at the first fit and every tenth comparison up to
  // refit_late_after (the current values are always one of them); other refits start from the
  // current values only.
  int hyper_starts = 4;
  // When > 0, a new point's coordinate on a face of the box moves face_margin (a share of the
  // range) inside unless the posterior mean is higher on the face, and the acquisition is maximised
  // again locally (strategy/face_margin.hpp; not applied by random and bo-ei). Off by default: with
  // 0.02, issue 11's suite gained (best regret x0.955 over 36 cells, every preference cell below
  // random against 30 of 32; branin la-ei 1.09 -> 0.92, ep-muc 0.73 -> 0.49), eight functions not
  // tuned on were level (x0.987), and so was the pusher with uniform pairs, but the pusher with the
  // campaigns' knockout design lost: at 15 duels the best push was worse for five of the eight
  // methods, and for eubo with a kept winner over 30 duels (what campaigns run, 60 seeds) the best
  // push was level (7.00 -> 7.04) and the median recommendation worse (6.92 -> 7.08; before the
  // refits at every vote up to 100, 6.91 -> 7.09 and 6.74 -> 7.08, with one seed's
  // recommendation, tau_d at 0.1, failing without noise). The pusher's best settings lie on faces
  // (README, "Regret against the reference implementations"). Requiring P(inside better) >= 0.9
  // instead of the mean comparison left the rule inert on the pusher.
  double face_margin = 0;
  // The model's confidence in a vote (the kernel outputscale; the probit noise is 1). 0 (default):
  // learned from the votes (see model/hyperparameters.hpp). > 0: fixed at this value, the
  // lengthscales fitted at it, as Takeno et al.'s code fixes 1 / 0.01^2 = 10,000 for every voter.
  double fixed_outputscale = 0;
  // Acquisition optimisation: quasi-random raw samples and local restarts (0 = method default).
  int raw_samples = 0;
  int restarts = 0;
  // Posterior EUBO reads: "ep" (default, see eubo_strategy.cpp) or "laplace" (BoTorch's).
  std::string eubo_posterior = "ep";
  // EUBO's first point: "winner" (default: the winner of the newest duel, a stored push, against a
  // new point, so a duel costs one push; BoTorch's previous-winner option), "best" (the training
  // point of highest posterior mean) or "free" (both points new and chosen jointly, two pushes a
  // duel, BoTorch's tutorial protocol, which the bench's contract keeps). At equal pushes the
  // winner form was ahead of the free one on four test functions, in best push and in
  // recommendation, and level with it on the pusher (README, "Benchmarks").
  std::string eubo_first_point = "winner";
  // DuelUCB quantile of f(x) - f(x1); HB-UCB beta^(1/2); EIIG weight kappa of log p.
  double ucb_quantile = 0.95;
  double ucb_beta_sqrt = 2.0;
  double eiig_kappa = 0.1;
  // Skew-GP sampling (issue 4): "gibbs" or "liness"; burn-in after a warm start, samples, thinning.
  std::string sampler = "gibbs";
  int mcmc_burnin = 200;
  int mcmc_samples = 1000;
  int mcmc_thin = 1;
  // Random Fourier features of sample paths.
  int rff_features = 1000;

  // Throws std::invalid_argument naming the field and the value.
  void check() const;
  // Whether hyperparameters fitted at `fitted_at` data (-1: never) are due for a refit at `n`.
  bool refit_due(int n, int fitted_at) const {
    if (fitted_at < 0) return true;
    return n - fitted_at >= (n <= refit_late_after ? refit_every : refit_every_late);
  }
};

}  // namespace prefpush::engine
