#pragma once
// Ordinal probit regression of votes on differences of cost features, with non-negative weights:
// the "retrofitted" linear cost J = w . (J1, J2, J3) that best explains an expert's votes.
// For a duel with feature difference d = f(a) - f(b) (costs: lower is better) and s = w . d:
//   a_better: P = Phi(-s - delta),  b_better: P = Phi(s - delta),
//   tie:      P = Phi(delta - s) - Phi(-delta - s)
// The weights carry the probit scale (no separate noise: the two are not identifiable). delta is
// fitted (>= 0) only when the votes hold a tie; otherwise it is 0, the plain probit.
#include <Eigen/Dense>
#include <vector>

#include "core/types.hpp"

namespace prefpush::engine {

struct ProbitFit {
  Eigen::VectorXd weights;  // >= 0, in the units of the features (per unit of feature)
  double delta = 0;         // indifference threshold on the scale of w . d
  double log_likelihood = 0;
  bool converged = false;
};

// Objective minimised by the fit at parameters theta = (w in scaled features, delta): negative
// log likelihood plus ridge/2 |w|^2. D holds one row d per duel, already scaled. The gradient
// is written to `grad` when given. Exposed for the finite-difference test.
double probit_objective(const Eigen::MatrixXd& D, const std::vector<Outcome>& outcomes,
                        const Eigen::VectorXd& theta, bool fit_delta, double ridge,
                        Eigen::VectorXd* grad);

// Fits w >= 0 (and delta when there are ties). Each feature column is scaled by its root mean
// square first (cost terms differ by orders of magnitude), the ridge (default 1e-3 on the scaled
// weights) keeps separable votes finite. Throws std::invalid_argument for no rows, a size
// mismatch or a non-finite feature.
ProbitFit fit_nonnegative_probit(const Eigen::MatrixXd& D, const std::vector<Outcome>& outcomes,
                                 double ridge = 1e-3);

}  // namespace prefpush::engine
