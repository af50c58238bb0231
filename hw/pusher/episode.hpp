#pragma once
// CONTRACT shared by hw/ and server/: one push of the pusher-slider (see
// shared/design/pusher-slider.md). Units: cm, s, rad, cm/s.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace prefpush::hw {

// tau = (tau_x, tau_y, tau_theta, tau_d) in seconds.
using Tau = std::array<double, 4>;

struct TrajectorySample {
  double t = 0, x = 0, y = 0, theta = 0, d = 0;  // state at time t
  double ux = 0, uy = 0;  // input applied from t to t + dt (0 on the last sample)
};

// safety_stop: a robot push stopped by its safety monitor (a failed push; see stop_reason).
enum class EpisodeStatus { success, timeout, out_of_bounds, contact_lost, safety_stop };
const char* to_string(EpisodeStatus s);

struct CostTerms {
  double j1 = 0;  // time, s
  double j2 = 0;  // squared final distance to the goal, cm^2
  double j3 = 0;  // integral of squared contact-point speed, cm^2/s
};

struct CostWeights {
  double a1 = 0.1, a2 = 1.0, a3 = 1.0;  // the seed's first weights; refined: (0.035, 7.5, 11.0)
  double total(const CostTerms& c) const { return a1 * c.j1 + a2 * c.j2 + a3 * c.j3; }
  static CostWeights initial() { return {0.1, 1.0, 1.0}; }
  static CostWeights refined() { return {0.035, 7.5, 11.0}; }
  // Each weight finite in [0, 1e12] and one positive (all zero made every push cost 0, 1e308
  // every push cost inf); throws std::invalid_argument naming `field`.
  void check(const std::string& field) const;
};

struct Episode {
  Tau tau{};
  EpisodeStatus status = EpisodeStatus::timeout;
  int steps = 0;  // N: recorded samples x_0 .. x_{N-1}
  CostTerms cost;
  std::vector<TrajectorySample> trajectory;
  std::string stop_reason;  // why a safety_stop stopped (empty otherwise)
};

}  // namespace prefpush::hw
