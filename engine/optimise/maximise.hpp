#pragma once
// Multi-start maximisation of an acquisition function over the unit box: quasi-random raw
// samples, a start set that always holds the given must-starts (the incumbent) and the best raw
// sample, further starts drawn by Boltzmann weights exp(z-score) (BoTorch's
// initialize_q_batch), then NLopt L-BFGS with the analytic gradient and the box as bounds. The
// bounds are handled by the optimiser (projected steps), so a maximum on a face is reached exactly
// and interior maxima near a face are not pulled onto it.
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "rng.hpp"

namespace prefpush::engine {

// Value at x; when grad is non-null, also its gradient (same size as x).
using AcquisitionFn = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad)>;

struct MaximiseOptions {
  int raw_samples = 256;
  int restarts = 6;
  int max_evaluations = 100;  // per local run
};

struct MaximiseResult {
  Eigen::VectorXd x;
  double value = 0;
};

MaximiseResult maximise_on_box(const AcquisitionFn& f, int dim,
                               const std::vector<Eigen::VectorXd>& must_starts,
                               const MaximiseOptions& options, Rng& rng);

// One local L-BFGS run from start within [lower, upper] (a coordinate with lower = upper is held).
MaximiseResult maximise_locally(const AcquisitionFn& f, const Eigen::VectorXd& start,
                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                int max_evaluations);

// Best of a finite candidate set (pool mode); returns the index.
int argmax_over(const AcquisitionFn& f, const std::vector<Eigen::VectorXd>& candidates);

}  // namespace prefpush::engine
