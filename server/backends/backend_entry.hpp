#pragma once
// What the campaign code needs to know of a backend, so that a new backend is one file and one
// line in the registry (backends/registry.cpp) with no edit to campaign/: its name, the default
// space and the space check, the default cost weights, what the UI draws, and how one push of a
// point becomes a stored experiment. An entry is long-lived and shared by the worker threads, so
// run() must be safe to call from several threads at once.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "pusher/episode.hpp"
#include "pusher/model.hpp"

namespace prefpush::backends {

// The top view the UI draws for a backend's pushes (cm, rad).
struct Scene {
  double block_side = 0, pusher_radius = 0;
  double start_x = 0, start_y = 0, start_theta = 0;
  double goal_x = 0, goal_y = 0, goal_tolerance = 0;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
};

// One executed push, as it is stored.
struct PushResult {
  std::string status;  // success | timeout | out_of_bounds | contact_lost | error | ...
  std::optional<std::int64_t> steps;
  std::optional<hw::CostTerms> terms;
  std::optional<double> cost;
  std::optional<std::string> trajectory_json;
  std::optional<std::string> error;
  // The push did not complete (a safety stop): stored with its reason, never put to a vote.
  bool failed = false;
};

// What a backend with a physical cell shows while it works (robot): the phase of its push, why
// the last one stopped, and the latest tracked state. Other backends have none.
struct LiveState {
  std::string phase;  // idle | waiting_for_reset | running | holding | stopped
  std::optional<std::int64_t> campaign_id;  // whose push the cell is on (running or waiting)
  bool busy = false;                        // inside a push (waiting for its reset included)
  bool reset_confirmed = false;
  std::string stop_reason;                // the last push's safety stop, empty if none
  std::optional<std::string> last_error;  // the last push that could not start, and why
  // Whose push the stop reason and the last error are: another campaign's state does not show
  // them (an attack probe saw one campaign's abort in another's).
  std::optional<std::int64_t> stop_campaign_id, last_error_campaign_id;
  int control_step = 0;
  std::optional<hw::PusherState> state;  // latest slider state (cm, rad)
  std::optional<bool> tracked;
  std::optional<double> pose_age_s;
  hw::PusherState expected_start;  // where the block must be before a push
  bool fake = false;               // the cell is the loopback fakes
};

class BackendEntry {
 public:
  virtual ~BackendEntry() = default;
  virtual std::string name() const = 0;
  // False for "none": the client runs the push and reports it (experiments:claim / :report).
  virtual bool runs_pushes() const = 0;
  // True when run() moves nothing real, so views may run extra pushes for people to watch (the
  // recommendation's push, the optimum of BO on a learned cost). False for a robot cell.
  virtual bool simulates() const { return false; }
  // The space a campaign gets when it names none; nullopt when the campaign must give one.
  virtual std::optional<engine::Space> default_space() const = 0;
  // Throws std::invalid_argument naming the field when the backend cannot run `space`.
  virtual void check_space(const engine::Space& space) const = 0;
  // Weights of the cost terms when the campaign names none; nullopt: the backend has no terms.
  virtual std::optional<hw::CostWeights> default_weights() const = 0;
  virtual std::optional<Scene> scene() const = 0;
  // Runs one push of x (the campaign's units) with the noise `seed`; only when runs_pushes().
  virtual PushResult run(const Eigen::VectorXd& x, std::uint64_t seed,
                         const hw::CostWeights& weights) = 0;
  // run() on behalf of a campaign (a cell shows whose push it is on).
  virtual PushResult run_for(std::int64_t campaign_id, const Eigen::VectorXd& x, std::uint64_t seed,
                             const hw::CostWeights& weights) {
    (void)campaign_id;
    return run(x, seed, weights);
  }

  // A physical cell: nullopt for backends without one, and abort / confirm_reset are then
  // never called.
  virtual std::optional<LiveState> live_state() const { return std::nullopt; }
  // Stops the running push (a safety stop, recorded) or the wait for its reset.
  virtual void abort(const std::string& reason) { (void)reason; }
  // The operator has put the block back at its start pose (the next push may start).
  virtual void confirm_reset() {}
  // The server is stopping: release every wait, refuse new pushes.
  virtual void shutdown() {}
};

}  // namespace prefpush::backends
