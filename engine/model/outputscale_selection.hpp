#pragma once
// The outputscale of the preference GP, its confidence in a vote (the probit noise being 1),
// chosen by the EP evidence under a wide prior, LogNormal(log 2, 3), on a log grid.
//
// The Laplace evidence cannot tell an exact voter from a noisy one: where the probits saturate
// Laplace keeps the prior variance and its evidence flattens, so after 15 duels its choice stayed
// at 1.9-3.2 for an exact voter and 1.3-2.1 at 20 % oracle noise (the LogNormal(log 2, 0.75) prior
// deciding). EP's evidence is close to the true one (tests/engine/test_ep.cpp, against Monte
// Carlo) and picks 6.4-36 for the exact voter and 0.4-4.5 for the noisy one (medians of eubo,
// ep-muc, hb-ucb on branin, hartmann6, levy4, ackley4: the outputscale column of
// tests/bench/regret_suite.py; issue 11). The lengthscales are still fitted with the Laplace
// evidence and its analytic gradient (model/hyperparameters.hpp); this is a second,
// one-dimensional step.
#include "kernel/kernel.hpp"
#include "model/preference_data.hpp"

namespace prefpush::engine {

// Grid 0.05 * sqrt(2)^g, g = 0..25 (0.05 to 290). With `full_search` every point is tried;
// otherwise a hill climb from the grid point nearest kernel.outputscale (one to three EP fits per
// vote, as the evidence moves little between votes). Returns kernel.outputscale when no EP fit
// converges.
double select_outputscale(const PreferenceData& data, const Kernel& kernel, double threshold,
                          bool full_search);

}  // namespace prefpush::engine
