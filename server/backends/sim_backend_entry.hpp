#pragma once
// Backend "sim" (and any hw::Backend that pushes the block for a tau vector): the space is the
// four time constants inside the simulator's box, the costs are J = a . (J1, J2, J3).
#include <memory>

#include "backend/backend.hpp"
#include "backends/backend_entry.hpp"
#include "pusher/params.hpp"

namespace prefpush::backends {

// The four time constants over the box that hw::PusherParams admits, in seconds.
engine::Space tau_space(const hw::PusherParams& box = {});
// The simulator's top view (block, goal, workspace) for the parameters `p`.
Scene sim_scene(const hw::PusherParams& p);

class SimBackendEntry : public BackendEntry {
 public:
  explicit SimBackendEntry(std::unique_ptr<hw::Backend> backend, hw::PusherParams box = {});
  std::string name() const override { return backend_->name(); }
  bool runs_pushes() const override { return true; }
  bool simulates() const override { return true; }
  std::optional<engine::Space> default_space() const override { return tau_space(box_); }
  void check_space(const engine::Space& space) const override;
  // Throws std::invalid_argument unless `space` is the four time constants inside `box`.
  static void check_tau_space(const engine::Space& space, const hw::PusherParams& box,
                              const std::string& backend);
  std::optional<hw::CostWeights> default_weights() const override {
    return hw::CostWeights::initial();
  }
  std::optional<Scene> scene() const override;
  PushResult run(const Eigen::VectorXd& x, std::uint64_t seed,
                 const hw::CostWeights& weights) override;

 private:
  std::unique_ptr<hw::Backend> backend_;
  hw::PusherParams box_;
};

}  // namespace prefpush::backends
