#include "campaign/events.hpp"

#include <algorithm>

namespace prefpush::campaign {

EventHub::EventHub(std::size_t ring, std::size_t transient_ring)
    : ring_(ring),
      transient_ring_(transient_ring),
      next_id_(static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                              std::chrono::system_clock::now().time_since_epoch())
                                              .count()) +
               1) {}

void EventHub::publish(std::int64_t campaign, const std::string& type, const nlohmann::json& data,
                       EventScope scope) {
  {
    std::lock_guard lk(mutex_);
    auto& q = events_[campaign];
    q.push_back(
        Event{next_id_++, type, data.dump(), scope.expert, scope.transient, scope.lab_only});
    const auto is_transient = [](const Event& x) { return x.transient; };
    if (scope.transient &&
        static_cast<std::size_t>(std::count_if(q.begin(), q.end(), is_transient)) > transient_ring_)
      q.erase(std::find_if(q.begin(), q.end(), is_transient));  // the oldest of them
    while (q.size() > ring_) q.pop_front();
  }
  cv_.notify_all();
}

std::vector<Event> EventHub::wait(std::int64_t campaign, std::uint64_t after,
                                  std::chrono::milliseconds timeout) {
  std::unique_lock lk(mutex_);
  std::vector<Event> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    auto it = events_.find(campaign);
    if (it != events_.end())
      for (const Event& e : it->second)
        if (e.id > after) out.push_back(e);
    if (!out.empty() || shut_down_) return out;
    if (cv_.wait_until(lk, deadline) == std::cv_status::timeout) return out;
  }
}

std::uint64_t EventHub::last_id() const {
  std::lock_guard lk(mutex_);
  return next_id_ - 1;
}

std::uint64_t EventHub::resume_after(std::uint64_t last_seen) const {
  std::lock_guard lk(mutex_);
  return std::min(last_seen, next_id_ - 1);
}

void EventHub::shutdown() {
  {
    std::lock_guard lk(mutex_);
    shut_down_ = true;
  }
  cv_.notify_all();
}

bool EventHub::is_shut_down() const {
  std::lock_guard lk(mutex_);
  return shut_down_;
}

}  // namespace prefpush::campaign
