#pragma once
// Backend "robot": the KUKA + OptiTrack cell of hw/robot (RobotBackend), or its loopback fakes
// run in this process (`prefpush serve --fake-rig`), so a whole campaign runs on one machine.
// One cell, one push at a time: run_for() serialises the campaigns' pushes. A push the safety
// monitor stops comes back failed (status safety_stop, the reason in error); a push that cannot
// start (no reset confirmed, start pose off, links down) throws std::runtime_error and leaves
// its reason in live_state().last_error.
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "backends/backend_entry.hpp"
#include "pusher/params.hpp"
#include "robot/rig_config.hpp"

namespace prefpush::hw::robot {
class FakeRig;
class RobotBackend;
}  // namespace prefpush::hw::robot

namespace prefpush::backends {

// The rig `serve --fake-rig` runs: hw::robot::loopback_rig() with boxes a few cm wider than the
// simulator's out-of-bounds box, so a bad tau ends out_of_bounds (a result to vote on, as in the
// simulator) before the safety box stops it, and an hour to confirm a reset.
hw::robot::RigConfig fake_cell_rig();

class RobotBackendEntry : public BackendEntry {
 public:
  // The real cell. Throws std::invalid_argument when params or rig fail their check().
  RobotBackendEntry(hw::PusherParams params, hw::robot::RigConfig rig);
  // The fakes on loopback (NatNet server + RSI robot around a simulated block), started now;
  // `rig` gives everything but the addresses and ports, which the fakes choose.
  static std::unique_ptr<RobotBackendEntry> with_fakes(hw::PusherParams params,
                                                       hw::robot::RigConfig rig);
  ~RobotBackendEntry() override;

  std::string name() const override { return "robot"; }
  bool runs_pushes() const override { return true; }
  std::optional<engine::Space> default_space() const override;
  void check_space(const engine::Space& space) const override;
  std::optional<hw::CostWeights> default_weights() const override {
    return hw::CostWeights::initial();
  }
  std::optional<Scene> scene() const override;
  PushResult run(const Eigen::VectorXd& x, std::uint64_t seed,
                 const hw::CostWeights& weights) override {
    return run_for(0, x, seed, weights);
  }
  PushResult run_for(std::int64_t campaign_id, const Eigen::VectorXd& x, std::uint64_t seed,
                     const hw::CostWeights& weights) override;

  std::optional<LiveState> live_state() const override;
  void abort(const std::string& reason) override;
  // With the fakes, confirming a reset also puts the fake block back (the "reset motion").
  void confirm_reset() override;
  void shutdown() override;

  const hw::robot::RigConfig& rig() const { return rig_; }
  // Fakes only, for tests: where the fake reset puts the block (default: the expected start).
  void set_fake_reset_pose(hw::PusherState x);

 private:
  RobotBackendEntry(hw::PusherParams params, hw::robot::RigConfig rig,
                    std::unique_ptr<hw::robot::FakeRig> fake);
  void reset_fake();

  hw::PusherParams params_;
  hw::robot::RigConfig rig_;
  std::unique_ptr<hw::robot::FakeRig> fake_;  // before backend_: outlives it
  std::unique_ptr<hw::robot::RobotBackend> backend_;
  std::mutex run_mutex_;  // one push at a time
  mutable std::mutex mutex_;
  std::optional<std::int64_t> campaign_;        // whose push, while busy_
  std::optional<std::int64_t> ran_campaign_;    // whose push ran last (the stop reason's)
  std::optional<std::int64_t> error_campaign_;  // whose push last_error_ is
  bool busy_ = false;
  std::optional<std::string> last_error_;
  std::optional<hw::PusherState> fake_reset_pose_;
  bool shutdown_ = false;
};

}  // namespace prefpush::backends
