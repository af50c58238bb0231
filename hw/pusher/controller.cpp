#include "pusher/controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pusher/pd_law.hpp"

namespace prefpush::hw {
namespace {

// Angle difference in [-pi, pi]; std::remainder is exact, so this is identical on every platform.
double wrap(double a) {
  return std::remainder(a, 2 * std::numbers::pi);
}

}  // namespace

CascadedController::CascadedController(const Tau& tau, const PusherParams& p)
    : tau_(tau),
      exact_(p.exact_pd),
      dt_(p.dt_s),
      c_sq_(p.c_cm() * p.c_cm()),
      lever_(p.lever_cm()),
      theta_off_(p.theta_off_rad),
      goal_x_(p.goal_x_cm),
      goal_y_(p.goal_y_cm),
      // Task frame from the nominal start to the goal: tau_x acts along-track and tau_y
      // cross-track, which is what makes the seed's good vector take ~6 s (§4 design choices).
      phi_t_(std::atan2(p.goal_y_cm - p.start_y_cm, p.goal_x_cm - p.start_x_cm)),
      cos_t_(std::cos(phi_t_)),
      sin_t_(std::sin(phi_t_)),
      v_min_(p.v_min_cm_s),
      v_max_(p.v_max_cm_s),
      d_max_(p.d_max_cm()),
      d_step_max_(p.d_rate_max_cm_s * p.dt_s),
      ux_max_(p.ux_max_cm_s),
      uy_max_(p.uy_max_cm_s) {
  PusherParams::check_tau_usable(tau);
}

void CascadedController::reset(const PusherState& x0) {
  eta_x_ = eta_y_ = 0;
  d_bar_ = x0.d;
  zeta_ = 0;
  psi_bar_prev_ = 0;
  has_psi_bar_prev_ = false;
}

PusherInput CascadedController::command(const PusherState& x) {
  const auto loop = exact_ ? pd_exact : pd_euler;
  const double psi = x.theta + theta_off_;
  const double tx = std::cos(psi), ty = std::sin(psi);

  // (i) Position loop in the task frame: e = R_T^T (p - p_d).
  const double dx = x.x - goal_x_, dy = x.y - goal_y_;
  const double ex = cos_t_ * dx + sin_t_ * dy;
  const double ey = -sin_t_ * dx + cos_t_ * dy;
  const LoopUpdate ux_loop = loop(ex, eta_x_, tau_[0], dt_);
  const LoopUpdate uy_loop = loop(ey, eta_y_, tau_[1], dt_);
  eta_x_ = ux_loop.rate_state;
  eta_y_ = uy_loop.rate_state;
  // V = R_T * (commanded task-frame rate): the desired CoM velocity.
  double vel_x = cos_t_ * ux_loop.command_rate - sin_t_ * uy_loop.command_rate;
  double vel_y = sin_t_ * ux_loop.command_rate + cos_t_ * uy_loop.command_rate;
  const double speed = std::hypot(vel_x, vel_y);
  if (speed > v_max_) {
    // Anti-windup: the loop state saturates with its command.
    const double k = v_max_ / speed;
    vel_x *= k;
    vel_y *= k;
    eta_x_ *= k;
    eta_y_ *= k;
  }
  // Push only; v_min keeps the block creeping forward so that it can still turn.
  const double v = std::clamp(vel_x * tx + vel_y * ty, v_min_, v_max_);

  // (ii) Heading loop: reference = direction of V.
  const double psi_bar = std::atan2(vel_y, vel_x);
  const double psi_bar_rate = has_psi_bar_prev_ ? wrap(psi_bar - psi_bar_prev_) / dt_ : 0.0;
  psi_bar_prev_ = psi_bar;
  has_psi_bar_prev_ = true;
  const double e_psi = wrap(psi - psi_bar);
  // Heading-error rate implied by the plan: an offset d_bar at speed v turns at -d_bar v / c^2.
  const double r_psi = -d_bar_ * v / c_sq_ - psi_bar_rate;
  const double omega = psi_bar_rate + loop(e_psi, r_psi, tau_[2], dt_).rate_state;
  // Flatness (§3): the offset that turns at omega is d = -c^2 omega / v; rate-limit, then bound.
  double d_bar_next = -c_sq_ * omega / v;
  d_bar_next = std::clamp(d_bar_next, d_bar_ - d_step_max_, d_bar_ + d_step_max_);
  d_bar_next = std::clamp(d_bar_next, -d_max_, d_max_);

  // (iii) Contact-offset loop: feed-forward of the plan plus the critically damped correction.
  const LoopUpdate d_loop = loop(x.d - d_bar_, zeta_, tau_[3], dt_);
  zeta_ = d_loop.rate_state;
  const double d_rate_cmd = (d_bar_next - d_bar_) / dt_ + d_loop.command_rate;
  d_bar_ = d_bar_next;

  // Input map: inverse of §2.4. u_y solves d_dot = u_y - lambda d exactly over the held step.
  const double dd = c_sq_ + x.d * x.d;
  const double ux = v * dd / c_sq_;
  const double lambda = lever_ * ux / dd;
  const double decay = std::exp(-lambda * dt_);
  const double uy = lambda * (x.d + dt_ * d_rate_cmd - x.d * decay) / (1 - decay);
  return {std::clamp(ux, 0.0, ux_max_), std::clamp(uy, -uy_max_, uy_max_)};
}

}  // namespace prefpush::hw
