#pragma once
// CONTRACT shared by hw/ and server/: something that executes a push for a tau vector — the
// simulator, a replay of recorded pushes, or the real robot.
#include <cstdint>
#include <string>

#include "pusher/episode.hpp"

namespace prefpush::hw {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Runs one push. `seed` selects the noise (simulator) and is recorded with the experiment.
  // Throws std::invalid_argument for a tau the backend refuses and std::runtime_error when the
  // push cannot be executed.
  virtual Episode run(const Tau& tau, std::uint64_t seed) = 0;
};

}  // namespace prefpush::hw
