#pragma once
// The JSON form of a push's trajectory, shared by `prefpush simulate` and the API: one object per
// sample with the keys t, x, y, theta, d, ux, uy in that order (cm, s, rad, cm/s).
#include <nlohmann/json.hpp>
#include <vector>

#include "pusher/episode.hpp"

namespace prefpush::json_io {

nlohmann::ordered_json trajectory_json(const std::vector<hw::TrajectorySample>& trajectory);

}  // namespace prefpush::json_io
