#pragma once
// The comparison differences Delta = D u(X) have the Gaussian prior N(0, M), M = D K D'. Both the
// Laplace and the EP fits work in this space, one coordinate per distinct pair of points; D has
// two non-zeros per row, so M and its hyperparameter derivatives are gathered from K in O(p^2).
#include <Eigen/Dense>
#include <vector>

#include "kernel/kernel.hpp"
#include "model/preference_data.hpp"

namespace prefpush::engine {

// The votes as sites on the distinct pairs of points. Votes on the same two points share one
// coordinate of Delta, whose likelihood is the product of theirs: the same model as a coordinate
// per vote, whose rows of M would repeat. Many experts voting on a campaign's recorded duels give
// hundreds of votes on tens of pairs, and the fits then cost O(p^3) in the p pairs, not O(m^3) in
// the m votes. A live campaign rarely repeats a pair, and then nothing changes.
struct DifferenceSites {
  std::vector<int> first, second;  // pair j: its two points, in the order of its first vote
  std::vector<int> pair;           // vote k -> its pair; empty when each vote has its own
  std::vector<Outcome> outcome;    // vote k, seen from its pair's order
  int pairs() const { return static_cast<int>(first.size()); }
};

DifferenceSites difference_sites(const PreferenceData& data);

// M[k, l] = K[f_k, f_l] - K[f_k, s_l] - K[s_k, f_l] + K[s_k, s_l].
Eigen::MatrixXd gather_difference(const Eigen::MatrixXd& K, const std::vector<int>& first,
                                  const std::vector<int>& second);

Eigen::MatrixXd difference_prior(const PreferenceData& data, const DifferenceSites& sites,
                                 const Kernel& kernel);

// dM / d theta_j for theta = (log lengthscale_1..d, log outputscale).
std::vector<Eigen::MatrixXd> difference_prior_gradients(const PreferenceData& data,
                                                        const DifferenceSites& sites,
                                                        const Kernel& kernel,
                                                        const Eigen::MatrixXd& M);

// Cholesky of a symmetric positive definite matrix with jitter escalation: none, then
// 1e-10, 1e-8, 1e-6, 1e-4 times the mean diagonal. Returns false if all fail.
bool robust_cholesky(const Eigen::MatrixXd& A, Eigen::LLT<Eigen::MatrixXd>& llt,
                     double* jitter_used = nullptr);

}  // namespace prefpush::engine
