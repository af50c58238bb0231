#include "strategy/strategy.hpp"

#include <stdexcept>

namespace prefpush::engine {

std::vector<Eigen::VectorXd> pool_without(const std::vector<Eigen::VectorXd>& pool,
                                          const Eigen::VectorXd& x) {
  std::vector<Eigen::VectorXd> out;
  for (const auto& p : pool)
    if ((p - x).cwiseAbs().maxCoeff() > 1e-12) out.push_back(p);
  if (out.empty()) throw std::invalid_argument("pool: needs at least two distinct points");
  return out;
}

}  // namespace prefpush::engine
