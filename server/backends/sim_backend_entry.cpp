#include "backends/sim_backend_entry.hpp"

#include <stdexcept>

#include "json/trajectory_json.hpp"

namespace prefpush::backends {

engine::Space tau_space(const hw::PusherParams& box) {
  engine::Space s;
  for (std::size_t i = 0; i < hw::kTauNames.size(); ++i)
    s.params.push_back({hw::kTauNames[i], box.tau_min[i], box.tau_max[i], "s"});
  return s;
}

SimBackendEntry::SimBackendEntry(std::unique_ptr<hw::Backend> backend, hw::PusherParams box)
    : backend_(std::move(backend)), box_(box) {}

void SimBackendEntry::check_space(const engine::Space& space) const {
  check_tau_space(space, box_, name());
}

void SimBackendEntry::check_tau_space(const engine::Space& space, const hw::PusherParams& box,
                                      const std::string& name) {
  if (space.dim() != 4)
    throw std::invalid_argument(
        "space: the " + name +
        " backend takes 4 parameters (tau_x, tau_y, tau_theta, tau_d), got " +
        std::to_string(space.dim()));
  // A push outside the simulator's box would be refused at run time: refuse the campaign now.
  for (std::size_t i = 0; i < 4; ++i)
    if (space.params[i].low < box.tau_min[i] || space.params[i].high > box.tau_max[i])
      throw std::invalid_argument("space[" + std::to_string(i) + "] (" + space.params[i].name +
                                  "): the " + name + " backend accepts [" +
                                  std::to_string(box.tau_min[i]) + ", " +
                                  std::to_string(box.tau_max[i]) + "]");
}

std::optional<Scene> SimBackendEntry::scene() const {
  return sim_scene(box_);
}

Scene sim_scene(const hw::PusherParams& p) {
  return Scene{p.side_cm,         p.pusher_radius_cm, p.start_x_cm, p.start_y_cm,
               p.start_theta_rad, p.goal_x_cm,        p.goal_y_cm,  p.success_radius_cm,
               p.x_min_cm,        p.x_max_cm,         p.y_min_cm,   p.y_max_cm};
}

PushResult SimBackendEntry::run(const Eigen::VectorXd& x, std::uint64_t seed,
                                const hw::CostWeights& weights) {
  if (x.size() != 4) throw std::logic_error("sim push needs 4 time constants");
  hw::Tau tau{};
  for (int i = 0; i < 4; ++i) tau[static_cast<std::size_t>(i)] = x[i];
  PushResult r;
  try {
    const hw::Episode ep = backend_->run(tau, seed);
    r.status = hw::to_string(ep.status);
    r.steps = ep.steps;
    r.terms = ep.cost;
    r.cost = weights.total(ep.cost);
    r.trajectory_json = json_io::trajectory_json(ep.trajectory).dump();
  } catch (const std::invalid_argument& ex) {
    r.status = "error";
    r.error = ex.what();
  }
  return r;
}

}  // namespace prefpush::backends
