#include "json/trajectory_json.hpp"

namespace prefpush::json_io {

nlohmann::ordered_json trajectory_json(const std::vector<hw::TrajectorySample>& trajectory) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& s : trajectory)
    a.push_back({{"t", s.t},
                 {"x", s.x},
                 {"y", s.y},
                 {"theta", s.theta},
                 {"d", s.d},
                 {"ux", s.ux},
                 {"uy", s.uy}});
  return a;
}

}  // namespace prefpush::json_io
