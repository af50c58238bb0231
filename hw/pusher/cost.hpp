#pragma once
// Cost terms of one push (shared/design/pusher-slider.md §6), in cm units.
#include <vector>

#include "pusher/episode.hpp"
#include "pusher/params.hpp"

namespace prefpush::hw {

// J1 = (N-1) dt, or (N_max-1) dt on out_of_bounds/contact_lost/safety_stop (so a crash never
// scores a short time); J2 = squared distance of the last sample to the goal;
// J3 = sum ((d_k - d_{k-1})/dt)^2 dt.
CostTerms cost_terms(const std::vector<TrajectorySample>& trajectory, EpisodeStatus status,
                     const PusherParams& params);

}  // namespace prefpush::hw
