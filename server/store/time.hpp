#pragma once
// Wall-clock time as stored and served: ISO-8601 UTC with milliseconds
// ("2025-01-31T12:00:00.123Z").
#include <chrono>
#include <ctime>
#include <string>

namespace prefpush::store {

inline std::string now_iso() {
  using namespace std::chrono;
  const auto now = system_clock::now();
  const auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  const std::time_t t = system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

}  // namespace prefpush::store
