#pragma once
// The parameter space of the simulator backend: the four time constants over the box that
// hw::PusherParams admits (the seed paper's ranges), in seconds. Used by campaigns and the bench.
#include "core/types.hpp"
#include "pusher/params.hpp"

namespace prefpush::campaign {

inline engine::Space sim_tau_space(const hw::PusherParams& box = {}) {
  engine::Space s;
  for (std::size_t i = 0; i < hw::kTauNames.size(); ++i)
    s.params.push_back({hw::kTauNames[i], box.tau_min[i], box.tau_max[i], "s"});
  return s;
}

}  // namespace prefpush::campaign
