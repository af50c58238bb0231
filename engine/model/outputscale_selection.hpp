#pragma once
// The outputscale of the preference GP, its confidence in a vote (the probit noise being 1),
// chosen by the EP evidence under a wide prior, LogNormal(log 2, 5), on a log grid from 0.05 to
// 13,107 (a signal-to-noise ratio of 114 at the top, about the fixed 100 of Takeno et al.'s code).
//
// The Laplace evidence cannot tell an exact voter from a noisy one: where the probits saturate
// Laplace keeps the prior variance and its evidence flattens, so after 15 duels its choice stayed
// at 1.9-3.2 for an exact voter and 1.3-2.1 at 20 % oracle noise. EP's evidence is close to the
// true one (tests/engine/test_ep.cpp, against Monte Carlo up to outputscale 10^4). Votes without
// contradictions raise it with the outputscale until it flattens; votes that contradict the smooth
// model hold it low. Where about 27 votes cannot tell (in 6-D few duels share a neighbourhood, so
// a contradiction rarely shows), the prior decides.
//
// Issue 11's suite (tests/bench/regret_suite.py: 30 seeds, 15 duels after 12 initial ones; eubo,
// ep-muc, duel-ts, duel-ucb, eiig, hb-ei, hb-ucb), geometric mean of the ratio of mean best
// regrets against the former LogNormal(log 2, 3) on a grid up to 290, and the same for a
// log-uniform prior on this grid (each a rerun of the suite with kGridPoints and kPriorLogSd of
// outputscale_selection.cpp set; log-uniform: the prior term left out):
//                                              LogNormal(log 2, 5)  log-uniform
//   exact voter, tuning functions (4)          x0.954               x0.881
//   exact voter, ten kept out (5 methods)      x0.897 (rec x0.791)  x0.865 (rec x0.773)
//   5 % oracle noise, tuning functions         x0.953               x1.015
//   20 % oracle noise, tuning functions        x1.036               x1.059
//   pusher (7 methods, uniform pairs), best    x1.015               x1.033
//   pusher, noise-free best push / rec         x0.996 / x1.003      x1.021 / x1.032
// The log-uniform prior took most exact voters to the top of the grid and was the best on the
// test functions, but worse on the pusher, whose pushes are noisy (eiig 6.53 -> 7.32, duel-ucb
// 6.64 -> 6.96, 30 seeds): a vote there is on an observed cost, not the cost of the setting. The
// wide LogNormal keeps most of the gain and is level on the pusher. The lengthscales are still
// fitted with the Laplace evidence and its analytic gradient (model/hyperparameters.hpp): choosing
// a common multiplier of them (0.5 to 2) together with the outputscale by the EP evidence, under
// the former prior, changed the best push in 4 of the suite's 840 runs.
#include "core/stop.hpp"
#include "kernel/kernel.hpp"
#include "model/preference_data.hpp"

namespace prefpush::engine {

// Grid 0.05 * sqrt(2)^g, g = 0..36 (0.05 to 13,107). With `full_search` every point is tried;
// otherwise a hill climb from the grid point nearest kernel.outputscale (one to three EP fits per
// vote, as the evidence moves little between votes). Returns kernel.outputscale when no EP fit
// converges. `stop` is asked before each EP fit (throws Stopped).
double select_outputscale(const PreferenceData& data, const Kernel& kernel, double threshold,
                          bool full_search, const StopAsked& stop = {});

}  // namespace prefpush::engine
