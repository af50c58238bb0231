#pragma once
// One control period of the critically damped law e'' + 2e'/tau + e/tau^2 = 0 that every loop of
// the cascaded controller follows (shared/design/pusher-slider.md §4).
namespace prefpush::hw {

struct LoopUpdate {
  double command_rate;  // error rate to command over the next step
  double rate_state;    // the loop's error-rate state for the next step
};

// Semi-implicit Euler (the default): both outputs are r + dt * (-e/tau^2 - 2r/tau). On an ideal
// integrator it is stable only for tau > dt / (2 sqrt 2 - 2) = 1.207 dt, which is what makes the
// seed's bad vector (tau_d = 0.1 s) chatter.
LoopUpdate pd_euler(double e, double r, double tau, double dt);

// Exact one-step solution (stable for every tau): commands (e_1 - e)/dt and keeps r_1, with
// e_1 = exp(-s)((1+s)e + dt r), r_1 = exp(-s)((1-s)r - s e/tau), s = dt/tau.
LoopUpdate pd_exact(double e, double r, double tau, double dt);

// Lower bound on tau for which pd_euler is stable on an ideal integrator.
double pd_euler_tau_bound(double dt);

}  // namespace prefpush::hw
