#include "campaign/context.hpp"

#include <algorithm>

namespace prefpush::campaign {

void Demand::want_live(std::int64_t c, std::int64_t e) {
  std::lock_guard lk(mutex_);
  live_[c].insert(e);
}
void Demand::got_live(std::int64_t c, std::int64_t e) {
  std::lock_guard lk(mutex_);
  live_[c].erase(e);
}
std::set<std::int64_t> Demand::live_waiting(std::int64_t c) {
  std::lock_guard lk(mutex_);
  return live_[c];
}
void Demand::want_pool(std::int64_t c, std::int64_t e) {
  std::lock_guard lk(mutex_);
  auto& q = pool_[c];
  if (std::find(q.begin(), q.end(), e) == q.end()) q.push_back(e);
}
void Demand::drop_pool(std::int64_t c, std::int64_t e) {
  std::lock_guard lk(mutex_);
  auto& q = pool_[c];
  q.erase(std::remove(q.begin(), q.end(), e), q.end());
}
std::vector<std::int64_t> Demand::pool_waiting(std::int64_t c) {
  std::lock_guard lk(mutex_);
  return pool_[c];
}
void Demand::set_busy(std::int64_t c, bool busy) {
  std::lock_guard lk(mutex_);
  if (busy)
    ++busy_[c];
  else if (--busy_[c] <= 0)
    busy_.erase(c);
}
bool Demand::busy(std::int64_t c) {
  std::lock_guard lk(mutex_);
  return busy_.count(c) > 0;
}
void Demand::set_error(std::int64_t c, std::optional<std::string> error) {
  std::lock_guard lk(mutex_);
  if (error)
    errors_[c] = *error;
  else
    errors_.erase(c);
}
std::optional<std::string> Demand::error(std::int64_t c) {
  std::lock_guard lk(mutex_);
  auto it = errors_.find(c);
  if (it == errors_.end()) return std::nullopt;
  return it->second;
}

}  // namespace prefpush::campaign
