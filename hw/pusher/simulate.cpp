#include "pusher/simulate.hpp"

#include <algorithm>
#include <cmath>

#include "pusher/controller.hpp"
#include "pusher/cost.hpp"
#include "pusher/model.hpp"
#include "rng.hpp"

namespace prefpush::hw {
namespace {

TrajectorySample sample_of(double t, const PusherState& x) {
  return {t, x.x, x.y, x.theta, x.d, 0, 0};
}

}  // namespace

Episode simulate_episode(const Tau& tau, const PusherParams& params, std::uint64_t seed) {
  params.check();
  const PusherModel model(params);
  CascadedController controller(tau, params);  // refuses an unusable tau
  // The draws happen in a fixed order (x_0: x, y, theta, d; then per step: u_x, u_y, x, y,
  // theta), so an episode depends on nothing but (tau, params, seed).
  Rng rng(seed);
  const bool noisy = params.noise_enabled;

  PusherState x{params.start_x_cm, params.start_y_cm, params.start_theta_rad, params.start_d_cm};
  if (noisy) {
    x.x += params.start_x_std_cm * rng.normal();
    x.y += params.start_y_std_cm * rng.normal();
    x.theta += params.start_theta_std_rad * rng.normal();
    x.d += params.start_d_std_cm * rng.normal();
  }
  controller.reset(x);

  Episode ep;
  ep.tau = tau;
  ep.status = EpisodeStatus::timeout;
  ep.trajectory.reserve(static_cast<std::size_t>(params.max_samples));
  ep.trajectory.push_back(sample_of(0.0, x));

  for (int k = 1; k < params.max_samples; ++k) {
    PusherInput u = controller.command(x);
    if (noisy) {
      u.ux += params.input_noise_std_cm_s * rng.normal();
      u.uy += params.input_noise_std_cm_s * rng.normal();
      u.ux = std::max(u.ux, 0.0);  // the pusher cannot pull the slider
    }
    ep.trajectory.back().ux = u.ux;
    ep.trajectory.back().uy = u.uy;

    x = model.step(x, u);
    if (noisy) {
      // Pose noise perturbs the true state (unmodelled table friction); the controller sees it.
      x.x += params.pose_noise_std_cm * rng.normal();
      x.y += params.pose_noise_std_cm * rng.normal();
      x.theta += params.pose_noise_std_rad * rng.normal();
    }
    ep.trajectory.push_back(sample_of(k * params.dt_s, x));
    if (const auto end = episode_end(x, params)) {
      ep.status = *end;
      break;
    }
  }
  ep.steps = static_cast<int>(ep.trajectory.size());
  ep.cost = cost_terms(ep.trajectory, ep.status, params);
  return ep;
}

std::optional<EpisodeStatus> episode_end(const PusherState& x, const PusherParams& params) {
  const double gx = x.x - params.goal_x_cm, gy = x.y - params.goal_y_cm;
  if (gx * gx + gy * gy <= params.success_radius_cm * params.success_radius_cm)
    return EpisodeStatus::success;
  // Written so that NaN counts as out of bounds.
  if (!(x.x >= params.x_min_cm && x.x <= params.x_max_cm && x.y >= params.y_min_cm &&
        x.y <= params.y_max_cm))
    return EpisodeStatus::out_of_bounds;
  if (!(std::abs(x.d) <= params.side_cm / 2)) return EpisodeStatus::contact_lost;
  return std::nullopt;
}

}  // namespace prefpush::hw
