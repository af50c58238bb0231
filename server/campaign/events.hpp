#pragma once
// Per-campaign event stream behind Server-Sent Events and the long-poll of duels:next. Events
// are kept in a short ring per campaign so a client reconnecting with Last-Event-ID misses none
// of the recent ones. Ids increase over the whole process and across restarts: they start at the
// process's start time in microseconds, so a browser reconnecting to a restarted server with the
// old process's last id gets the new process's events (they restarted at 1, and a stream
// reconnected with id 500 heard nothing until the new process had sent 500 events).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace prefpush::campaign {

struct Event {
  std::uint64_t id = 0;
  std::string type;  // duel-ready | vote-recorded | vote-undone | vote-restored | progress | error
  std::string data;  // JSON text
  // The expert the event is about (their vote, skip or pool duel); 0: the campaign as a whole.
  std::int64_t expert = 0;
  // Progress of a run (an analysis step): kept for replay only among the last few of its kind, so
  // a flood of them never pushes a vote or a ready duel out of the ring.
  bool transient = false;
  // About the campaign's model (its recommendation), which remote experts do not see
  // (campaign/access.hpp, sees_model).
  bool lab_only = false;
  // Lab experts see every event; a remote expert only those about the campaign or about them,
  // as /votes and /duels show them only their own, and none about the model.
  bool visible_to(std::int64_t viewer, bool viewer_is_remote) const {
    return !viewer_is_remote || (!lab_only && (expert == 0 || expert == viewer));
  }
};

// Who an event is for and how long it is kept (the fields of Event of the same names).
struct EventScope {
  std::int64_t expert = 0;
  bool transient = false;
  bool lab_only = false;
};

class EventHub {
 public:
  explicit EventHub(std::size_t ring = 256, std::size_t transient_ring = 16);
  // Of the transient events (EventScope), the ring keeps at most `transient_ring`.
  void publish(std::int64_t campaign, const std::string& type, const nlohmann::json& data,
               EventScope scope = {});
  // Events of the campaign with id > after; waits up to `timeout` when there are none. Returns
  // empty on timeout or shutdown.
  std::vector<Event> wait(std::int64_t campaign, std::uint64_t after,
                          std::chrono::milliseconds timeout);
  std::uint64_t last_id() const;
  // The id after which a stream resuming from `last_seen` (its Last-Event-ID) starts: that id, or
  // now when it is later than any this process has sent (the id of a future event is none).
  std::uint64_t resume_after(std::uint64_t last_seen) const;
  // Wakes every waiter for good (server stop).
  void shutdown();
  bool is_shut_down() const;

 private:
  std::size_t ring_, transient_ring_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::int64_t, std::deque<Event>> events_;
  std::uint64_t next_id_;
  bool shut_down_ = false;
};

}  // namespace prefpush::campaign
