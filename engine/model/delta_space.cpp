#include "model/delta_space.hpp"

#include <map>
#include <utility>

namespace prefpush::engine {

DifferenceSites difference_sites(const PreferenceData& data) {
  DifferenceSites s;
  std::map<std::pair<int, int>, int> index;  // (lower, higher point) -> pair
  std::vector<int> pair;
  bool repeated = false;
  for (int k = 0; k < data.comparisons(); ++k) {
    const int a = data.first[k], b = data.second[k];
    const auto [it, added] = index.try_emplace(std::minmax(a, b), s.pairs());
    if (added) {
      s.first.push_back(a);
      s.second.push_back(b);
    }
    repeated = repeated || !added;
    const int j = it->second;
    pair.push_back(j);
    const bool flipped = s.first[j] != a;
    const Outcome o = data.outcome[k];
    s.outcome.push_back(!flipped || o == Outcome::tie ? o
                        : o == Outcome::a_better      ? Outcome::b_better
                                                      : Outcome::a_better);
  }
  if (repeated) s.pair = std::move(pair);
  return s;
}

Eigen::MatrixXd gather_difference(const Eigen::MatrixXd& K, const std::vector<int>& first,
                                  const std::vector<int>& second) {
  const Eigen::Index m = static_cast<Eigen::Index>(first.size());
  Eigen::MatrixXd M(m, m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const int fk = first[k], sk = second[k];
    for (Eigen::Index l = 0; l <= k; ++l) {
      const int fl = first[l], sl = second[l];
      const double v = K(fk, fl) - K(fk, sl) - K(sk, fl) + K(sk, sl);
      M(k, l) = v;
      M(l, k) = v;
    }
  }
  return M;
}

Eigen::MatrixXd difference_prior(const PreferenceData& data, const DifferenceSites& sites,
                                 const Kernel& kernel) {
  return gather_difference(kernel.gram(data.X), sites.first, sites.second);
}

std::vector<Eigen::MatrixXd> difference_prior_gradients(const PreferenceData& data,
                                                        const DifferenceSites& sites,
                                                        const Kernel& kernel,
                                                        const Eigen::MatrixXd& M) {
  std::vector<Eigen::MatrixXd> out;
  for (int j = 0; j < kernel.dim(); ++j)
    out.push_back(
        gather_difference(kernel.gram_dlog_lengthscale(data.X, j), sites.first, sites.second));
  out.push_back(M);  // dK / d log outputscale = K
  return out;
}

bool robust_cholesky(const Eigen::MatrixXd& A, Eigen::LLT<Eigen::MatrixXd>& llt,
                     double* jitter_used) {
  const double scale = A.rows() > 0 ? A.diagonal().mean() : 1.0;
  const double jitters[] = {0.0, 1e-10, 1e-8, 1e-6, 1e-4};
  for (double j : jitters) {
    if (j == 0.0)
      llt.compute(A);
    else
      llt.compute(A + Eigen::MatrixXd::Identity(A.rows(), A.cols()) * (j * scale));
    if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().allFinite() &&
        (llt.matrixLLT().diagonal().array() > 0).all()) {
      if (jitter_used) *jitter_used = j * scale;
      return true;
    }
  }
  return false;
}

}  // namespace prefpush::engine
