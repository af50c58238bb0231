#pragma once
// Every constant of the simulated pusher-slider benchmark, with the defaults of
// shared/design/pusher-slider.md (§5 table, §4 constants). Units: cm, s, rad, cm/s.
// The defaults are a configuration, not physics: several are proposals of the spec ([PROP]).
#include <array>
#include <numbers>

#include "pusher/episode.hpp"

namespace prefpush::hw {

inline constexpr double deg_to_rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}

struct PusherParams {
  // --- slider, pusher, contact (§2, §5) ---
  double side_cm = 9.0;           // a: square slider side
  double pusher_radius_cm = 1.0;  // r_p: circular pusher; 0 gives the point pusher
  double mu_p = 0.0;              // pusher-slider friction; 0 = frictionless model (§2.4)
  double theta_off_rad = std::numbers::pi / 2;  // heading psi = theta + theta_off [PROP]

  // --- time (§2.5, §5) ---
  double dt_s = 0.1;      // control period (zero-order hold)
  int substeps = 10;      // RK4 sub-steps per control period
  int max_samples = 200;  // N_max: recorded samples x_0 .. x_{N_max-1}

  // --- task (§5) ---
  double goal_x_cm = 0.0, goal_y_cm = 30.0;
  double success_radius_cm = 2.0;
  double x_min_cm = -20.0, x_max_cm = 20.0;  // out-of-bounds box
  double y_min_cm = -25.0, y_max_cm = 45.0;

  // --- initial state x_0 ~ N(mean, diag(std^2)) (§5, from the seed's 630 runs) ---
  // The task frame of the position loop is fixed by the *mean* start, not the sampled one.
  double start_x_cm = 4.74, start_y_cm = -11.43;
  double start_theta_rad = deg_to_rad(-50.19), start_d_cm = 0.0;
  double start_x_std_cm = 0.32, start_y_std_cm = 0.31;
  double start_theta_std_rad = deg_to_rad(1.41), start_d_std_cm = 0.0;

  // --- cascaded controller (§4) ---
  bool exact_pd = false;        // exact one-step critically damped update instead of Euler PD
  double d_max_fraction = 0.8;  // |d_bar| <= d_max_fraction * a/2
  double v_min_cm_s = 0.5, v_max_cm_s = 15.0;  // commanded CoM speed range (push only)
  double d_rate_max_cm_s = 5.0;                // rate limit on the planned contact offset d_bar
  double ux_max_cm_s = 20.0;                   // u_x in [0, ux_max]
  double uy_max_cm_s = 20.0;                   // |u_y| <= uy_max (must be >= ~20, see §4)

  // --- noise (§5); all randomness (x_0 sampling, input and pose noise) is switched here ---
  bool noise_enabled = true;
  double input_noise_std_cm_s = 0.25;            // added to u_x and u_y each step
  double pose_noise_std_cm = 0.05;               // added to x and y after each step
  double pose_noise_std_rad = deg_to_rad(0.25);  // added to theta after each step

  // --- admissible tau box (§5, the seed's ranges) ---
  std::array<double, 4> tau_min{1.0, 1.0, 0.1, 0.1};
  std::array<double, 4> tau_max{4.0, 4.0, 2.0, 2.0};

  // Throws std::invalid_argument naming the first offending field and its value.
  void check() const;

  // True iff every component of tau is inside [tau_min, tau_max].
  bool tau_in_box(const Tau& tau) const;
  // Throws std::invalid_argument (naming the component) unless tau is inside the box.
  void check_tau_in_box(const Tau& tau) const;
  // Throws std::invalid_argument unless every component is finite and positive: the least the
  // controller needs (the critically damped law divides by tau).
  static void check_tau_usable(const Tau& tau);

  // Derived quantities.
  double c_cm() const;  // limit-surface length c = m_max/f_max of the square (§2.1)
  double lever_cm() const { return side_cm / 2 + pusher_radius_cm; }  // L = a/2 + r_p
  double d_max_cm() const { return d_max_fraction * side_cm / 2; }
};

// c/a for a uniformly loaded square: (1/A) * integral of |r| dA = (sqrt 2 + ln(1 + sqrt 2)) / 6.
double square_c_over_a();

// Names of the tau components, in order, as used in messages and JSON.
inline constexpr std::array<const char*, 4> kTauNames{"tau_x", "tau_y", "tau_theta", "tau_d"};

}  // namespace prefpush::hw
