#pragma once
// JSON written by people and clients (request bodies, rig files, --options). nlohmann keeps the
// last of two equal keys without a word, so {"outcome": "a", "outcome": "b"} would mean whatever
// the last parser on its way decides (a proxy that keeps the first sees another vote). This
// parse refuses a key repeated in one object, and names it.
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace prefpush {

struct DuplicateJsonKey : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Throws nlohmann::json::parse_error for text that is not JSON, DuplicateJsonKey for a repeated
// key (its message shows at most the key's first 64 bytes).
inline nlohmann::json parse_json_refusing_duplicate_keys(std::string_view text) {
  using Event = nlohmann::json::parse_event_t;
  std::vector<std::set<std::string>> open_objects;  // the keys seen in each object being read
  return nlohmann::json::parse(text, [&](int, Event event, nlohmann::json& parsed) {
    if (event == Event::object_start) {
      open_objects.emplace_back();
    } else if (event == Event::object_end) {
      open_objects.pop_back();
    } else if (event == Event::key) {
      const auto& key = parsed.get_ref<const std::string&>();
      if (!open_objects.back().insert(key).second)
        throw DuplicateJsonKey("key \"" + key.substr(0, 64) + "\" appears twice in one object");
    }
    return true;
  });
}

}  // namespace prefpush
