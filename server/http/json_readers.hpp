#pragma once
// Strict readers for request bodies: the wrong type, a missing required field, an out-of-range
// value or an unknown key is a 400 naming the field.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "http/errors.hpp"

namespace prefpush::http {

using nlohmann::json;

inline void require_object(const json& j, const std::string& what) {
  if (!j.is_object()) throw bad_request(what + ": must be a JSON object");
}

inline void only_keys(const json& j, std::initializer_list<const char*> keys,
                      const std::string& what) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : keys) ok = ok || it.key() == k;
    if (!ok) throw bad_request(what + ": unknown field '" + it.key() + "'");
  }
}

inline std::optional<std::string> opt_string(const json& j, const char* key, std::size_t max_len,
                                             const std::string& what) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  if (!it->is_string()) throw bad_request(what + "." + key + ": must be a string");
  const std::string s = it->get<std::string>();
  if (s.size() > max_len)
    throw bad_request(what + "." + key + ": longer than " + std::to_string(max_len) +
                      " bytes of UTF-8");
  return s;
}

inline std::string req_string(const json& j, const char* key, std::size_t max_len,
                              const std::string& what) {
  auto s = opt_string(j, key, max_len, what);
  if (!s || s->empty()) throw bad_request(what + "." + key + ": required non-empty string");
  return *s;
}

inline std::optional<std::int64_t> opt_int(const json& j, const char* key, std::int64_t lo,
                                           std::int64_t hi, const std::string& what) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  std::int64_t v = 0;
  if (it->is_number_unsigned()) {
    const auto u = it->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi))
      throw bad_request(what + "." + key + ": must be at most " + std::to_string(hi));
    v = static_cast<std::int64_t>(u);
  } else if (it->is_number_integer()) {
    v = it->get<std::int64_t>();
  } else {
    // 1e308 is a whole number too big for the range: "must be an integer" misled (a UI probe).
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const double d = it->is_number_float() ? it->get<double>() : 0.5;
    if (std::isfinite(d) && d == std::floor(d) &&
        (d < static_cast<double>(lo) || d > static_cast<double>(hi)))
      throw bad_request(what + "." + key + ": must be in " + range + ", got " + it->dump());
    throw bad_request(what + "." + key + ": must be an integer in " + range);
  }
  if (v < lo || v > hi)
    throw bad_request(what + "." + key + ": must be in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got " + std::to_string(v));
  return v;
}

inline std::optional<double> opt_number(const json& j, const char* key, const std::string& what) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) throw bad_request(what + "." + key + ": must be a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw bad_request(what + "." + key + ": must be finite");
  return v;
}

inline double req_number(const json& j, const char* key, const std::string& what) {
  auto v = opt_number(j, key, what);
  if (!v) throw bad_request(what + "." + key + ": required number");
  return *v;
}

inline std::optional<bool> opt_bool(const json& j, const char* key, const std::string& what) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  if (!it->is_boolean()) throw bad_request(what + "." + key + ": must be true or false");
  return it->get<bool>();
}

}  // namespace prefpush::http
