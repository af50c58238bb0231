#pragma once
// Cascaded quasi-static controller of shared/design/pusher-slider.md §4: position loop
// (tau_x along-track, tau_y cross-track, in the task frame) -> heading loop (tau_theta) ->
// contact-offset loop (tau_d), with the references turned into inputs by the inverse of the
// frictionless model (§2.4). No measured signal is differentiated.
#include "pusher/model.hpp"

namespace prefpush::hw {

class CascadedController {
 public:
  // params must pass check() and tau must be usable (finite, positive).
  CascadedController(const Tau& tau, const PusherParams& params);

  // Resets the internal state for an episode starting at x0 (d_bar = x0.d).
  void reset(const PusherState& x0);
  // Input to hold over the next period, given the measured state. Call once per period.
  PusherInput command(const PusherState& x);

  // Internal state, exposed for tests and plots.
  double d_bar() const { return d_bar_; }
  double task_angle() const { return phi_t_; }

 private:
  Tau tau_;
  bool exact_;
  double dt_, c_sq_, lever_, theta_off_;
  double goal_x_, goal_y_;
  double phi_t_, cos_t_, sin_t_;
  double v_min_, v_max_, d_max_, d_step_max_, ux_max_, uy_max_;
  // Loop states.
  double eta_x_ = 0, eta_y_ = 0;  // task-frame CoM velocity command (error-rate state)
  double d_bar_ = 0;              // planned contact offset
  double zeta_ = 0;               // contact-error rate state
  double psi_bar_prev_ = 0;
  bool has_psi_bar_prev_ = false;
};

}  // namespace prefpush::hw
