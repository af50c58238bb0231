#pragma once
// JSON written by people and clients (request bodies, rig files, --options). nlohmann keeps the
// last of two equal keys without a word, so {"outcome": "a", "outcome": "b"} would mean whatever
// the last parser on its way decides (a proxy that keeps the first sees another vote). This
// parse refuses a key repeated in one object, and names it. It also refuses nesting deeper than
// 64 levels: no input here needs more than a few, and 2,000,000 nested arrays in a 4 MiB body
// took hundreds of MB to hold and to walk.
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "../core/message_text.hpp"  // its inline excerpt(); hw uses this header without the engine

namespace prefpush {

struct RefusedJson : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

inline constexpr int kMaxJsonDepth = 64;

// Throws nlohmann::json::parse_error for text that is not JSON, RefusedJson for a repeated
// key (its message shows at most the key's first 64 bytes) or nesting deeper than kMaxJsonDepth.
inline nlohmann::json parse_json_refusing_duplicate_keys(std::string_view text) {
  using Event = nlohmann::json::parse_event_t;
  std::vector<std::set<std::string>> open_objects;  // the keys seen in each object being read
  return nlohmann::json::parse(text, [&](int depth, Event event, nlohmann::json& parsed) {
    if (depth > kMaxJsonDepth)
      throw RefusedJson("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    if (event == Event::object_start) {
      open_objects.emplace_back();
    } else if (event == Event::object_end) {
      open_objects.pop_back();
    } else if (event == Event::key) {
      const auto& key = parsed.get_ref<const std::string&>();
      if (!open_objects.back().insert(key).second)
        throw RefusedJson("key \"" + engine::excerpt(key) + "\" appears twice in one object");
    }
    return true;
  });
}

}  // namespace prefpush
