#pragma once
// The simulator as a Backend: simulate_episode with fixed parameters, refusing tau outside the
// seed's box.
#include <cstdint>
#include <string>

#include "backend/backend.hpp"
#include "pusher/params.hpp"

namespace prefpush::hw {

class SimBackend : public Backend {
 public:
  // Throws std::invalid_argument if params fail check(). noiseless switches all randomness off.
  explicit SimBackend(PusherParams params = {}, bool noiseless = false);

  std::string name() const override { return "sim"; }
  // Throws std::invalid_argument for tau outside [params.tau_min, params.tau_max].
  Episode run(const Tau& tau, std::uint64_t seed) override;

  const PusherParams& params() const { return params_; }

 private:
  PusherParams params_;
};

}  // namespace prefpush::hw
