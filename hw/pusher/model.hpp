#pragma once
// Quasi-static pusher-slider model (shared/design/pusher-slider.md §2): the frictionless
// single-mode model (§2.4, default) and the hybrid frictional model of Hogan & Rodriguez with a
// circular-pusher correction (§2.3, mu_p > 0), integrated under a zero-order hold with RK4.
#include "pusher/params.hpp"

namespace prefpush::hw {

// x = (x, y, theta, d): slider centre in the world frame, orientation, contact offset along y_C.
struct PusherState {
  double x = 0, y = 0, theta = 0, d = 0;
};

// u = (u_x, u_y): pusher-centre velocity resolved in the contact frame (normal, tangential).
struct PusherInput {
  double ux = 0, uy = 0;
};

// no_force: u_x <= 0 (separation is not modelled, the slider stays put); frictionless: the
// single mode of §2.4; sticking / sliding_up / sliding_down: the modes of §2.3 for mu_p > 0.
enum class ContactMode { no_force, frictionless, sticking, sliding_up, sliding_down };

// Body twist in the contact frame C (x_C = push direction) plus the contact-point rate.
struct BodyMotion {
  double vx = 0, vy = 0, omega = 0;  // cm/s, cm/s, rad/s
  double d_rate = 0;                 // cm/s
  ContactMode mode = ContactMode::no_force;
};

// Slopes u_y/u_x of the motion-cone edges (§2.3): sticking iff gamma_b <= u_y/u_x <= gamma_t.
struct MotionCone {
  double gamma_t = 0, gamma_b = 0;
};

class PusherModel {
 public:
  // Copies what it needs from params (which must pass check()).
  explicit PusherModel(const PusherParams& params);

  // Slider motion for contact offset d under input u (independent of pose).
  BodyMotion body_motion(double d, const PusherInput& u) const;
  // Hybrid model of §2.3 for any mu_p >= 0 (body_motion uses it when mu_p > 0).
  BodyMotion frictional_body_motion(double d, const PusherInput& u) const;
  // Closed form of §2.4 (mu_p = 0).
  BodyMotion frictionless_body_motion(double d, const PusherInput& u) const;

  // Motion cone at contact offset d for the model's mu_p (gamma_t == gamma_b when mu_p = 0).
  MotionCone motion_cone(double d) const;

  // State derivative x_dot = f(x, u), world frame.
  PusherState rate(const PusherState& x, const PusherInput& u) const;
  // One RK4 sub-step of length h with u held.
  PusherState rk4_substep(const PusherState& x, const PusherInput& u, double h) const;
  // One control period dt under a zero-order hold on u (substeps RK4 sub-steps).
  PusherState step(const PusherState& x, const PusherInput& u) const;

  double c_sq() const { return c_sq_; }
  double lever() const { return lever_; }

 private:
  double half_side_, pusher_radius_, mu_p_, theta_off_, c_sq_, lever_, dt_;
  int substeps_;
};

}  // namespace prefpush::hw
