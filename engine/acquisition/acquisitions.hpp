#pragma once
// Closed-form acquisition values with their partial derivatives in the Gaussian summaries they
// depend on; strategies chain them with the posterior's input gradients. All are in utility
// (maximisation) form; the engine converts to costs only at its public edge.
namespace prefpush::engine {

// EI = E[max(u - best, 0)], u ~ N(mean, sd^2) (Brochu et al.; HB's EI).
struct EiTerms {
  double value = 0, d_mean = 0, d_sd = 0;
};
EiTerms expected_improvement(double mean, double sd, double best);

// EUBO = E[max(u1, u2)] for jointly Gaussian u1, u2 with s = sd(u1 - u2) (Lin et al. 2022):
// m1 Phi(w) + m2 Phi(-w) + s phi(w), w = (m1 - m2)/s.
struct EuboTerms {
  double value = 0, d_mean1 = 0, d_mean2 = 0, d_s = 0;
};
EuboTerms expected_utility_of_best_option(double mean1, double mean2, double s);
inline constexpr double kEuboSigmaJitter = 1e-8;  // BoTorch's floor on the variance of u1 - u2

// MUC = Var_g[Phi(g)], g ~ N(mg, sg2) (Fauvel & Chalk 2021): the epistemic variance of the duel
// probability, Phi(h) - 2 T(h, a) - Phi(h)^2 with h = mg/sqrt(1+sg2), a = 1/sqrt(1+2 sg2).
struct MucTerms {
  double value = 0, d_mg = 0, d_sg2 = 0;
};
MucTerms maximally_uncertain_challenge(double mg, double sg2);

}  // namespace prefpush::engine
