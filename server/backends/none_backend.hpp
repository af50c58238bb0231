#pragma once
// Backend "none": the client (a scripted oracle, a lab's own robot software) runs each push and
// reports it through experiments:claim and :report; any space, no cost terms of its own.
#include "backends/backend_entry.hpp"

namespace prefpush::backends {

class NoneBackend : public BackendEntry {
 public:
  std::string name() const override { return "none"; }
  bool runs_pushes() const override { return false; }
  std::optional<engine::Space> default_space() const override { return std::nullopt; }
  void check_space(const engine::Space&) const override {}
  std::optional<hw::CostWeights> default_weights() const override { return std::nullopt; }
  std::optional<Scene> scene() const override { return std::nullopt; }
  PushResult run(const Eigen::VectorXd&, std::uint64_t, const hw::CostWeights&) override;
};

}  // namespace prefpush::backends
