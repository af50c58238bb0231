#include "pusher/model.hpp"

#include <cmath>

namespace prefpush::hw {

PusherModel::PusherModel(const PusherParams& p)
    : half_side_(p.side_cm / 2),
      pusher_radius_(p.pusher_radius_cm),
      mu_p_(p.mu_p),
      theta_off_(p.theta_off_rad),
      c_sq_(p.c_cm() * p.c_cm()),
      lever_(p.lever_cm()),
      dt_(p.dt_s),
      substeps_(p.substeps) {}

BodyMotion PusherModel::frictionless_body_motion(double d, const PusherInput& u) const {
  // Pulling exerts no force: the pusher leaves the face and only its tangential motion moves d.
  if (!(u.ux > 0)) return {0, 0, 0, u.uy, ContactMode::no_force};
  // The force is along the face normal x_C, so the CoM moves along the push direction and the
  // slider turns like a unicycle of curvature -d/c^2; the contact point slides by the lever L.
  const double k = u.ux / (c_sq_ + d * d);
  return {c_sq_ * k, 0.0, -d * k, u.uy - lever_ * d * k, ContactMode::frictionless};
}

MotionCone PusherModel::motion_cone(double d) const {
  const double px = -half_side_, py = d, mu = mu_p_, c2 = c_sq_;
  return {(mu * c2 - px * py + mu * px * px) / (c2 + py * py - mu * px * py),
          (-mu * c2 - px * py - mu * px * px) / (c2 + py * py + mu * px * py)};
}

BodyMotion PusherModel::frictional_body_motion(double d, const PusherInput& u) const {
  if (!(u.ux > 0)) return {0, 0, 0, u.uy, ContactMode::no_force};
  // Contact point r_c = (p_x, p_y) = (-a/2, d) in the contact frame (Hogan & Rodriguez).
  const double px = -half_side_, py = d, c2 = c_sq_;
  const double dh = c2 + px * px + py * py;
  const auto [gamma_t, gamma_b] = motion_cone(d);
  const double ratio = u.uy / u.ux;
  ContactMode mode = ContactMode::sticking;
  double uy_star = u.uy;  // tangential velocity of the slider's material point at the contact
  if (ratio > gamma_t) {
    mode = ContactMode::sliding_up;
    uy_star = gamma_t * u.ux;
  } else if (ratio < gamma_b) {
    mode = ContactMode::sliding_down;
    uy_star = gamma_b * u.ux;
  }
  BodyMotion m;
  m.vx = ((c2 + px * px) * u.ux + px * py * uy_star) / dh;
  m.vy = (px * py * u.ux + (c2 + py * py) * uy_star) / dh;
  m.omega = (-py * u.ux + px * uy_star) / dh;
  // Slip plus rolling: a translating round pusher rolls along the rotating face by r_p * omega.
  m.d_rate = (u.uy - uy_star) + pusher_radius_ * m.omega;
  m.mode = mode;
  return m;
}

BodyMotion PusherModel::body_motion(double d, const PusherInput& u) const {
  return mu_p_ > 0 ? frictional_body_motion(d, u) : frictionless_body_motion(d, u);
}

PusherState PusherModel::rate(const PusherState& x, const PusherInput& u) const {
  const BodyMotion m = body_motion(x.d, u);
  const double psi = x.theta + theta_off_;
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * m.vx - s * m.vy, s * m.vx + c * m.vy, m.omega, m.d_rate};
}

PusherState PusherModel::rk4_substep(const PusherState& x, const PusherInput& u, double h) const {
  const auto axpy = [](const PusherState& a, double k, const PusherState& b) {
    return PusherState{a.x + k * b.x, a.y + k * b.y, a.theta + k * b.theta, a.d + k * b.d};
  };
  const PusherState k1 = rate(x, u);
  const PusherState k2 = rate(axpy(x, h / 2, k1), u);
  const PusherState k3 = rate(axpy(x, h / 2, k2), u);
  const PusherState k4 = rate(axpy(x, h, k3), u);
  const double w = h / 6;
  return {x.x + w * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
          x.y + w * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
          x.theta + w * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta),
          x.d + w * (k1.d + 2 * k2.d + 2 * k3.d + k4.d)};
}

PusherState PusherModel::step(const PusherState& x, const PusherInput& u) const {
  const double h = dt_ / substeps_;
  PusherState s = x;
  for (int i = 0; i < substeps_; ++i) s = rk4_substep(s, u, h);
  return s;
}

}  // namespace prefpush::hw
