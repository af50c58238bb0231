#pragma once
// Base of the preference methods: the preference GP fitted to the state's comparisons, with
// hyperparameters refitted on the schedule of MethodOptions::refit_every, and recommend() /
// predict() from its posterior (recommendation = best training point by posterior mean, never the
// last query). The posterior is EP's where the outputscale came from the EP evidence, Laplace's
// otherwise.
#include <optional>

#include "kernel/kernel.hpp"
#include "model/ep.hpp"
#include "model/hyperparameters.hpp"
#include "model/laplace.hpp"
#include "model/preference_data.hpp"
#include "optimise/maximise.hpp"
#include "strategy/strategy.hpp"

namespace prefpush::engine {

struct FittedModel {
  PreferenceData data;
  Kernel kernel;
  double threshold = 0;  // indifference threshold in use (model/likelihood.hpp)
  LaplaceFit laplace;
  // EP at the same kernel, fitted when the outputscale came from the EP evidence: at the
  // confident scales it picks for a consistent voter the probits saturate, Laplace keeps the
  // losers' prior variance and its mode understates the winners' lead, and its mean ranked the
  // training points unlike the exact posterior more often than EP's (test_method_behaviour.cpp,
  // Recommendation.RanksTheTrainingPointsLikeTheExactPosterior).
  std::optional<EpFit> ep;
  // EP's posterior when it was fitted and converged, else Laplace's.
  const LatentPosterior& posterior() const {
    return ep && ep->result.converged ? ep->posterior : laplace.posterior;
  }
  // Index in data.X of the point with the highest posterior mean utility (-1 without data).
  int best_index = -1;
  // That point, or the centre of the box when there are no data yet (no initial duels).
  Eigen::VectorXd best_point(int dim) const {
    if (best_index < 0) return Eigen::VectorXd::Constant(dim, 0.5);
    return data.X.row(best_index).transpose();
  }
};

class ModelStrategy : public Strategy {
 public:
  Eigen::VectorXd recommend(OptimizerState& state) override;
  Prediction predict(OptimizerState& state, const Eigen::MatrixXd& unit_points) override;

 protected:
  // Which evidence chooses the outputscale (model/hyperparameters.hpp).
  virtual OutputscaleEvidence outputscale_evidence() const { return OutputscaleEvidence::ep; }
  // Fits (or reuses) the model for the state's current data; updates the state's caches.
  const FittedModel& model(OptimizerState& state);
  // The maximum x of an acquisition over the box (one point, or both of a joint acquisition),
  // moved off the faces the model's posterior mean does not favour (options.face_margin,
  // strategy/face_margin.hpp).
  static Eigen::VectorXd off_unfavoured_faces(const OptimizerState& state, const FittedModel& f,
                                              const AcquisitionFn& acquisition,
                                              const Eigen::VectorXd& x);
  // Acquisition optimisation settings: the options' values, or these method defaults.
  static MaximiseOptions maximise_options(const OptimizerState& state, int default_raw,
                                          int default_restarts);

 private:
  std::optional<FittedModel> cache_;
  int cache_comparisons_ = -1;
};

}  // namespace prefpush::engine
