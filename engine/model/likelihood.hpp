#pragma once
// Ordinal probit likelihood of one comparison as a function of Delta = u(a) - u(b), the utility
// difference of its first and second point.
//
// Each evaluation carries noise eps ~ N(0, 1) (Chu & Ghahramani with sigma = 1, the BoTorch
// scale: the kernel outputscale plays the role of 1/sigma^2, since the two are not identifiable).
// With Delta + (eps_a - eps_b) ~ N(Delta, 2) and an indifference threshold delta > 0:
//   a_better: P = Phi((Delta - delta) / c)
//   b_better: P = Phi((-Delta - delta) / c)
//   tie:      P = Phi((delta - Delta) / c) - Phi((-delta - Delta) / c)
// with c = sqrt(2). Ties are real data: an expert who sees no difference says so, and the model
// learns that the two utilities are close. All three are log-concave in Delta, so the Laplace
// Hessian stays positive semi-definite and Newton is safe. EP uses the same functions with
// c = sqrt(2 + cavity variance) (the probit integrates against a Gaussian in closed form).
#include <vector>

#include "core/types.hpp"
#include "math/normal.hpp"

namespace prefpush::engine {

struct LogLikDerivs {
  double log_p = 0;  // log P
  double d1 = 0;     // d log P / d Delta
  double d2 = 0;     // d^2 log P / d Delta^2   (<= 0)
  double d3 = 0;     // d^3 log P / d Delta^3
};

// The threshold the models use: the configured one when the data hold a tie, else 0. Without
// ties the model is then exactly the standard probit of Chu & Ghahramani / BoTorch; a fixed
// delta > 0 on tie-free data would claim that every strict vote saw a difference of at least
// delta, and a noise-free oracle answering on nearly equal points would drive the outputscale
// up and the lengthscales down without bound (seen on forrester: outputscale 2 -> 47).
double effective_threshold(const std::vector<Outcome>& outcomes, double configured);

LogLikDerivs comparison_log_lik(Outcome outcome, double delta_u, double threshold, double scale);

inline constexpr double kProbitScale = kSqrt2;

}  // namespace prefpush::engine
