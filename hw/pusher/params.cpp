#include "pusher/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace prefpush::hw {
namespace {

[[noreturn]] void fail(const char* field, double value, const char* requirement) {
  std::ostringstream msg;
  msg.precision(17);
  msg << "PusherParams." << field << " = " << value << ": must be " << requirement;
  throw std::invalid_argument(msg.str());
}

void require_finite(const char* field, double value) {
  if (!std::isfinite(value)) fail(field, value, "finite");
}
void require_positive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0)) fail(field, value, "finite and > 0");
}
void require_non_negative(const char* field, double value) {
  if (!(std::isfinite(value) && value >= 0)) fail(field, value, "finite and >= 0");
}

}  // namespace

double square_c_over_a() {
  return (std::sqrt(2.0) + std::log(1.0 + std::sqrt(2.0))) / 6.0;
}

double PusherParams::c_cm() const {
  return square_c_over_a() * side_cm;
}

void PusherParams::check() const {
  require_positive("side_cm", side_cm);
  require_non_negative("pusher_radius_cm", pusher_radius_cm);
  // Above mu_p ~ 4c/a the motion-cone slopes of §2.3 change sign through a pole; a pusher with
  // that much grip is outside what the model is meant for.
  if (!(std::isfinite(mu_p) && mu_p >= 0 && mu_p <= 1)) fail("mu_p", mu_p, "in [0, 1]");
  require_finite("theta_off_rad", theta_off_rad);

  require_positive("dt_s", dt_s);
  if (substeps < 1) fail("substeps", substeps, ">= 1");
  if (max_samples < 2) fail("max_samples", max_samples, ">= 2");

  require_finite("goal_x_cm", goal_x_cm);
  require_finite("goal_y_cm", goal_y_cm);
  require_positive("success_radius_cm", success_radius_cm);
  require_finite("x_min_cm", x_min_cm);
  require_finite("x_max_cm", x_max_cm);
  require_finite("y_min_cm", y_min_cm);
  require_finite("y_max_cm", y_max_cm);
  if (!(x_max_cm > x_min_cm)) fail("x_max_cm", x_max_cm, "> x_min_cm");
  if (!(y_max_cm > y_min_cm)) fail("y_max_cm", y_max_cm, "> y_min_cm");

  require_finite("start_x_cm", start_x_cm);
  require_finite("start_y_cm", start_y_cm);
  require_finite("start_theta_rad", start_theta_rad);
  require_finite("start_d_cm", start_d_cm);
  if (!(std::abs(start_d_cm) <= side_cm / 2)) fail("start_d_cm", start_d_cm, "within +-side_cm/2");
  require_non_negative("start_x_std_cm", start_x_std_cm);
  require_non_negative("start_y_std_cm", start_y_std_cm);
  require_non_negative("start_theta_std_rad", start_theta_std_rad);
  require_non_negative("start_d_std_cm", start_d_std_cm);
  // The task frame points from the mean start to the goal; it needs them apart.
  if (start_x_cm == goal_x_cm && start_y_cm == goal_y_cm)
    fail("start_x_cm", start_x_cm, "such that the mean start differs from the goal");

  if (!(std::isfinite(d_max_fraction) && d_max_fraction > 0 && d_max_fraction <= 1))
    fail("d_max_fraction", d_max_fraction, "in (0, 1]");
  require_positive("v_min_cm_s", v_min_cm_s);
  require_positive("v_max_cm_s", v_max_cm_s);
  if (!(v_max_cm_s >= v_min_cm_s)) fail("v_max_cm_s", v_max_cm_s, ">= v_min_cm_s");
  require_positive("d_rate_max_cm_s", d_rate_max_cm_s);
  require_positive("ux_max_cm_s", ux_max_cm_s);
  require_positive("uy_max_cm_s", uy_max_cm_s);

  require_non_negative("input_noise_std_cm_s", input_noise_std_cm_s);
  require_non_negative("pose_noise_std_cm", pose_noise_std_cm);
  require_non_negative("pose_noise_std_rad", pose_noise_std_rad);

  for (int i = 0; i < 4; ++i) {
    const std::string lo = std::string("tau_min[") + std::to_string(i) + "]";
    const std::string hi = std::string("tau_max[") + std::to_string(i) + "]";
    const auto idx = static_cast<std::size_t>(i);
    require_positive(lo.c_str(), tau_min[idx]);
    require_positive(hi.c_str(), tau_max[idx]);
    if (!(tau_max[idx] >= tau_min[idx])) fail(hi.c_str(), tau_max[idx], ">= tau_min");
  }
}

bool PusherParams::tau_in_box(const Tau& tau) const {
  for (std::size_t i = 0; i < 4; ++i)
    if (!(tau[i] >= tau_min[i] && tau[i] <= tau_max[i])) return false;  // also false for NaN
  return true;
}

void PusherParams::check_tau_in_box(const Tau& tau) const {
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(tau[i] >= tau_min[i] && tau[i] <= tau_max[i])) {
      std::ostringstream msg;
      msg.precision(17);
      msg << kTauNames[i] << " = " << tau[i] << " is outside [" << tau_min[i] << ", " << tau_max[i]
          << "]";
      throw std::invalid_argument(msg.str());
    }
  }
}

void PusherParams::check_tau_usable(const Tau& tau) {
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(std::isfinite(tau[i]) && tau[i] > 0)) {
      std::ostringstream msg;
      msg.precision(17);
      msg << kTauNames[i] << " = " << tau[i] << ": must be finite and > 0";
      throw std::invalid_argument(msg.str());
    }
  }
}

}  // namespace prefpush::hw
