#pragma once
// A cost learned from duels: the preference GP fitted on a set of comparisons, with its
// hyperparameters then frozen, used as a scalar cost of the parameters (the reference paper's
// "data-driven cost function"). cost(x) = -E[u(x) | duels], the posterior mean of the latent
// utility with the sign turned, in probit-noise units: lower is better, only differences mean
// something. The posterior is EP's, as the engine's methods read it where the outputscale came
// from the EP evidence (strategy/model_strategy.hpp), Laplace's if EP does not converge. Frozen
// means the data and hyperparameters are fixed; the same inputs give the same cost bit for bit
// (the Laplace MAP from a zero start and EP's sweeps are deterministic).
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "core/stop.hpp"
#include "core/types.hpp"
#include "kernel/kernel.hpp"
#include "model/latent_posterior.hpp"
#include "model/preference_data.hpp"

namespace prefpush::engine {

struct LearnedCostOptions {
  std::string kernel = "se";
  double tie_threshold = 0.5;  // used when the comparisons hold a tie (model/likelihood.hpp)
  int hyper_starts = 4;
  std::uint64_t seed = 0;  // random starts of the hyperparameter fit
  StopAsked stop;          // asked during the fit (model/hyperparameters.hpp); throws Stopped
};

class LearnedCost {
 public:
  LearnedCost() = default;
  // The frozen model of these comparisons with these hyperparameters (no fit of the kernel).
  // Throws std::invalid_argument without comparisons or with a kernel of the wrong dimension.
  LearnedCost(Space space, std::vector<Comparison> comparisons, Kernel kernel,
              double configured_threshold);

  double cost(const Eigen::VectorXd& x) const;  // caller's units
  // Cost mean and std at the rows of X (caller's units).
  Prediction predict(const Eigen::MatrixXd& X) const;

  const Space& space() const { return space_; }
  const std::vector<Comparison>& comparisons() const { return comparisons_; }
  const Kernel& kernel() const { return kernel_; }
  double configured_threshold() const { return configured_threshold_; }
  double threshold() const { return threshold_; }  // the one in use (0 without ties)
  bool converged() const { return converged_; }
  // The posterior the cost is read from: "ep", or "laplace" where EP did not converge.
  const char* posterior() const { return from_ep_ ? "ep" : "laplace"; }

 private:
  Space space_;
  std::vector<Comparison> comparisons_;
  Kernel kernel_;
  double configured_threshold_ = 0.5, threshold_ = 0;
  PreferenceData data_;
  LatentPosterior posterior_;
  bool converged_ = false;
  bool from_ep_ = false;
};

// Fits the hyperparameters on the comparisons (maximum of the Laplace evidence with the priors of
// model/hyperparameters.hpp), then freezes. Throws std::invalid_argument without comparisons.
LearnedCost fit_learned_cost(const Space& space, const std::vector<Comparison>& comparisons,
                             const LearnedCostOptions& options = {});

}  // namespace prefpush::engine
