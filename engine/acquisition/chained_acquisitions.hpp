#pragma once
// The acquisitions of the Gaussian-approximation methods and of the hallucination believer as
// functions of the input points: the closed forms of acquisitions.hpp chained with the posterior's
// input gradients (the joint posterior of both latents of a duel). One place for each form, so the
// strategies and the finite-difference tests use the same code. The returned functions keep a
// reference to `post`: it must outlive them.
#include <Eigen/Dense>
#include <memory>

#include "model/latent_posterior.hpp"
#include "model/skew_posterior.hpp"
#include "optimise/maximise.hpp"

namespace prefpush::engine {

// EUBO E[max(u(x1), u(x2))] with its gradients in x1 and x2 (both may be null for no gradient).
double eubo_of_pair(const LatentPosterior& post, const Eigen::VectorXd& x1,
                    const Eigen::VectorXd& x2, Eigen::VectorXd* g1, Eigen::VectorXd* g2);
// EUBO of z = [x1; x2] (length 2 dim): both points chosen jointly.
AcquisitionFn eubo_joint(const LatentPosterior& post, int dim);
// EUBO of (x1, x) as a function of x alone: one side kept at a stored push.
AcquisitionFn eubo_against(const LatentPosterior& post, Eigen::VectorXd x1);
// LA-EI: EI of u(x) - u(x1) under the joint posterior of both latents.
AcquisitionFn ei_against(const LatentPosterior& post, Eigen::VectorXd x1);
// EP-MUC: Var[Phi(g)], g = (u(x) - u(x1)) / sqrt 2 (the duel latent on the model's probit scale).
AcquisitionFn muc_against(const LatentPosterior& post, Eigen::VectorXd x1);
// HB-EI: EI of u(x) given the hallucination against `incumbent` (its mean at x1).
AcquisitionFn hb_ei(std::shared_ptr<const ConditionalPosterior> post, double incumbent);
// HB-UCB: mean + beta_sqrt sd of u(x) given the hallucination.
AcquisitionFn hb_ucb(std::shared_ptr<const ConditionalPosterior> post, double beta_sqrt);

}  // namespace prefpush::engine
