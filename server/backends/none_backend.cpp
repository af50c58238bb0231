#include "backends/none_backend.hpp"

#include <stdexcept>

namespace prefpush::backends {

PushResult NoneBackend::run(const Eigen::VectorXd&, std::uint64_t, const hw::CostWeights&) {
  throw std::logic_error("backend none runs no pushes: the client reports them");
}

}  // namespace prefpush::backends
