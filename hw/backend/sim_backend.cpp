#include "backend/sim_backend.hpp"

#include "pusher/simulate.hpp"

namespace prefpush::hw {

SimBackend::SimBackend(PusherParams params, bool noiseless) : params_(params) {
  if (noiseless) params_.noise_enabled = false;
  params_.check();
}

Episode SimBackend::run(const Tau& tau, std::uint64_t seed) {
  params_.check_tau_in_box(tau);
  return simulate_episode(tau, params_, seed);
}

}  // namespace prefpush::hw
