#pragma once
// The comparison differences Delta = D u(X) have the Gaussian prior N(0, M), M = D K D'. Both the
// Laplace and the EP fits work in this m-dimensional space (m = comparisons); D has two non-zeros
// per row, so M and its hyperparameter derivatives are gathered from K in O(m^2).
#include <Eigen/Dense>
#include <vector>

#include "kernel/kernel.hpp"
#include "model/preference_data.hpp"

namespace prefpush::engine {

// M[k, l] = K[f_k, f_l] - K[f_k, s_l] - K[s_k, f_l] + K[s_k, s_l].
Eigen::MatrixXd gather_difference(const Eigen::MatrixXd& K, const std::vector<int>& first,
                                  const std::vector<int>& second);

Eigen::MatrixXd difference_prior(const PreferenceData& data, const Kernel& kernel);

// dM / d theta_j for theta = (log lengthscale_1..d, log outputscale).
std::vector<Eigen::MatrixXd> difference_prior_gradients(const PreferenceData& data,
                                                        const Kernel& kernel,
                                                        const Eigen::MatrixXd& M);

// Cholesky of a symmetric positive definite matrix with jitter escalation: none, then
// 1e-10, 1e-8, 1e-6, 1e-4 times the mean diagonal. Returns false if all fail.
bool robust_cholesky(const Eigen::MatrixXd& A, Eigen::LLT<Eigen::MatrixXd>& llt,
                     double* jitter_used = nullptr);

}  // namespace prefpush::engine
