#include "pusher/pd_law.hpp"

#include <cmath>

namespace prefpush::hw {

LoopUpdate pd_euler(double e, double r, double tau, double dt) {
  const double r1 = r + dt * (-e / (tau * tau) - 2 * r / tau);
  return {r1, r1};
}

LoopUpdate pd_exact(double e, double r, double tau, double dt) {
  const double s = dt / tau;
  const double decay = std::exp(-s);
  const double e1 = decay * ((1 + s) * e + dt * r);
  const double r1 = decay * ((1 - s) * r - s * e / tau);
  return {(e1 - e) / dt, r1};
}

double pd_euler_tau_bound(double dt) {
  return dt / (2 * std::sqrt(2.0) - 2);
}

}  // namespace prefpush::hw
