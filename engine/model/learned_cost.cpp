#include "model/learned_cost.hpp"

#include <stdexcept>

#include "model/ep.hpp"
#include "model/hyperparameters.hpp"
#include "model/laplace.hpp"
#include "model/likelihood.hpp"
#include "rng.hpp"

namespace prefpush::engine {

LearnedCost::LearnedCost(Space space, std::vector<Comparison> comparisons, Kernel kernel,
                         double configured_threshold)
    : space_(std::move(space)),
      comparisons_(std::move(comparisons)),
      kernel_(std::move(kernel)),
      configured_threshold_(configured_threshold) {
  if (comparisons_.empty()) throw std::invalid_argument("learned cost: needs at least one duel");
  if (kernel_.dim() != space_.dim())
    throw std::invalid_argument("learned cost: the kernel has " + std::to_string(kernel_.dim()) +
                                " lengthscales for a space of " + std::to_string(space_.dim()));
  data_ = make_preference_data(comparisons_, space_);
  threshold_ = effective_threshold(data_.outcome, configured_threshold_);
  EpFit ep = fit_ep(data_, kernel_, threshold_);
  if (ep.result.converged) {
    posterior_ = std::move(ep.posterior);
    converged_ = from_ep_ = true;
    return;
  }
  LaplaceFit laplace = fit_laplace(data_, kernel_, threshold_);
  posterior_ = std::move(laplace.posterior);
  converged_ = laplace.result.converged;
}

double LearnedCost::cost(const Eigen::VectorXd& x) const {
  return -posterior_.mean(space_.to_unit(x));
}

Prediction LearnedCost::predict(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd U(X.rows(), X.cols());
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    U.row(i) = space_.to_unit(X.row(i).transpose()).transpose();
  Prediction p;
  posterior_.predict(U, p.mean, p.std);
  p.mean = -p.mean;
  return p;
}

LearnedCost fit_learned_cost(const Space& space, const std::vector<Comparison>& comparisons,
                             const LearnedCostOptions& options) {
  if (comparisons.empty()) throw std::invalid_argument("learned cost: needs at least one duel");
  const PreferenceData data = make_preference_data(comparisons, space);
  const double threshold = effective_threshold(data.outcome, options.tie_threshold);
  const Kernel start = default_kernel(kernel_type_from_string(options.kernel), space.dim());
  Rng rng(derive_seed(options.seed, 0x1EA2ULL));
  const Kernel k =
      fit_preference_hyperparameters(data, start, threshold, std::max(1, options.hyper_starts), rng,
                                     {}, OutputscaleEvidence::ep, 0, options.stop)
          .kernel;
  return LearnedCost(space, comparisons, k, options.tie_threshold);
}

}  // namespace prefpush::engine
