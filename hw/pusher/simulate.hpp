#pragma once
// One simulated push (shared/design/pusher-slider.md §5 "Episode").
#include <cstdint>
#include <optional>

#include "pusher/episode.hpp"
#include "pusher/model.hpp"
#include "pusher/params.hpp"

namespace prefpush::hw {

// Simulates one episode: sample x_0 (mean if !params.noise_enabled), then per period command,
// add input noise, integrate, add pose noise, record, and test success / out of bounds /
// contact lost. The seed fixes every random draw (prefpush::Rng), so the same (tau, params,
// seed) gives the same episode bit for bit. Throws std::invalid_argument if params fail check()
// or tau is not finite and positive; tau outside the seed's box is *not* refused here (see
// SimBackend).
Episode simulate_episode(const Tau& tau, const PusherParams& params, std::uint64_t seed);

// How a push ends at state x, if it does: success (within success_radius_cm of the goal), out of
// bounds (NaN included) or contact lost (|d| > side/2). The simulator and the robot backend judge
// their pushes by this one test.
std::optional<EpisodeStatus> episode_end(const PusherState& x, const PusherParams& params);

}  // namespace prefpush::hw
